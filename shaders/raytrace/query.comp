#version 450
// Closest and any hits of a buffer of rays (query.glsl; src/raytrace/query.rs).
#include "query.glsl"

#version 450
// query.comp with bvh.glsl's traversal counters (src/raytrace/query.rs).
#define BVH_STATS
#include "query.glsl"

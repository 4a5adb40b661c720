#version 450
// The deferred lighting pass: shaders/common/deferred_lighting.glsl.
#include "deferred_lighting.glsl"

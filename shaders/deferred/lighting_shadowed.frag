#version 450
// The deferred lighting pass: shaders/common/deferred_lighting.glsl.
#define SHADOW_MAPS
#include "deferred_lighting.glsl"

#version 450
// The deferred lighting pass: shaders/common/deferred_lighting.glsl.
#define STORED_POSITION
#define SHADOW_MAPS
#include "deferred_lighting.glsl"

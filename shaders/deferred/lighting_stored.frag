#version 450
// The deferred lighting pass: shaders/common/deferred_lighting.glsl.
#define STORED_POSITION
#include "deferred_lighting.glsl"

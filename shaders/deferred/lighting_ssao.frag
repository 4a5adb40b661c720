#version 450
// The deferred lighting pass with SSAO's ambient factor: shaders/common/deferred_lighting.glsl.
#define SSAO
#include "deferred_lighting.glsl"

#version 450
// The deferred lighting pass, per sample of a multisampled G-buffer:
// shaders/common/deferred_lighting.glsl.
#define STORED_POSITION
#define SHADOW_MAPS
#define MSAA
#include "deferred_lighting.glsl"

#version 450
// Forward Lambert for textured materials, weighed by shadow maps:
// shaders/common/lambert.glsl.
#define TEXTURED
#define SHADOW_MAPS
#include "lambert.glsl"

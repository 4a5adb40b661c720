#version 450
// Forward Lambert for untextured materials, weighed by shadow maps:
// shaders/common/lambert.glsl.
#define SHADOW_MAPS
#include "lambert.glsl"

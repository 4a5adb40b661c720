#version 450
// Forward Lambert for textured materials: shaders/common/lambert.glsl.
#define TEXTURED
#include "lambert.glsl"

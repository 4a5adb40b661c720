#version 450
// The G-buffer pass for textured materials, position from depth: shaders/common/gbuffer.glsl.
#define TEXTURED
#include "gbuffer.glsl"

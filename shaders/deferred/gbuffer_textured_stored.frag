#version 450
// The G-buffer pass for textured materials, position stored: shaders/common/gbuffer.glsl.
#define TEXTURED
#define STORED_POSITION
#include "gbuffer.glsl"

#version 450
// The G-buffer pass for untextured materials, position stored: shaders/common/gbuffer.glsl.
#define STORED_POSITION
#include "gbuffer.glsl"

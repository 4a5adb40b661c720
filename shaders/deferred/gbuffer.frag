#version 450
// The G-buffer pass for untextured materials, position from depth: shaders/common/gbuffer.glsl.
#include "gbuffer.glsl"

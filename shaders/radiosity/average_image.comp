#version 450
// x = A L into an RGBA32F image (gather_packets.comp and
// gather_blocks.comp read it): average.glsl.
#define X_IMAGE
#include "average.glsl"

#version 450
// x = A L into an RGBA32F image (for gather_packets.glsl's X_IMAGE):
// average.glsl.
#define X_IMAGE
#include "average.glsl"

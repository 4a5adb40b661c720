#version 450
// x = A L into a buffer: average.glsl.
#include "average.glsl"

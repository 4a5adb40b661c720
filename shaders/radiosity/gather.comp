#version 450
// A step of the solve, x in a storage buffer: gather.glsl.
#include "gather.glsl"

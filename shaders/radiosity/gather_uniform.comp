#version 450
// A step of the solve, x in a uniform block (at most UNIFORM_X
// macroelements): gather.glsl.
#define X_IN_UNIFORMS
#include "gather.glsl"

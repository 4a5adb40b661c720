#version 450
// A step of the solve on G's packets, an invocation a row:
// gather_packets.glsl.
#include "gather_packets.glsl"

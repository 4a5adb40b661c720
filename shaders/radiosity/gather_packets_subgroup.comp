#version 450
// A step of the solve on G's packets, a subgroup of 8 lanes a row:
// gather_packets.glsl (SUBGROUP_ROW).
#define SUBGROUP_ROW
#include "gather_packets.glsl"

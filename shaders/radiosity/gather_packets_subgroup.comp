#version 450
// A step of the solve on G's packets: gather_packets.glsl (subgroup).
#define SUBGROUP_ROW
#include "gather_packets.glsl"

#version 450
// A step of the solve on G's packets: gather_packets.glsl (subgroup_image).
#define SUBGROUP_ROW
#define X_IMAGE
#include "gather_packets.glsl"

#version 450
// A step of the solve on G's packets: gather_packets.glsl (uniform).
#include "gather_packets.glsl"

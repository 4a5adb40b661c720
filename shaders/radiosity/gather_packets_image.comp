#version 450
// A step of the solve on G's packets: gather_packets.glsl (image).
#define X_IMAGE
#include "gather_packets.glsl"

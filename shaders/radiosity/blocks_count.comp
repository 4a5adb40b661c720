#version 450
// Each row block's chunks (src/radiosity/blocks.rs): blocks.glsl (COUNT).
#define COUNT
#include "blocks.glsl"

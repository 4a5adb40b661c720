#version 450
// G's CSR page into row blocks (src/radiosity/blocks.rs): blocks.glsl.
#include "blocks.glsl"

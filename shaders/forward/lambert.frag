#version 450
// Forward Lambert for untextured materials: shaders/common/lambert.glsl.
#include "lambert.glsl"

#version 450
// Glow's multiplier (lecture section 53: it follows the source's image
// size): each source pixel's emission times intensity x visible / all of
// its source's pixels (glow_sources.comp counted them), so a source's glow
// carries intensity x its emission x its visible pixels, spread as its
// whole billboard. Oracle: tests/glow.rs.
#include "glow.glsl"
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) readonly buffer Sources {
    GlowFrame frame;
    GlowSource sources[];
} src;
layout(std430, set = 0, binding = 1) readonly buffer Ids { uint id[]; } ids;
layout(std430, set = 0, binding = 2) readonly buffer Counts { uint c[]; } counts;
layout(std430, set = 0, binding = 3) buffer Emission { vec4 e[]; } emission;

void main() {
    ivec2 size = src.frame.size.xy + 2 * src.frame.size.z;
    uint i = gl_GlobalInvocationID.x;
    if (i >= uint(size.x * size.y)) {
        return;
    }
    uint id = ids.id[i];
    if (id == 0u) {
        return;
    }
    uint all_pixels = counts.c[2u * (id - 1u)];
    float visible = float(counts.c[2u * (id - 1u) + 1u]) / float(max(all_pixels, 1u));
    emission.e[i].rgb *= src.frame.intensity.x * visible;
}

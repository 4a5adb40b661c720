#version 450
// Shows the G-buffer's id attachment (object index + 1; 0 the background)
// in false colour: each id hashed (Knuth's multiplicative hash) to a
// colour, the background black.
layout(set = 0, binding = 0) uniform utexture2D ids;
layout(set = 0, binding = 1) uniform sampler ids_sampler;
layout(location = 0) out vec4 display;
void main() {
    uint id = texelFetch(usampler2D(ids, ids_sampler), ivec2(gl_FragCoord.xy), 0).r;
    uint h = id * 2654435761u;
    vec3 c = vec3(float((h >> 8) & 255u), float((h >> 16) & 255u), float((h >> 24) & 255u)) / 255.0;
    display = vec4(mix(vec3(0.0), 0.25 + 0.75 * c, float(min(id, 1u))), 1.0);
}

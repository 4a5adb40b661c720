// Glow's shared declarations (lecture section 53; src/render/post/glow.rs).
// A source pixel is visible where its depth is at most the scene's there
// plus this (the scene draws an emissive object at the same depth, through
// its own f32 transform), and the glow is added where the scene lies no
// nearer than the propagated source depth minus this.
const float GLOW_DEPTH_TOLERANCE = 1e-5;

// The sources' header (set by src/render/post/glow_sources.rs): the frame's
// width, height, the margin d around it, the number of sources; then the
// intensity.
struct GlowFrame {
    ivec4 size;      // width, height, margin, sources
    vec4 intensity;  // x: the glow multiplier at full visibility
};

// One source: its emitted radiance, the pixel rectangle its triangles
// cover (a pixel outside it skips them) and its triangles in the vertex
// buffer.
struct GlowSource {
    vec4 emission;
    vec4 bounds;  // x, y least, x, y greatest
    uint first;   // first vertex
    uint count;   // vertices (3 per triangle)
    uint pad0;
    uint pad1;
};

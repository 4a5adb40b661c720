#version 450
// A segment of a line drawing as a quad: its corners come in already
// expanded to the line's width (render/line_overlay.rs), in normalized
// device coordinates, with the distance along the segment in pixels.
layout(location = 0) in vec3 corner;

layout(location = 0) out float along;

void main() {
    along = corner.z;
    gl_Position = vec4(corner.xy, 0.0, 1.0);
}

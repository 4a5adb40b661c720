#version 450
// One colour, and dashes: with a dash period p > 0 in pixels, the first
// half of each period is drawn and the second left out.
layout(push_constant) uniform Style {
    vec4 color;
    float dash;
} style;

layout(location = 0) in float along;

layout(location = 0) out vec4 out_color;

void main() {
    if (style.dash > 0.0 && mod(along, style.dash) >= 0.5 * style.dash) {
        discard;
    }
    out_color = style.color;
}

#version 330
// Bodies: the colour lit per vertex, as is. With LABELS defined (datasets) the second render target
// (RG16UI) gets R: the mask id, G: the camera depth in whole units of u_depth_unit (vertex shader) up
// to 65535: the 16-bit values of the label images, read back as they are, from the same
// rasterisation as the colour.
in vec3 v_color;
layout(location = 0) out vec4 f_color;
#ifdef LABELS
flat in int v_id;
in float v_depth;
layout(location = 1) out uvec2 f_label;
#endif

void main() {
    f_color = vec4(v_color, 1.0);
#ifdef LABELS
    f_label = uvec2(uint(v_id), uint(min(roundEven(v_depth), 65535.0)));
#endif
}

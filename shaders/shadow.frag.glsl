#version 330
// A radial falloff, darkest in the middle; blended over the floor.
in vec2 v_uv;
uniform float u_strength;
out vec4 f_color;

void main() {
    float a = max(1.0 - dot(v_uv, v_uv), 0.0);
    f_color = vec4(0.0, 0.0, 0.0, a * a * u_strength);
}

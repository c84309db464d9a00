#version 330
// Floor grid: anti-aliased lines every u_cell metres, fading into the background at the edge.
in vec2 v_xz;
in vec2 v_uv;
uniform float u_cell;
uniform vec3 u_floor_color;
uniform vec3 u_line_color;
uniform vec3 u_background;
out vec4 f_color;

void main() {
    vec2 g = v_xz / u_cell;
    vec2 d = abs(fract(g - 0.5) - 0.5) / fwidth(g);
    float line = 1.0 - min(min(d.x, d.y), 1.0);
    vec3 c = mix(u_floor_color, u_line_color, line);
    float r = length(v_uv);
    f_color = vec4(mix(c, u_background, smoothstep(0.55, 1.0, r)), 1.0);
}

#version 330
// Round points, plain lines.
in vec3 v_color;
uniform bool u_points;
out vec4 f_color;

void main() {
    if (u_points) {
        vec2 q = gl_PointCoord * 2.0 - 1.0;
        if (dot(q, q) > 1.0) discard;
    }
    f_color = vec4(v_color, 1.0);
}

#version 330
// Soft contact shadows: one floor-level disc per body (instanced), under its root pivot.
in vec2 in_corner;   // -1..1
in vec3 in_centre;   // per instance: the point above which the body stands (metres)
uniform float u_radius;
uniform float u_y;
uniform mat4 u_viewproj;
out vec2 v_uv;

void main() {
    v_uv = in_corner;
    vec2 xz = in_centre.xz + in_corner * u_radius;
    gl_Position = u_viewproj * vec4(xz.x, u_y, xz.y, 1.0);
}

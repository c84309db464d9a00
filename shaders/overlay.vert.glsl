#version 330
// Skeleton overlay: joint pivots (points) and bones (lines), world positions computed on the CPU.
in vec3 in_pos;
in vec3 in_color;
uniform mat4 u_viewproj;
uniform float u_point_size;
out vec3 v_color;

void main() {
    v_color = in_color;
    gl_Position = u_viewproj * vec4(in_pos, 1.0);
    gl_PointSize = u_point_size;
}

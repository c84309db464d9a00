#version 330
// The floor: a polygon around the unit disc (in_corner), at height u_floor.w, centred on (u_floor.x, u_floor.z), radius u_floor.y.
in vec2 in_corner;  // a corner of the polygon, just outside the unit circle
uniform vec4 u_floor;
uniform mat4 u_viewproj;
out vec2 v_xz;
out vec2 v_uv;

void main() {
    v_xz = u_floor.xz + in_corner * u_floor.y;
    v_uv = in_corner;
    gl_Position = u_viewproj * vec4(v_xz.x, u_floor.w, v_xz.y, 1.0);
}

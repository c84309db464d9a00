#version 330
// Dataset labels: every body's mesh moved by its joint matrices (the same ones the RGB pass
// used), writing per fragment the id of the matrix slot that moves it and its camera depth.

in vec3 in_pos;      // in the joint's coordinates (metres)
in int in_joint;     // matrix slot within the body: a joint, or the body's fixed root frame
in int in_body;      // per instance: which body

uniform sampler2D u_mats;  // RGBA32F, one texel per matrix column, 4 texels a matrix, 1024 a row
uniform int u_slots;       // matrices per body (joints + 1)
uniform mat4 u_viewproj;
uniform mat4 u_view;       // world -> eye (OpenGL: the eye looks down -Z)

flat out int v_id;
out float v_depth;

mat4 fetch(int m) {
    int t = m * 4;
    ivec2 p = ivec2(t & 1023, t >> 10);
    return mat4(texelFetch(u_mats, p, 0), texelFetch(u_mats, p + ivec2(1, 0), 0),
                texelFetch(u_mats, p + ivec2(2, 0), 0), texelFetch(u_mats, p + ivec2(3, 0), 0));
}

void main() {
    vec4 wp = fetch(in_body * u_slots + in_joint) * vec4(in_pos, 1.0);
    gl_Position = u_viewproj * wp;
    v_depth = -(u_view * wp).z;  // metres along the viewing direction
    v_id = in_body * u_slots + in_joint + 1;
}

#version 330
// ID pass of the editor's picking: the renderer's body mesh moved by the same joint-matrix texture,
// each fragment writing the matrix slot (joint) it belongs to.

in vec3 in_pos;
in int in_joint;

uniform sampler2D u_mats;  // the renderer's RGBA32F matrix texture (4 texels a matrix, 1024 a row)
uniform int u_slots;
uniform int u_body;
uniform mat4 u_viewproj;

flat out int v_joint;

mat4 fetch(int m) {
    int t = m * 4;
    ivec2 p = ivec2(t & 1023, t >> 10);
    return mat4(texelFetch(u_mats, p, 0), texelFetch(u_mats, p + ivec2(1, 0), 0),
                texelFetch(u_mats, p + ivec2(2, 0), 0), texelFetch(u_mats, p + ivec2(3, 0), 0));
}

void main() {
    gl_Position = u_viewproj * fetch(u_body * u_slots + in_joint) * vec4(in_pos, 1.0);
    v_joint = in_joint;
}

#version 330
// Skinned meshes, instanced: one instance per body. Linear blend skinning: each vertex is moved
// by the weighted sum of its (up to) four joints' matrices, each the joint's world matrix (from
// the renderer's matrix texture, the same one rigid bodies read) times that skin joint's bind
// matrix (from a second texture, uploaded once). Lit per vertex like the rigid bodies.
// With DUAL_QUATERNION defined (Renderer(skinning="dual_quaternion")): dual-quaternion skinning of
// the same skin matrices instead (varteng/scene/dualquat.py is the numpy reference and says how).

in vec3 in_pos;        // bind pose (metres)
in vec3 in_norm;
in vec2 in_uv;
in ivec4 in_joints;    // matrix slot within the body of each influencing joint
in ivec4 in_binds;     // row of each influencing skin joint in the bind texture
in vec4 in_weights;    // sum to 1
in int in_body;        // per instance

uniform sampler2D u_mats;   // RGBA32F, one texel per matrix column, 4 texels a matrix, 1024 a row
uniform sampler2D u_binds;  // the same layout: bind matrices
uniform int u_slots;
uniform mat4 u_viewproj;
uniform vec4 u_light_pos[4];
uniform vec3 u_light_col[4];
uniform int u_n_lights;
uniform vec3 u_sky;
uniform vec3 u_ground;

out vec3 v_light;
out vec2 v_uv;

mat4 fetch(sampler2D s, int m) {
    int t = m * 4;
    ivec2 p = ivec2(t & 1023, t >> 10);
    return mat4(texelFetch(s, p, 0), texelFetch(s, p + ivec2(1, 0), 0),
                texelFetch(s, p + ivec2(2, 0), 0), texelFetch(s, p + ivec2(3, 0), 0));
}

#ifdef DUAL_QUATERNION
// the unit quaternion (x, y, z, w) of a rotation matrix: the largest of the four candidates
vec4 quat_of(mat3 m) {
    float tr = m[0][0] + m[1][1] + m[2][2];
    vec4 q;
    if (tr > 0.0) {
        float s = sqrt(tr + 1.0) * 2.0;
        q = vec4(m[1][2] - m[2][1], m[2][0] - m[0][2], m[0][1] - m[1][0], 0.25 * s * s) / s;
    } else if (m[0][0] > m[1][1] && m[0][0] > m[2][2]) {
        float s = sqrt(1.0 + m[0][0] - m[1][1] - m[2][2]) * 2.0;
        q = vec4(0.25 * s * s, m[1][0] + m[0][1], m[2][0] + m[0][2], m[1][2] - m[2][1]) / s;
    } else if (m[1][1] > m[2][2]) {
        float s = sqrt(1.0 + m[1][1] - m[0][0] - m[2][2]) * 2.0;
        q = vec4(m[1][0] + m[0][1], 0.25 * s * s, m[2][1] + m[1][2], m[2][0] - m[0][2]) / s;
    } else {
        float s = sqrt(1.0 + m[2][2] - m[0][0] - m[1][1]) * 2.0;
        q = vec4(m[2][0] + m[0][2], m[2][1] + m[1][2], 0.25 * s * s, m[0][1] - m[1][0]) / s;
    }
    return normalize(q);
}

vec3 rotate(vec4 q, vec3 v) {
    return v + 2.0 * cross(q.xyz, cross(q.xyz, v) + q.w * v);
}
#endif

void main() {
#ifdef DUAL_QUATERNION
    int base = in_body * u_slots;
    vec4 br = vec4(0.0);  // blended rotation part
    vec4 bd = vec4(0.0);  // blended dual part
    vec4 first = vec4(0.0);
    bool have = false;
    for (int k = 0; k < 4; ++k) {
        if (in_weights[k] > 0.0) {
            mat4 S = fetch(u_mats, base + in_joints[k]) * fetch(u_binds, in_binds[k]);
            mat3 R = mat3(normalize(S[0].xyz), normalize(S[1].xyz), normalize(S[2].xyz));
            vec4 q = quat_of(R);
            vec3 t = S[3].xyz;
            vec4 d = 0.5 * vec4(q.w * t + cross(t, q.xyz), -dot(t, q.xyz));  // (t, 0) q / 2
            if (!have) {
                first = q;
                have = true;
            } else if (dot(q, first) < 0.0) {  // the other hemisphere: the same rotation as -q
                q = -q;
                d = -d;
            }
            br += in_weights[k] * q;
            bd += in_weights[k] * d;
        }
    }
    float len = max(length(br), 1e-20);  // no weights at all: the bind pose, not NaN
    br /= len;
    bd /= len;
    vec3 t = 2.0 * (br.w * bd.xyz - bd.w * br.xyz + cross(br.xyz, bd.xyz));
    vec4 wp = vec4(rotate(br, in_pos) + t, 1.0);
    vec3 n = normalize(rotate(br, in_norm));
#else
    int base = in_body * u_slots;
    mat4 M = mat4(0.0);
    for (int k = 0; k < 4; ++k) {
        if (in_weights[k] > 0.0) {
            M += in_weights[k] * (fetch(u_mats, base + in_joints[k]) * fetch(u_binds, in_binds[k]));
        }
    }
    vec4 wp = M * vec4(in_pos, 1.0);
    vec3 n = normalize(mat3(M) * in_norm);
#endif
    gl_Position = u_viewproj * wp;
    vec3 light = mix(u_ground, u_sky, 0.5 + 0.5 * n.y);
    for (int i = 0; i < u_n_lights; ++i) {
        vec3 L = normalize(u_light_pos[i].xyz - wp.xyz * u_light_pos[i].w);
        light += u_light_col[i] * max(dot(n, L), 0.0);
    }
    v_light = light;
    v_uv = in_uv;
}

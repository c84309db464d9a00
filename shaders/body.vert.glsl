#version 330
// Bodies, instanced: one instance per body, every vertex moved by one of its body's joint matrices.
// Lighting is computed here, per vertex, so the fragment shader stays trivial (llvmpipe shades
// pixels on the CPU: a cheap fragment stage is most of the frame rate). Compiled with N_SUNS
// defined when every light is directional (the default lights are): then u_light_pos holds unit
// directions and the loop has a constant count (unrolled; no normalisation per light), about a
// tenth of a crowd's frame on llvmpipe. Compiled with LABELS defined (datasets), it also passes
// each vertex's mask id and camera depth on, for a second render target (see body.frag.glsl).
// The renderer compiles a variant per case rather than branching on uniforms (llvmpipe runs both
// sides of a branch for every vertex): RIGID when every joint matrix and placement is a rotation +
// translation (normals stay unit: no normalisation), SELECT when a joint is highlighted.

in vec3 in_pos;      // in the joint's coordinates (metres)
in vec3 in_norm;
in vec3 in_color;    // albedo, 0-1, sRGB
in int in_joint;     // matrix slot within the body: a joint, or the body's fixed root frame
in int in_body;      // per instance: which body

uniform sampler2D u_mats;  // RGBA32F, one texel per matrix column, 4 texels a matrix, 1024 a row
uniform int u_slots;       // matrices per body (joints + 1)
uniform mat4 u_viewproj;
uniform vec4 u_light_pos[4];   // w = 0: direction towards a directional light; w = 1: a point light
uniform vec3 u_light_col[4];
uniform int u_n_lights;
uniform vec3 u_sky;            // hemisphere ambient: from above and from below
uniform vec3 u_ground;
#ifdef SELECT
uniform int u_sel_joint;       // highlighted matrix slot
uniform int u_sel_body;        // the body it belongs to, -1 for every body
uniform vec3 u_sel_color;
#endif

out vec3 v_color;
#ifdef LABELS
flat out int v_id;   // body * u_slots + slot + 1 (0 is the background)
out float v_depth;   // along the viewing direction (clip w of a perspective projection), in units
uniform float u_depth_unit;  // of this many metres
#endif

mat4 fetch(int m) {
    int t = m * 4;
    ivec2 p = ivec2(t & 1023, t >> 10);
    return mat4(texelFetch(u_mats, p, 0), texelFetch(u_mats, p + ivec2(1, 0), 0),
                texelFetch(u_mats, p + ivec2(2, 0), 0), texelFetch(u_mats, p + ivec2(3, 0), 0));
}

void main() {
    mat4 M = fetch(in_body * u_slots + in_joint);
    vec4 wp = M * vec4(in_pos, 1.0);
    vec3 n = mat3(M) * in_norm;
#ifndef RIGID
    n = normalize(n);  // a scaled placement or scene transform
#endif
    gl_Position = u_viewproj * wp;
#ifdef LABELS
    v_id = in_body * u_slots + in_joint + 1;
    v_depth = gl_Position.w / u_depth_unit;
#endif

    vec3 albedo = in_color * in_color;  // to linear
    vec3 glow = vec3(0.0);
#ifdef SELECT
    if (in_joint == u_sel_joint && (u_sel_body < 0 || in_body == u_sel_body)) {
        albedo = mix(albedo, u_sel_color * u_sel_color, 0.7);
        glow = 0.25 * u_sel_color * u_sel_color;
    }
#endif
    vec3 light = mix(u_ground, u_sky, 0.5 + 0.5 * n.y);
#ifdef N_SUNS
    for (int i = 0; i < N_SUNS; ++i) {
        light += u_light_col[i] * max(dot(n, u_light_pos[i].xyz), 0.0);
    }
#else
    for (int i = 0; i < u_n_lights; ++i) {
        vec3 L = normalize(u_light_pos[i].xyz - wp.xyz * u_light_pos[i].w);
        light += u_light_col[i] * max(dot(n, L), 0.0);
    }
#endif
    v_color = sqrt(clamp(albedo * light + glow, 0.0, 1.0));  // back to sRGB
}

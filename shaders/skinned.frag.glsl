#version 330
// Skinned meshes: base colour (times the base colour texture when there is one), lit per vertex.
in vec3 v_light;
in vec2 v_uv;
uniform vec4 u_color;        // sRGB base colour factor
uniform sampler2D u_tex;     // sRGB base colour texture
uniform int u_has_tex;
out vec4 f_color;

void main() {
    vec3 albedo = u_color.rgb;
    if (u_has_tex != 0) {
        albedo *= texture(u_tex, v_uv).rgb;
    }
    albedo *= albedo;  // to linear
    f_color = vec4(sqrt(clamp(albedo * v_light, 0.0, 1.0)), 1.0);
}

#version 330 core
// pgl_hybrid.frag - fragment stage of hybrid lighting, pygl_lighting: the Gouraud colour
// pgl_hybrid.vert computed at the vertices, interpolated, plus the specular term of the
// historical OpenGL lighting equation evaluated here, per fragment, from the interpolated
// position and normal and clamped to [0, 1] on its own; then the texture environment:
//   PGL_SEPARATE_SPECULAR:  vec4(min(primary.rgb * T.rgb + specular, 1), primary.a * T.a)
//   otherwise:              vec4(min(primary.rgb + specular, 1), primary.a) * T
// (T = 1 without PGL_MODULATE_TEXTURE). Standalone: compiles as-is in any GL 3.3 core app;
// compile it with the same defines as the vertex stage.
//
// Inputs
//   vec4 v_primary       the interpolated Gouraud colour; its alpha is read only if
//                        PGL_VARYING_ALPHA, otherwise it is u_material.diffuse.a
//   vec4 v_back_primary  the same for back faces (only if PGL_TWO_SIDED; u_back_material.diffuse.a)
//   vec3 v_position      eye-space position (only if PGL_SPECULAR_NEEDS_POSITION)
//   vec3 v_normal        eye-space normal (only if PGL_USE_SPECULAR)
//   vec4 v_color         vertex colour (only if PGL_SPECULAR_NEEDS_COLOR)
//   vec2 v_texcoord      texture coordinates (only if PGL_SPECULAR_NEEDS_TEXCOORD)
//   float v_gloss        vertex gloss (only if PGL_NEEDS_GLOSS)
// Outputs
//   layout(location = 0) out vec4 o_color
//   layout(location = 1) out ivec2 o_id   (u_object_id, gl_PrimitiveID), only if PGL_OUTPUT_ID

#include "pgl_config.glsl"
#if PGL_LIGHT_TEXTURE
#error "pygl_lighting: the hybrid pair reads at most 8 lights, from the light block (no PGL_LIGHT_TEXTURE)"
#endif
#define PGL_STAGE_TERMS PGL_SPECULAR_TERMS
#include "pgl_parameters.glsl"
#include "pgl_lighting.glsl"
#include "pgl_material.glsl"
#include "pgl_texture_env.glsl"
#include "pgl_coverage.glsl"

in vec4 v_primary;
#if PGL_TWO_SIDED
in vec4 v_back_primary;
#endif
#if PGL_SPECULAR_NEEDS_POSITION
in vec3 v_position;
#endif
#if PGL_USE_SPECULAR
in vec3 v_normal;
#endif
#if PGL_SPECULAR_NEEDS_COLOR
in vec4 v_color;
#endif
#if PGL_SPECULAR_NEEDS_TEXCOORD
in vec2 v_texcoord;
#endif
#if PGL_NEEDS_GLOSS
in float v_gloss;
#endif

layout(location = 0) out vec4 o_color;

void main()
{
#if PGL_TWO_SIDED
    vec4 primary = gl_FrontFacing ? v_primary : v_back_primary;
#else
    vec4 primary = v_primary;
#endif
#if !PGL_VARYING_ALPHA && PGL_TWO_SIDED
    primary.a = gl_FrontFacing ? u_material.diffuse.a : u_back_material.diffuse.a;
#elif !PGL_VARYING_ALPHA
    primary.a = u_material.diffuse.a;
#endif
#if PGL_SPECULAR_NEEDS_POSITION
    vec3 P = v_position;
#else
    vec3 P = vec3(0.0);
#endif
#if PGL_USE_SPECULAR
    vec3 normal = v_normal;
#else
    vec3 normal = vec3(0.0);
#endif
#if PGL_SPECULAR_NEEDS_COLOR
    vec4 color = v_color;
#else
    vec4 color = vec4(1.0);
#endif
#if PGL_SPECULAR_NEEDS_TEXCOORD
    vec2 uv = v_texcoord;
#else
    vec2 uv = vec2(0.0);
#endif
#if PGL_NEEDS_GLOSS
    float gloss = v_gloss;
#else
    float gloss = 1.0;
#endif
    vec3 specular;  // the stage's only sum (its primary is 0)
#if PGL_TWO_SIDED
    if (gl_FrontFacing) {
        pgl_shade(pgl_surface_material(u_material, color, gloss, uv), P, normal, specular);
    } else {
        pgl_shade(pgl_surface_material(u_back_material, color, gloss, uv), P, -normal, specular);
    }
#else
    pgl_shade(pgl_surface_material(u_material, color, gloss, uv), P, normal, specular);
#endif
#if PGL_SPLIT_SPECULAR
    o_color = pgl_texture_environment(primary, specular, uv);
#else
    o_color = pgl_texture_environment(vec4(min(primary.rgb + specular, 1.0), primary.a), vec3(0.0), uv);
#endif
    pgl_write_coverage();
}

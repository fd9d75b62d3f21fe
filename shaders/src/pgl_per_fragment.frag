#version 330 core
// pgl_per_fragment.frag - the historical OpenGL lighting equation per fragment (Phong shading),
// pygl_lighting. Standalone: compiles as-is in any GL 3.3 core app. The equation, its defined
// answers, the material sources, the texture environment, the uniforms and the knobs are
// documented in the included sections below.
//
// Inputs (varyings from pgl_per_fragment.vert)
//   vec3 v_position   eye-space position (only if PGL_NEEDS_POSITION: point or spot lights, or
//                     specular with a local viewer)
//   vec3 v_normal     eye-space normal   (only if PGL_NEEDS_NORMAL: diffuse or specular)
//   vec4 v_color      vertex colour      (only if PGL_NEEDS_COLOR)
//   vec2 v_texcoord   texture coordinates (only if PGL_NEEDS_TEXCOORD)
//   float v_gloss     vertex gloss       (only if PGL_NEEDS_GLOSS)
// Outputs
//   layout(location = 0) out vec4 o_color
//   layout(location = 1) out ivec2 o_id   (u_object_id, gl_PrimitiveID), only if PGL_OUTPUT_ID

#include "pgl_config.glsl"
#define PGL_STAGE_TERMS PGL_ALL_TERMS
#include "pgl_parameters.glsl"
// per fragment each cluster of the view has its own light list (pgl_light_list.glsl)
#define PGL_LIGHT_CLUSTERS PGL_LIGHT_TEXTURE
#include "pgl_light_list.glsl"
#include "pgl_lighting.glsl"
#include "pgl_material.glsl"
#include "pgl_texture_env.glsl"
#include "pgl_coverage.glsl"

#if PGL_NEEDS_POSITION
in vec3 v_position;
#endif
#if PGL_NEEDS_NORMAL
in vec3 v_normal;
#endif
#if PGL_NEEDS_COLOR
in vec4 v_color;
#endif
#if PGL_NEEDS_TEXCOORD
in vec2 v_texcoord;
#endif
#if PGL_NEEDS_GLOSS
in float v_gloss;
#endif

layout(location = 0) out vec4 o_color;

void main()
{
#if PGL_NEEDS_POSITION
    vec3 P = v_position;
#else
    vec3 P = vec3(0.0);
#endif
#if PGL_NEEDS_NORMAL
    vec3 normal = v_normal;
#else
    vec3 normal = vec3(0.0);
#endif
#if PGL_NEEDS_COLOR
    vec4 color = v_color;
#else
    vec4 color = vec4(1.0);
#endif
#if PGL_NEEDS_TEXCOORD
    vec2 uv = v_texcoord;
#else
    vec2 uv = vec2(0.0);
#endif
#if PGL_NEEDS_GLOSS
    float gloss = v_gloss;
#else
    float gloss = 1.0;
#endif
    vec3 secondary;
#if PGL_TWO_SIDED
    vec4 primary = gl_FrontFacing
        ? pgl_shade(pgl_surface_material(u_material, color, gloss, uv), P, normal, secondary)
        : pgl_shade(pgl_surface_material(u_back_material, color, gloss, uv), P, -normal, secondary);
#else
    vec4 primary = pgl_shade(pgl_surface_material(u_material, color, gloss, uv), P, normal, secondary);
#endif
    o_color = pgl_texture_environment(primary, secondary, uv);
    pgl_write_coverage();
}

#version 330 core
// pgl_per_vertex.vert - the historical OpenGL lighting equation per vertex (Gouraud shading),
// as fixed-function OpenGL did it: each vertex is lit in eye space and its colours clamped to
// [0, 1]; pgl_per_vertex.frag then shows the interpolated colour, after the texture environment.
// Material maps are sampled at the vertex's texture coordinates. Standalone: compiles as-is in
// any GL 3.3 core app. The equation, its defined answers, the material sources, the uniforms and
// the knobs are documented in the included sections below.
//
// Attributes
//   layout(location = 0) in vec3 a_position   object-space position
//   layout(location = 1) in vec3 a_normal     object-space normal (only if PGL_NEEDS_NORMAL)
//   layout(location = 2) in vec4 a_color      vertex colour (only if PGL_NEEDS_COLOR)
//   layout(location = 3) in vec2 a_texcoord   texture coordinates, (0, 0) at the image's
//                                             bottom left (only if PGL_NEEDS_TEXCOORD)
//   layout(location = 4) in float a_gloss     gloss in [0, 1] (only if PGL_NEEDS_GLOSS)
// Uniforms (besides the lighting ones)
//   mat4 u_model_view      object -> eye space
//   mat4 u_projection      eye -> clip space
//   mat3 u_normal_matrix   inverse transpose of mat3(u_model_view) (only if PGL_NEEDS_NORMAL)
// Outputs (varyings)
//   vec4 v_color           the lit, clamped vertex colour (the primary colour)
//   vec4 v_back_color      the same for back faces: u_back_material, the normal reversed
//                          (only if PGL_TWO_SIDED)
//   vec3 v_secondary, v_back_secondary   the clamped specular sums (only if PGL_SPLIT_SPECULAR:
//                          PGL_SEPARATE_SPECULAR with the specular term on)
//   vec2 v_texcoord        for the texture environment (only if PGL_MODULATE_TEXTURE)

#include "pgl_config.glsl"
#define PGL_STAGE_TERMS PGL_ALL_TERMS
#include "pgl_parameters.glsl"
// per vertex each vertex has its own light list (pgl_light_list.glsl)
#define PGL_LIGHT_CLUSTERS 0
#include "pgl_light_list.glsl"
#include "pgl_lighting.glsl"
#include "pgl_material.glsl"

layout(location = 0) in vec3 a_position;

uniform mat4 u_model_view;
uniform mat4 u_projection;

#if PGL_NEEDS_NORMAL
layout(location = 1) in vec3 a_normal;
uniform mat3 u_normal_matrix;
#endif
#if PGL_NEEDS_COLOR
layout(location = 2) in vec4 a_color;
#endif
#if PGL_NEEDS_TEXCOORD
layout(location = 3) in vec2 a_texcoord;
#endif
#if PGL_NEEDS_GLOSS
layout(location = 4) in float a_gloss;
#endif

out vec4 v_color;
#if PGL_TWO_SIDED
out vec4 v_back_color;
#endif
#if PGL_SPLIT_SPECULAR
out vec3 v_secondary;
#if PGL_TWO_SIDED
out vec3 v_back_secondary;
#endif
#endif
#if PGL_MODULATE_TEXTURE
out vec2 v_texcoord;
#endif

void main()
{
    vec4 position_eye = u_model_view * vec4(a_position, 1.0);
#if PGL_NEEDS_NORMAL
    vec3 normal = u_normal_matrix * a_normal;
#else
    vec3 normal = vec3(0.0);
#endif
#if PGL_NEEDS_COLOR
    vec4 color = a_color;
#else
    vec4 color = vec4(1.0);
#endif
#if PGL_NEEDS_TEXCOORD
    vec2 uv = a_texcoord;
#else
    vec2 uv = vec2(0.0);
#endif
#if PGL_NEEDS_GLOSS
    float gloss = a_gloss;
#else
    float gloss = 1.0;
#endif
    vec3 secondary;
    v_color = pgl_shade(pgl_surface_material(u_material, color, gloss, uv), position_eye.xyz, normal, secondary);
#if PGL_SPLIT_SPECULAR
    v_secondary = secondary;
#endif
#if PGL_TWO_SIDED
    v_back_color = pgl_shade(pgl_surface_material(u_back_material, color, gloss, uv), position_eye.xyz, -normal,
                             secondary);
#if PGL_SPLIT_SPECULAR
    v_back_secondary = secondary;
#endif
#endif
#if PGL_MODULATE_TEXTURE
    v_texcoord = uv;
#endif
    gl_Position = u_projection * position_eye;
}

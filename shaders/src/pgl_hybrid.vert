#version 330 core
// pgl_hybrid.vert - vertex stage of hybrid lighting, pygl_lighting: the Gouraud part of the
// historical OpenGL lighting equation per vertex (emission, ambient and diffuse, lit in eye space
// and clamped to [0, 1] as fixed-function OpenGL clamped its vertex colours); pgl_hybrid.frag adds
// the specular term, evaluated per fragment, where a highlight's per-vertex error lives. Material
// maps of the Gouraud terms are sampled at the vertex's texture coordinates. Standalone: compiles
// as-is in any GL 3.3 core app; compile it with the same defines as the fragment stage. The
// equation, its defined answers, the material sources, the uniforms and the knobs are documented
// in the included sections below.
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
//   vec4 v_primary         the lit, clamped Gouraud colour of the vertex (the primary colour)
//   vec4 v_back_primary    the same for back faces: u_back_material, the normal reversed
//                          (only if PGL_TWO_SIDED)
//   vec3 v_position        eye-space position (only if PGL_SPECULAR_NEEDS_POSITION)
//   vec3 v_normal          eye-space normal, not normalised (only if PGL_USE_SPECULAR)
//   vec4 v_color           the vertex colour (only if PGL_SPECULAR_NEEDS_COLOR)
//   vec2 v_texcoord        texture coordinates (only if PGL_SPECULAR_NEEDS_TEXCOORD)
//   float v_gloss          the vertex gloss (only if PGL_NEEDS_GLOSS)

#include "pgl_config.glsl"
#if PGL_LIGHT_TEXTURE
#error "pygl_lighting: the hybrid pair reads at most 8 lights, from the light block (no PGL_LIGHT_TEXTURE)"
#endif
#define PGL_STAGE_TERMS PGL_GOURAUD_TERMS
#include "pgl_parameters.glsl"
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

out vec4 v_primary;
#if PGL_TWO_SIDED
out vec4 v_back_primary;
#endif
#if PGL_SPECULAR_NEEDS_POSITION
out vec3 v_position;
#endif
#if PGL_USE_SPECULAR
out vec3 v_normal;
#endif
#if PGL_SPECULAR_NEEDS_COLOR
out vec4 v_color;
#endif
#if PGL_SPECULAR_NEEDS_TEXCOORD
out vec2 v_texcoord;
#endif
#if PGL_NEEDS_GLOSS
out float v_gloss;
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
    vec3 no_specular;  // this stage sums no specular term
    v_primary = pgl_shade(pgl_surface_material(u_material, color, gloss, uv), position_eye.xyz, normal, no_specular);
#if PGL_TWO_SIDED
    v_back_primary = pgl_shade(pgl_surface_material(u_back_material, color, gloss, uv), position_eye.xyz, -normal,
                               no_specular);
#endif
#if PGL_SPECULAR_NEEDS_POSITION
    v_position = position_eye.xyz;
#endif
#if PGL_USE_SPECULAR
    v_normal = normal;
#endif
#if PGL_SPECULAR_NEEDS_COLOR
    v_color = color;
#endif
#if PGL_SPECULAR_NEEDS_TEXCOORD
    v_texcoord = uv;
#endif
#if PGL_NEEDS_GLOSS
    v_gloss = gloss;
#endif
    gl_Position = u_projection * position_eye;
}

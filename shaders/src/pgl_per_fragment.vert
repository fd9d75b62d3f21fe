#version 330 core
// pgl_per_fragment.vert - vertex stage of per-fragment lighting (Phong shading), pygl_lighting.
//
// Transforms the vertex to eye space, where pgl_per_fragment.frag evaluates the historical
// OpenGL lighting equation per fragment, and passes on the material attributes it uses.
// Standalone: compiles as-is in any GL 3.3 core app. Compile it with the same defines as the
// fragment stage: they decide which attributes and varyings exist.
//
// Attributes
//   layout(location = 0) in vec3 a_position   object-space position
//   layout(location = 1) in vec3 a_normal     object-space normal (only if PGL_NEEDS_NORMAL)
//   layout(location = 2) in vec4 a_color      vertex colour (only if PGL_NEEDS_COLOR: a colour
//                                             term from the vertex)
//   layout(location = 3) in vec2 a_texcoord   texture coordinates, (0, 0) at the image's
//                                             bottom left (only if PGL_NEEDS_TEXCOORD)
//   layout(location = 4) in float a_gloss     gloss in [0, 1] (only if PGL_NEEDS_GLOSS)
// Uniforms
//   mat4 u_model_view      object -> eye space
//   mat4 u_projection      eye -> clip space
//   mat3 u_normal_matrix   inverse transpose of mat3(u_model_view): keeps normals perpendicular
//                          to surfaces under non-uniform scale (only if PGL_NEEDS_NORMAL)
// Outputs (varyings)
//   vec3 v_position        eye-space position (only if PGL_NEEDS_POSITION: point or spot lights, or
//                          specular with a local viewer)
//   vec3 v_normal          eye-space normal, not normalised (only if PGL_NEEDS_NORMAL: diffuse or specular)
//   vec4 v_color, vec2 v_texcoord, float v_gloss   the attributes above, where used

#include "pgl_config.glsl"

layout(location = 0) in vec3 a_position;

uniform mat4 u_model_view;
uniform mat4 u_projection;

#if PGL_NEEDS_POSITION
out vec3 v_position;
#endif

#if PGL_NEEDS_NORMAL
layout(location = 1) in vec3 a_normal;
uniform mat3 u_normal_matrix;
out vec3 v_normal;
#endif
#if PGL_NEEDS_COLOR
layout(location = 2) in vec4 a_color;
out vec4 v_color;
#endif
#if PGL_NEEDS_TEXCOORD
layout(location = 3) in vec2 a_texcoord;
out vec2 v_texcoord;
#endif
#if PGL_NEEDS_GLOSS
layout(location = 4) in float a_gloss;
out float v_gloss;
#endif

void main()
{
    vec4 position_eye = u_model_view * vec4(a_position, 1.0);
#if PGL_NEEDS_POSITION
    v_position = position_eye.xyz;
#endif
#if PGL_NEEDS_NORMAL
    v_normal = u_normal_matrix * a_normal;
#endif
#if PGL_NEEDS_COLOR
    v_color = a_color;
#endif
#if PGL_NEEDS_TEXCOORD
    v_texcoord = a_texcoord;
#endif
#if PGL_NEEDS_GLOSS
    v_gloss = a_gloss;
#endif
    gl_Position = u_projection * position_eye;
}

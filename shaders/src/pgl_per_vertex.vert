#version 330 core
// pgl_per_vertex.vert - the historical OpenGL lighting equation per vertex (Gouraud shading),
// as fixed-function OpenGL did it: each vertex is lit in eye space and its colour clamped to
// [0, 1]; pgl_per_vertex.frag then shows the interpolated colour. Standalone: compiles as-is in
// any GL 3.3 core app. The equation, its defined answers, the uniforms and the knobs are
// documented in the included sections below.
//
// Attributes
//   layout(location = 0) in vec3 a_position   object-space position
//   layout(location = 1) in vec3 a_normal     object-space normal (only if PGL_NEEDS_NORMAL)
// Uniforms (besides the lighting ones)
//   mat4 u_model_view      object -> eye space
//   mat4 u_projection      eye -> clip space
//   mat3 u_normal_matrix   inverse transpose of mat3(u_model_view) (only if PGL_NEEDS_NORMAL)
// Outputs (varyings)
//   vec4 v_color           the lit, clamped vertex colour
//   vec4 v_back_color      the same for back faces: u_back_material, the normal reversed
//                          (only if PGL_TWO_SIDED)

#include "pgl_config.glsl"
#include "pgl_lighting.glsl"

layout(location = 0) in vec3 a_position;

uniform mat4 u_model_view;
uniform mat4 u_projection;

#if PGL_NEEDS_NORMAL
layout(location = 1) in vec3 a_normal;
uniform mat3 u_normal_matrix;
#endif

out vec4 v_color;
#if PGL_TWO_SIDED
out vec4 v_back_color;
#endif

void main()
{
    vec4 position_eye = u_model_view * vec4(a_position, 1.0);
#if PGL_NEEDS_NORMAL
    vec3 normal = u_normal_matrix * a_normal;
#else
    vec3 normal = vec3(0.0);
#endif
    v_color = pgl_shade(u_material, position_eye.xyz, normal);
#if PGL_TWO_SIDED
    v_back_color = pgl_shade(u_back_material, position_eye.xyz, -normal);
#endif
    gl_Position = u_projection * position_eye;
}

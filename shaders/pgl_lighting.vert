#version 330 core
// pgl_lighting.vert - vertex stage of the historical OpenGL lighting equation (pygl_lighting).
//
// Transforms the vertex to eye space, where pgl_lighting.frag evaluates the lighting per fragment
// (Phong shading). Standalone: compiles as-is in any GL 3.3 core application.
//
// Attributes
//   layout(location = 0) in vec3 a_position   object-space position
//   layout(location = 1) in vec3 a_normal     object-space normal (only if PGL_VARYING_NORMAL)
// Uniforms
//   mat4 u_model_view      object -> eye space
//   mat4 u_projection      eye -> clip space
//   mat3 u_normal_matrix   inverse transpose of mat3(u_model_view): keeps normals perpendicular
//                          to surfaces under non-uniform scale
// Outputs (varyings)
//   vec3 v_position        eye-space position (only if PGL_VARYING_POSITION)
//   vec3 v_normal          eye-space normal, not normalised (only if PGL_VARYING_NORMAL)
// Defines (each optional; the default is in brackets)
//   PGL_VARYING_POSITION [1]  emit v_position (needed for positional lights and specular)
//   PGL_VARYING_NORMAL   [1]  read a_normal, emit v_normal (needed for diffuse and specular)

#ifndef PGL_VARYING_POSITION
#define PGL_VARYING_POSITION 1
#endif
#ifndef PGL_VARYING_NORMAL
#define PGL_VARYING_NORMAL 1
#endif

layout(location = 0) in vec3 a_position;

uniform mat4 u_model_view;
uniform mat4 u_projection;

#if PGL_VARYING_POSITION
out vec3 v_position;
#endif

#if PGL_VARYING_NORMAL
layout(location = 1) in vec3 a_normal;
uniform mat3 u_normal_matrix;
out vec3 v_normal;
#endif

void main()
{
    vec4 position_eye = u_model_view * vec4(a_position, 1.0);
#if PGL_VARYING_POSITION
    v_position = position_eye.xyz;
#endif
#if PGL_VARYING_NORMAL
    v_normal = u_normal_matrix * a_normal;
#endif
    gl_Position = u_projection * position_eye;
}

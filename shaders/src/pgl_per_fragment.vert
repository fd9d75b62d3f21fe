#version 330 core
// pgl_per_fragment.vert - vertex stage of per-fragment lighting (Phong shading), pygl_lighting.
//
// Transforms the vertex to eye space, where pgl_per_fragment.frag evaluates the historical
// OpenGL lighting equation per fragment. Standalone: compiles as-is in any GL 3.3 core app.
// Compile it with the same defines as the fragment stage: they decide which varyings exist.
//
// Attributes
//   layout(location = 0) in vec3 a_position   object-space position
//   layout(location = 1) in vec3 a_normal     object-space normal (only if PGL_NEEDS_NORMAL)
// Uniforms
//   mat4 u_model_view      object -> eye space
//   mat4 u_projection      eye -> clip space
//   mat3 u_normal_matrix   inverse transpose of mat3(u_model_view): keeps normals perpendicular
//                          to surfaces under non-uniform scale (only if PGL_NEEDS_NORMAL)
// Outputs (varyings)
//   vec3 v_position        eye-space position (only if PGL_NEEDS_POSITION: point or spot lights, or
//                          specular with a local viewer)
//   vec3 v_normal          eye-space normal, not normalised (only if PGL_NEEDS_NORMAL: diffuse or specular)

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

void main()
{
    vec4 position_eye = u_model_view * vec4(a_position, 1.0);
#if PGL_NEEDS_POSITION
    v_position = position_eye.xyz;
#endif
#if PGL_NEEDS_NORMAL
    v_normal = u_normal_matrix * a_normal;
#endif
    gl_Position = u_projection * position_eye;
}

#version 330 core
// pgl_per_fragment.frag - the historical OpenGL lighting equation per fragment (Phong shading),
// pygl_lighting. Standalone: compiles as-is in any GL 3.3 core app. The equation, its defined
// answers, the uniforms and the knobs are documented in the included sections below.
//
// Inputs (varyings from pgl_per_fragment.vert)
//   vec3 v_position   eye-space position (only if PGL_NEEDS_POSITION: point or spot lights, or
//                     specular with a local viewer)
//   vec3 v_normal     eye-space normal   (only if PGL_NEEDS_NORMAL: diffuse or specular)
// Outputs
//   layout(location = 0) out vec4 o_color
//   layout(location = 1) out ivec2 o_id   (u_object_id, gl_PrimitiveID), only if PGL_OUTPUT_ID

#include "pgl_config.glsl"
#include "pgl_lighting.glsl"
#include "pgl_coverage.glsl"

#if PGL_NEEDS_POSITION
in vec3 v_position;
#endif
#if PGL_NEEDS_NORMAL
in vec3 v_normal;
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
#if PGL_TWO_SIDED
    o_color = gl_FrontFacing ? pgl_shade(u_material, P, normal) : pgl_shade(u_back_material, P, -normal);
#else
    o_color = pgl_shade(u_material, P, normal);
#endif
    pgl_write_coverage();
}

#version 330 core
// pgl_per_vertex.frag - fragment stage of per-vertex lighting (Gouraud shading), pygl_lighting:
// the colours pgl_per_vertex.vert computed at the vertices, interpolated, then the texture
// environment. Standalone: compiles as-is in any GL 3.3 core app; compile it with the same
// defines as the vertex stage.
//
// Inputs
//   vec4 v_color        the interpolated primary colour; its alpha is read only if
//                       PGL_VARYING_ALPHA, otherwise it is u_material.diffuse.a, the same at every
//                       vertex (an interpolated constant costs llvmpipe a second, flat, input slot)
//   vec4 v_back_color   the same for back faces (only if PGL_TWO_SIDED; u_back_material.diffuse.a)
//   vec3 v_secondary, v_back_secondary   the specular colours (only if PGL_SPLIT_SPECULAR)
//   vec2 v_texcoord     texture coordinates (only if PGL_MODULATE_TEXTURE)
// Outputs
//   layout(location = 0) out vec4 o_color
//   layout(location = 1) out ivec2 o_id   (u_object_id, gl_PrimitiveID), only if PGL_OUTPUT_ID

#include "pgl_config.glsl"
#include "pgl_parameters.glsl"
#include "pgl_texture_env.glsl"
#include "pgl_coverage.glsl"

in vec4 v_color;
#if PGL_TWO_SIDED
in vec4 v_back_color;
#endif
#if PGL_SPLIT_SPECULAR
in vec3 v_secondary;
#if PGL_TWO_SIDED
in vec3 v_back_secondary;
#endif
#endif
#if PGL_MODULATE_TEXTURE
in vec2 v_texcoord;
#endif

layout(location = 0) out vec4 o_color;

void main()
{
#if PGL_TWO_SIDED
    vec4 primary = gl_FrontFacing ? v_color : v_back_color;
#else
    vec4 primary = v_color;
#endif
#if !PGL_VARYING_ALPHA && PGL_TWO_SIDED
    primary.a = gl_FrontFacing ? u_material.diffuse.a : u_back_material.diffuse.a;
#elif !PGL_VARYING_ALPHA
    primary.a = u_material.diffuse.a;
#endif
#if PGL_SPLIT_SPECULAR && PGL_TWO_SIDED
    vec3 secondary = gl_FrontFacing ? v_secondary : v_back_secondary;
#elif PGL_SPLIT_SPECULAR
    vec3 secondary = v_secondary;
#else
    vec3 secondary = vec3(0.0);
#endif
#if PGL_MODULATE_TEXTURE
    vec2 uv = v_texcoord;
#else
    vec2 uv = vec2(0.0);
#endif
    o_color = pgl_texture_environment(primary, secondary, uv);
    pgl_write_coverage();
}

#version 330 core
// pgl_per_vertex.frag - fragment stage of per-vertex lighting (Gouraud shading), pygl_lighting:
// the colour pgl_per_vertex.vert computed at the vertices, interpolated. Standalone: compiles
// as-is in any GL 3.3 core app; compile it with the same defines as the vertex stage.
//
// Inputs
//   vec4 v_color        the interpolated vertex colour
//   vec4 v_back_color   the same for back faces (only if PGL_TWO_SIDED)
// Outputs
//   layout(location = 0) out vec4 o_color
//   layout(location = 1) out ivec2 o_id   (u_object_id, gl_PrimitiveID), only if PGL_OUTPUT_ID

#include "pgl_config.glsl"
#include "pgl_coverage.glsl"

in vec4 v_color;
#if PGL_TWO_SIDED
in vec4 v_back_color;
#endif

layout(location = 0) out vec4 o_color;

void main()
{
#if PGL_TWO_SIDED
    o_color = gl_FrontFacing ? v_color : v_back_color;
#else
    o_color = v_color;
#endif
    pgl_write_coverage();
}

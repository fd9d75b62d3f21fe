#version 330 core
// Generated from shaders/src/pgl_per_vertex.frag by `python -m pygl_lighting.shaders`: edit that source.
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

// ---- pgl_config.glsl: the knobs (pygl_lighting) -------------------------------------------
// Every knob is optional; compile both stages of a pair with the same defines.
//   PGL_NUM_DIRECTIONAL_LIGHTS [1]   0..8
//   PGL_NUM_POSITIONAL_LIGHTS  [1]   0..8 point lights (no cone)
//   PGL_NUM_SPOT_LIGHTS        [0]   0..8 spotlights (positional, with a cone); at most 8 lights in all
//   PGL_LOCAL_VIEWER [1]       1: V = normalize(eye - P) (the lecture); 0: V = (0, 0, 1) in eye
//                              space, OpenGL's default viewer at infinity
//   PGL_SPECULAR_MODEL  [PGL_BLINN_PHONG]   PGL_PHONG (1) or PGL_BLINN_PHONG (2)
//   PGL_ATTENUATION_CLAMP [1]  1: min(1, 1/(...)) as in the lecture; 0: OpenGL 2.1's unclamped form
//   PGL_USE_EMISSION [1], PGL_USE_AMBIENT [1], PGL_USE_DIFFUSE [1], PGL_USE_SPECULAR [1]
//                              0 removes the term (for scenes where it is zero)
//   PGL_TWO_SIDED [0]          1: back faces (gl_FrontFacing false) are lit with u_back_material
//                              and the normal reversed (GL_LIGHT_MODEL_TWO_SIDE); 0: like front faces
//   PGL_OUTPUT_ID [0]          1 adds the coverage output o_id used by the pygl_lighting oracle

#ifndef PGL_NUM_DIRECTIONAL_LIGHTS
#define PGL_NUM_DIRECTIONAL_LIGHTS 1
#endif
#ifndef PGL_NUM_POSITIONAL_LIGHTS
#define PGL_NUM_POSITIONAL_LIGHTS 1
#endif
#ifndef PGL_NUM_SPOT_LIGHTS
#define PGL_NUM_SPOT_LIGHTS 0
#endif
#ifndef PGL_LOCAL_VIEWER
#define PGL_LOCAL_VIEWER 1
#endif
#define PGL_PHONG 1
#define PGL_BLINN_PHONG 2
#ifndef PGL_SPECULAR_MODEL
#define PGL_SPECULAR_MODEL PGL_BLINN_PHONG
#endif
#ifndef PGL_ATTENUATION_CLAMP
#define PGL_ATTENUATION_CLAMP 1
#endif
#ifndef PGL_USE_EMISSION
#define PGL_USE_EMISSION 1
#endif
#ifndef PGL_USE_AMBIENT
#define PGL_USE_AMBIENT 1
#endif
#ifndef PGL_USE_DIFFUSE
#define PGL_USE_DIFFUSE 1
#endif
#ifndef PGL_USE_SPECULAR
#define PGL_USE_SPECULAR 1
#endif
#ifndef PGL_TWO_SIDED
#define PGL_TWO_SIDED 0
#endif
#ifndef PGL_OUTPUT_ID
#define PGL_OUTPUT_ID 0
#endif

#define PGL_FIRST_SPOT_LIGHT (PGL_NUM_DIRECTIONAL_LIGHTS + PGL_NUM_POSITIONAL_LIGHTS)
#define PGL_NUM_LIGHTS (PGL_FIRST_SPOT_LIGHT + PGL_NUM_SPOT_LIGHTS)
#if PGL_NUM_DIRECTIONAL_LIGHTS < 0 || PGL_NUM_POSITIONAL_LIGHTS < 0 || PGL_NUM_SPOT_LIGHTS < 0 || PGL_NUM_LIGHTS > 8
#error "pygl_lighting: light counts must be >= 0 and at most 8 lights in all"
#endif
#if PGL_SPECULAR_MODEL != PGL_PHONG && PGL_SPECULAR_MODEL != PGL_BLINN_PHONG
#error "pygl_lighting: PGL_SPECULAR_MODEL must be PGL_PHONG or PGL_BLINN_PHONG"
#endif

// What the enabled terms need: the surface normal, and the surface position.
#define PGL_NEEDS_NORMAL (PGL_USE_DIFFUSE || PGL_USE_SPECULAR)
#define PGL_NEEDS_POSITION ((PGL_USE_SPECULAR && PGL_LOCAL_VIEWER) || PGL_NUM_POSITIONAL_LIGHTS > 0 || PGL_NUM_SPOT_LIGHTS > 0)
// ---- end of pgl_config.glsl ----------------------------------------------------------------
// ---- pgl_coverage.glsl: the coverage output the pygl_lighting oracle reads ------------------
#if PGL_OUTPUT_ID
uniform int u_object_id;
layout(location = 1) out ivec2 o_id;
#endif

/// Writes (u_object_id, gl_PrimitiveID) to o_id when PGL_OUTPUT_ID; nothing otherwise.
void pgl_write_coverage()
{
#if PGL_OUTPUT_ID
    o_id = ivec2(u_object_id, gl_PrimitiveID);
#endif
}
// ---- end of pgl_coverage.glsl --------------------------------------------------------------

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

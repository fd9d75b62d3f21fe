#version 330 core
// Generated from shaders/src/pgl_per_fragment.vert by `python -m pygl_lighting.shaders`: edit that source.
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

#version 300 es
// GLSL ES 3.00 (WebGL2) made from shaders/pgl_per_vertex.frag by `python -m pygl_lighting.shaders`; PGL_OUTPUT_ID needs `in int a_primitive_id` (location 5), the triangle's index at each vertex of a de-indexed mesh.
precision highp float;
precision highp int;
precision highp sampler2D;
precision highp isampler2D;
#ifdef PGL_OUTPUT_ID
#if PGL_OUTPUT_ID
flat in int v_primitive_id;
#endif
#endif
// Generated from shaders/src/pgl_per_vertex.frag by `python -m pygl_lighting.shaders`: edit that source.
// pgl_per_vertex.frag - fragment stage of per-vertex lighting (Gouraud shading), pygl_lighting:
// the colours pgl_per_vertex.vert computed at the vertices, interpolated, then the texture
// environment. Standalone: compiles as-is in any WebGL2 or OpenGL ES 3.0 app; compile it with the same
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
//   layout(location = 1) out ivec2 o_id   (u_object_id, v_primitive_id), only if PGL_OUTPUT_ID

// ---- pgl_config.glsl: the knobs (pygl_lighting) -------------------------------------------
// Every knob is optional; compile both stages of a pair with the same defines.
//   PGL_NUM_DIRECTIONAL_LIGHTS [1]   0..8 directional lights (position.w = 0)
//   PGL_NUM_POINT_LIGHTS       [1]   0..8 point lights (positional, position.w = 1, no cone)
//   PGL_NUM_SPOT_LIGHTS        [0]   0..8 spotlights (positional, with a cone); at most 8 lights in all
//   PGL_LIGHT_TEXTURE [0]      1: any number of lights of any type from u_light_texture, each stage
//                              looping over a list of them in u_light_list (pgl_light_list.glsl);
//                              2: the same, every light a point light (faster loops); the
//                              PGL_NUM_*_LIGHTS must then be 0
//   PGL_LOCAL_VIEWER [1]       1: V = normalize(eye - P) (the lecture); 0: V = (0, 0, 1) in eye
//                              space, OpenGL's default viewer at infinity
//   PGL_SPECULAR_MODEL  [PGL_BLINN_PHONG]   PGL_PHONG (1) or PGL_BLINN_PHONG (2)
//   PGL_ATTENUATION_CLAMP [1]  1: min(1, 1/(...)) as in the lecture; 0: OpenGL 2.1's unclamped form
//   PGL_LIGHT_ATTENUATION [1]  0: every positional light has c = (1, 0, 0) (f_att = 1): not read;
//                              1: each light's own; 2: every positional light has the same c,
//                              read once, from the first positional light (u_light[PGL_NUM_DIRECTIONAL_LIGHTS])
//   PGL_LIGHT_AMBIENT [1]      0: every light's ambient colour is 0: the lights' ambient term is left out
//   PGL_LIGHT_ONE_COLOR [0]    1: every light's specular colour equals its diffuse colour (OpenGL's
//                              defaults): one colour a light is read, for both terms
//   PGL_LIGHT_PRODUCTS [0]     1: each light's ambient, diffuse and specular colours are already
//                              multiplied by u_material's (OpenGL's gl_FrontLightProduct), and
//                              u_light_model_ambient is (a_global + the directional lights' I_a) * k_a,
//                              their own ambient 0; the material's sources still multiply. One-sided,
//                              and from the light block only
//   PGL_USE_EMISSION [1], PGL_USE_AMBIENT [1], PGL_USE_DIFFUSE [1], PGL_USE_SPECULAR [1]
//                              0 removes the term (for scenes where it is zero)
//   PGL_TWO_SIDED [0]          1: back faces (gl_FrontFacing false) are lit with u_back_material
//                              and the normal reversed (GL_LIGHT_MODEL_TWO_SIDE); 0: like front faces
//   PGL_OUTPUT_ID [0]          1 adds the coverage output o_id used by the pygl_lighting oracle
//   PGL_EMISSION_SOURCE, PGL_AMBIENT_SOURCE, PGL_DIFFUSE_SOURCE, PGL_SPECULAR_SOURCE,
//   PGL_SHININESS_SOURCE [PGL_FROM_OBJECT]   where each material term comes from:
//                              PGL_FROM_OBJECT (0): u_material's constant alone;
//                              PGL_FROM_VERTEX (1): the constant times the vertex colour a_color
//                                (shininess: times the vertex gloss a_gloss in [0, 1]);
//                              PGL_FROM_TEXTURE (2): the constant times the texel of
//                                u_<term>_map at a_texcoord (shininess: times its red channel)
//   PGL_MODULATE_TEXTURE [0]   1: u_modulate_map multiplies the lit colour (GL_MODULATE)
//   PGL_SEPARATE_SPECULAR [0]  1: the specular sum is kept apart and added after the texture's
//                              modulation (GL_SEPARATE_SPECULAR_COLOR); 0: one sum (GL_SINGLE_COLOR)

#ifndef PGL_NUM_DIRECTIONAL_LIGHTS
#define PGL_NUM_DIRECTIONAL_LIGHTS 1
#endif
#ifndef PGL_NUM_POINT_LIGHTS
#define PGL_NUM_POINT_LIGHTS 1
#endif
#ifndef PGL_NUM_SPOT_LIGHTS
#define PGL_NUM_SPOT_LIGHTS 0
#endif
#ifndef PGL_LIGHT_TEXTURE
#define PGL_LIGHT_TEXTURE 0
#endif
#ifndef PGL_LOCAL_VIEWER
#define PGL_LOCAL_VIEWER 1
#endif
#define PGL_PHONG 1
#define PGL_BLINN_PHONG 2
// The terms a stage's pgl_lighting sums (PGL_STAGE_TERMS, which each stage that includes
// pgl_lighting.glsl defines, not a knob): all of them, or those of one stage of the hybrid pair.
#define PGL_ALL_TERMS 0
#define PGL_GOURAUD_TERMS 1  // emission, ambient and diffuse: the hybrid's vertex stage
#define PGL_SPECULAR_TERMS 2  // the specular term alone, kept apart: the hybrid's fragment stage
#ifndef PGL_SPECULAR_MODEL
#define PGL_SPECULAR_MODEL PGL_BLINN_PHONG
#endif
#ifndef PGL_ATTENUATION_CLAMP
#define PGL_ATTENUATION_CLAMP 1
#endif
#ifndef PGL_LIGHT_ATTENUATION
#define PGL_LIGHT_ATTENUATION 1
#endif
#ifndef PGL_LIGHT_AMBIENT
#define PGL_LIGHT_AMBIENT 1
#endif
#ifndef PGL_LIGHT_ONE_COLOR
#define PGL_LIGHT_ONE_COLOR 0
#endif
#ifndef PGL_LIGHT_PRODUCTS
#define PGL_LIGHT_PRODUCTS 0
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
#define PGL_FROM_OBJECT 0
#define PGL_FROM_VERTEX 1
#define PGL_FROM_TEXTURE 2
#ifndef PGL_EMISSION_SOURCE
#define PGL_EMISSION_SOURCE PGL_FROM_OBJECT
#endif
#ifndef PGL_AMBIENT_SOURCE
#define PGL_AMBIENT_SOURCE PGL_FROM_OBJECT
#endif
#ifndef PGL_DIFFUSE_SOURCE
#define PGL_DIFFUSE_SOURCE PGL_FROM_OBJECT
#endif
#ifndef PGL_SPECULAR_SOURCE
#define PGL_SPECULAR_SOURCE PGL_FROM_OBJECT
#endif
#ifndef PGL_SHININESS_SOURCE
#define PGL_SHININESS_SOURCE PGL_FROM_OBJECT
#endif
#ifndef PGL_MODULATE_TEXTURE
#define PGL_MODULATE_TEXTURE 0
#endif
#ifndef PGL_SEPARATE_SPECULAR
#define PGL_SEPARATE_SPECULAR 0
#endif

#define PGL_FIRST_SPOT_LIGHT (PGL_NUM_DIRECTIONAL_LIGHTS + PGL_NUM_POINT_LIGHTS)
#define PGL_NUM_LIGHTS (PGL_FIRST_SPOT_LIGHT + PGL_NUM_SPOT_LIGHTS)
#if PGL_NUM_DIRECTIONAL_LIGHTS < 0 || PGL_NUM_POINT_LIGHTS < 0 || PGL_NUM_SPOT_LIGHTS < 0 || PGL_NUM_LIGHTS > 8
#error "pygl_lighting: light counts must be >= 0 and at most 8 lights in all"
#endif
#if PGL_LIGHT_TEXTURE != 0 && ((PGL_LIGHT_TEXTURE != 1 && PGL_LIGHT_TEXTURE != 2) || PGL_NUM_LIGHTS > 0)
#error "pygl_lighting: PGL_LIGHT_TEXTURE must be 0, 1 or 2, and with 1 or 2 every PGL_NUM_*_LIGHTS must be 0"
#endif
#if PGL_LIGHT_ATTENUATION < 0 || PGL_LIGHT_ATTENUATION > 2 || (PGL_LIGHT_ATTENUATION == 2 && PGL_LIGHT_TEXTURE)
#error "pygl_lighting: PGL_LIGHT_ATTENUATION must be 0, 1 or 2, and 2 (one attenuation, from the light block) not with PGL_LIGHT_TEXTURE"
#endif
#if PGL_LIGHT_PRODUCTS && (PGL_TWO_SIDED || PGL_LIGHT_TEXTURE)
#error "pygl_lighting: PGL_LIGHT_PRODUCTS holds one material's products in the light block: not with PGL_TWO_SIDED or PGL_LIGHT_TEXTURE"
#endif
#if PGL_SPECULAR_MODEL != PGL_PHONG && PGL_SPECULAR_MODEL != PGL_BLINN_PHONG
#error "pygl_lighting: PGL_SPECULAR_MODEL must be PGL_PHONG or PGL_BLINN_PHONG"
#endif
#if PGL_EMISSION_SOURCE < 0 || PGL_EMISSION_SOURCE > 2 || PGL_AMBIENT_SOURCE < 0 || PGL_AMBIENT_SOURCE > 2 || PGL_DIFFUSE_SOURCE < 0 || PGL_DIFFUSE_SOURCE > 2 || PGL_SPECULAR_SOURCE < 0 || PGL_SPECULAR_SOURCE > 2 || PGL_SHININESS_SOURCE < 0 || PGL_SHININESS_SOURCE > 2
#error "pygl_lighting: a PGL_*_SOURCE must be PGL_FROM_OBJECT, PGL_FROM_VERTEX or PGL_FROM_TEXTURE"
#endif

// What the enabled terms need: the surface normal, and the surface position.
#define PGL_NEEDS_NORMAL (PGL_USE_DIFFUSE || PGL_USE_SPECULAR)
#define PGL_NEEDS_POSITION ((PGL_USE_SPECULAR && PGL_LOCAL_VIEWER) || PGL_NUM_POINT_LIGHTS > 0 || PGL_NUM_SPOT_LIGHTS > 0 || PGL_LIGHT_TEXTURE)
// Where the enabled terms come from: the vertex colour, the vertex gloss, a map (texture coordinates).
#define PGL_EMISSION_FROM(source) (PGL_USE_EMISSION && PGL_EMISSION_SOURCE == source)
#define PGL_AMBIENT_FROM(source) (PGL_USE_AMBIENT && PGL_AMBIENT_SOURCE == source)
#define PGL_DIFFUSE_FROM(source) (PGL_USE_DIFFUSE && PGL_DIFFUSE_SOURCE == source)
#define PGL_SPECULAR_FROM(source) (PGL_USE_SPECULAR && PGL_SPECULAR_SOURCE == source)
#define PGL_SHININESS_FROM(source) (PGL_USE_SPECULAR && PGL_SHININESS_SOURCE == source)
#define PGL_NEEDS_COLOR (PGL_EMISSION_FROM(PGL_FROM_VERTEX) || PGL_AMBIENT_FROM(PGL_FROM_VERTEX) || PGL_DIFFUSE_FROM(PGL_FROM_VERTEX) || PGL_SPECULAR_FROM(PGL_FROM_VERTEX))
#define PGL_NEEDS_GLOSS PGL_SHININESS_FROM(PGL_FROM_VERTEX)
#define PGL_MATERIAL_MAPS (PGL_EMISSION_FROM(PGL_FROM_TEXTURE) || PGL_AMBIENT_FROM(PGL_FROM_TEXTURE) || PGL_DIFFUSE_FROM(PGL_FROM_TEXTURE) || PGL_SPECULAR_FROM(PGL_FROM_TEXTURE) || PGL_SHININESS_FROM(PGL_FROM_TEXTURE))
#define PGL_NEEDS_TEXCOORD (PGL_MATERIAL_MAPS || PGL_MODULATE_TEXTURE)
// Whether the result's alpha k_d.a varies over a surface: only with the diffuse term from the
// vertex colour or a map; otherwise it is u_material's (u_back_material's) constant.
#define PGL_VARYING_ALPHA (PGL_DIFFUSE_FROM(PGL_FROM_VERTEX) || PGL_DIFFUSE_FROM(PGL_FROM_TEXTURE))
// Separate specular only matters with the specular term on.
#define PGL_SPLIT_SPECULAR (PGL_SEPARATE_SPECULAR && PGL_USE_SPECULAR)
// What the hybrid's fragment stage reads for the specular term (the vertex stage reads the rest).
#define PGL_SPECULAR_NEEDS_POSITION (PGL_USE_SPECULAR && PGL_NEEDS_POSITION)
#define PGL_SPECULAR_NEEDS_COLOR PGL_SPECULAR_FROM(PGL_FROM_VERTEX)
#define PGL_SPECULAR_NEEDS_TEXCOORD (PGL_SPECULAR_FROM(PGL_FROM_TEXTURE) || PGL_SHININESS_FROM(PGL_FROM_TEXTURE) || PGL_MODULATE_TEXTURE)
// ---- end of pgl_config.glsl ----------------------------------------------------------------
// ---- pgl_parameters.glsl: the equation's uniforms, named as OpenGL's built-ins (pygl_lighting) ----
//
// Uniforms
//   pgl_MaterialParameters u_material   field names as GL's gl_MaterialParameters
//   pgl_MaterialParameters u_back_material   for back faces (only if PGL_TWO_SIDED)
//   vec4 u_light_model_ambient          global ambient (GL_LIGHT_MODEL_AMBIENT)
//   uniform block pgl_LightBlock (std140) { pgl_LightSourceParameters u_light[PGL_NUM_LIGHTS]; }
//       field names as GL's gl_LightSourceParameters; the directional lights come first
//       (position.w = 0, position.xyz points towards the light), then the point lights
//       (position.w = 1, eye-space position), then the spotlights (also spotDirection, eye
//       space; spotExponent; spotCosCutoff = cos(cutoff)). 96 bytes per light, no hidden padding.

struct pgl_LightSourceParameters {
    vec4 ambient;                // I_ambient  (RGB; A unused)
    vec4 diffuse;                // I_diffuse
    vec4 specular;               // I_specular
    vec4 position;               // w = 0: direction towards the light; w = 1: position
    vec3 spotDirection;          // D: the cone's axis, from the light (spotlights)
    float spotExponent;          // e (spotlights)
    float spotCosCutoff;         // cos(cutoff angle) (spotlights)
    float constantAttenuation;   // c0
    float linearAttenuation;     // c1
    float quadraticAttenuation;  // c2
};

struct pgl_MaterialParameters {
    vec4 emission;   // k_emission
    vec4 ambient;    // k_ambient
    vec4 diffuse;    // k_diffuse; its alpha is the result's alpha
    vec4 specular;   // k_specular
    float shininess; // n
};

uniform pgl_MaterialParameters u_material;
#if PGL_TWO_SIDED
uniform pgl_MaterialParameters u_back_material;
#endif
uniform vec4 u_light_model_ambient;

#if PGL_NUM_LIGHTS > 0
layout(std140) uniform pgl_LightBlock {
    pgl_LightSourceParameters u_light[PGL_NUM_LIGHTS];
};
#endif
// ---- end of pgl_parameters.glsl ------------------------------------------------------------
// ---- pgl_texture_env.glsl: the texture environment and colour sum (pygl_lighting) -----------
//
//   result = vec4(min(primary.rgb * T.rgb + secondary, 1), primary.a * T.a)
// OpenGL 2.1's GL_MODULATE with its colour sum: T is the texel of u_modulate_map at the
// fragment's texture coordinates (1 without PGL_MODULATE_TEXTURE), secondary the separate
// specular colour (0 without PGL_SEPARATE_SPECULAR). Sampled at level 0 (no mipmaps).
//
// Uniforms
//   sampler2D u_modulate_map   (only if PGL_MODULATE_TEXTURE)

#if PGL_MODULATE_TEXTURE
uniform sampler2D u_modulate_map;
#endif

/// The fragment's colour from the lit primary and secondary colours (see above).
vec4 pgl_texture_environment(vec4 primary, vec3 secondary, vec2 uv)
{
#if PGL_MODULATE_TEXTURE
    primary *= textureLod(u_modulate_map, uv, 0.0);
#endif
    return vec4(min(primary.rgb + secondary, 1.0), primary.a);
}
// ---- end of pgl_texture_env.glsl -----------------------------------------------------------
// ---- pgl_coverage.glsl: the coverage output the pygl_lighting oracle reads ------------------
#if PGL_OUTPUT_ID
uniform int u_object_id;
layout(location = 1) out ivec2 o_id;
#endif

/// Writes (u_object_id, v_primitive_id) to o_id when PGL_OUTPUT_ID; nothing otherwise.
void pgl_write_coverage()
{
#if PGL_OUTPUT_ID
    o_id = ivec2(u_object_id, v_primitive_id);
#endif
}
// ---- end of pgl_coverage.glsl --------------------------------------------------------------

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

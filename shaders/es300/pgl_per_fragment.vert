#version 300 es
// GLSL ES 3.00 (WebGL2) made from shaders/pgl_per_fragment.vert by `python -m pygl_lighting.shaders`; PGL_OUTPUT_ID needs `in int a_primitive_id` (location 5), the triangle's index at each vertex of a de-indexed mesh.
precision highp float;
precision highp int;
precision highp sampler2D;
precision highp isampler2D;
#ifdef PGL_OUTPUT_ID
#if PGL_OUTPUT_ID
layout(location = 5) in int a_primitive_id;
flat out int v_primitive_id;
#endif
#endif
// Generated from shaders/src/pgl_per_fragment.vert by `python -m pygl_lighting.shaders`: edit that source.
// pgl_per_fragment.vert - vertex stage of per-fragment lighting (Phong shading), pygl_lighting.
//
// Transforms the vertex to eye space, where pgl_per_fragment.frag evaluates the historical
// OpenGL lighting equation per fragment, and passes on the material attributes it uses.
// Standalone: compiles as-is in any WebGL2 or OpenGL ES 3.0 app. Compile it with the same defines as the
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
#ifdef PGL_OUTPUT_ID
#if PGL_OUTPUT_ID
    v_primitive_id = a_primitive_id;
#endif
#endif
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

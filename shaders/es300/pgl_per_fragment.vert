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

// ---- pgl_config.glsl: the knobs (pygl_lighting) ----------------------------------------
// Generated from pygl_lighting/knobs.py by `python -m pygl_lighting.shaders`: edit that table.
// Every knob is optional; compile both stages of a pair with the same defines.

// The values knobs take.
#define PGL_PHONG 1  // PGL_SPECULAR_MODEL: (R*V)^n
#define PGL_BLINN_PHONG 2  // PGL_SPECULAR_MODEL: (N*H)^n
#define PGL_FROM_OBJECT 0  // a material term's source: u_material's constant alone
#define PGL_FROM_VERTEX 1  // a material term's source: the constant times the vertex colour (gloss)
#define PGL_FROM_TEXTURE 2  // a material term's source: the constant times its map's texel
#define PGL_ALL_TERMS 0  // PGL_STAGE_TERMS: every term
#define PGL_GOURAUD_TERMS 1  // PGL_STAGE_TERMS: emission, ambient and diffuse (the hybrid's vertex stage)
#define PGL_SPECULAR_TERMS 2  // PGL_STAGE_TERMS: the specular term alone, kept apart (the hybrid's fragment stage)

// The knobs: [default] and meaning.
// PGL_NUM_DIRECTIONAL_LIGHTS [1]: 0-8 directional lights (w = 0)
#ifndef PGL_NUM_DIRECTIONAL_LIGHTS
#define PGL_NUM_DIRECTIONAL_LIGHTS 1
#endif
// PGL_NUM_POINT_LIGHTS [1]: 0-8 point lights (positional, no cone)
#ifndef PGL_NUM_POINT_LIGHTS
#define PGL_NUM_POINT_LIGHTS 1
#endif
// PGL_NUM_SPOT_LIGHTS [0]: 0-8 spotlights (positional, with a cone); at most 8 lights in all (#error
//     otherwise)
#ifndef PGL_NUM_SPOT_LIGHTS
#define PGL_NUM_SPOT_LIGHTS 0
#endif
// PGL_LIGHT_TEXTURE [0]: 1: any number of lights of any type from u_light_texture, through the light
//     lists of u_light_list (per vertex the vertex's, per fragment its view cluster's); 2: the same,
//     every light a point light (the loop's directional and cone paths compile away); the
//     PGL_NUM_*_LIGHTS must be 0
#ifndef PGL_LIGHT_TEXTURE
#define PGL_LIGHT_TEXTURE 0
#endif
// PGL_LOCAL_VIEWER [1]: 1: V = normalize(eye - P); 0: V = (0, 0, 1) in eye space, a viewer at infinity
//     (OpenGL's default)
#ifndef PGL_LOCAL_VIEWER
#define PGL_LOCAL_VIEWER 1
#endif
// PGL_SPECULAR_MODEL [PGL_BLINN_PHONG]: PGL_PHONG (1) or PGL_BLINN_PHONG (2)
#ifndef PGL_SPECULAR_MODEL
#define PGL_SPECULAR_MODEL PGL_BLINN_PHONG
#endif
// PGL_ATTENUATION_CLAMP [1]: 1: min(1, 1/(c0 + c1*d + c2*d^2)) (the lecture); 0: OpenGL 2.1's unclamped
//     form
#ifndef PGL_ATTENUATION_CLAMP
#define PGL_ATTENUATION_CLAMP 1
#endif
// PGL_LIGHT_ATTENUATION [1]: 0: every positional light has c = (1, 0, 0), so f_att = 1 and the
//     attenuation is not read; 1: each light's own; 2: every positional light has the same, read once
//     (the first positional light's; block only)
#ifndef PGL_LIGHT_ATTENUATION
#define PGL_LIGHT_ATTENUATION 1
#endif
// PGL_LIGHT_AMBIENT [1]: 0: every light's ambient colour is 0: the lights' ambient term is left out
//     (u_light_model_ambient stays)
#ifndef PGL_LIGHT_AMBIENT
#define PGL_LIGHT_AMBIENT 1
#endif
// PGL_LIGHT_ONE_COLOR [0]: 1: every light's specular colour equals its diffuse colour (OpenGL's
//     defaults): one colour a light is read
#ifndef PGL_LIGHT_ONE_COLOR
#define PGL_LIGHT_ONE_COLOR 0
#endif
// PGL_LIGHT_PRODUCTS [0]: 1: the block's colours are light x material products (gl_FrontLightProduct) and
//     u_light_model_ambient is (a_global + the directional lights' I_a) x k_a; one-sided, light block
//     only
#ifndef PGL_LIGHT_PRODUCTS
#define PGL_LIGHT_PRODUCTS 0
#endif
// PGL_USE_EMISSION [1]: 0 removes the emission term, and the attributes, varyings and uniforms only it
//     needs
#ifndef PGL_USE_EMISSION
#define PGL_USE_EMISSION 1
#endif
// PGL_USE_AMBIENT [1]: 0 removes the ambient term, and the attributes, varyings and uniforms only it
//     needs
#ifndef PGL_USE_AMBIENT
#define PGL_USE_AMBIENT 1
#endif
// PGL_USE_DIFFUSE [1]: 0 removes the diffuse term, and the attributes, varyings and uniforms only it
//     needs
#ifndef PGL_USE_DIFFUSE
#define PGL_USE_DIFFUSE 1
#endif
// PGL_USE_SPECULAR [1]: 0 removes the specular term, and the attributes, varyings and uniforms only it
//     needs
#ifndef PGL_USE_SPECULAR
#define PGL_USE_SPECULAR 1
#endif
// PGL_TWO_SIDED [0]: 1: back faces (!gl_FrontFacing) use u_back_material and the reversed normal
#ifndef PGL_TWO_SIDED
#define PGL_TWO_SIDED 0
#endif
// PGL_OUTPUT_ID [0]: 1 adds layout(location = 1) out ivec2 o_id = (u_object_id, the triangle's index),
//     the coverage the oracle reads
#ifndef PGL_OUTPUT_ID
#define PGL_OUTPUT_ID 0
#endif
// PGL_EMISSION_SOURCE [PGL_FROM_OBJECT]: where emission comes from: PGL_FROM_OBJECT (0), u_material's
//     constant; PGL_FROM_VERTEX (1), x a_color; PGL_FROM_TEXTURE (2), x the texel of u_emission_map
#ifndef PGL_EMISSION_SOURCE
#define PGL_EMISSION_SOURCE PGL_FROM_OBJECT
#endif
// PGL_AMBIENT_SOURCE [PGL_FROM_OBJECT]: where ambient comes from: PGL_FROM_OBJECT (0), u_material's
//     constant; PGL_FROM_VERTEX (1), x a_color; PGL_FROM_TEXTURE (2), x the texel of u_ambient_map
#ifndef PGL_AMBIENT_SOURCE
#define PGL_AMBIENT_SOURCE PGL_FROM_OBJECT
#endif
// PGL_DIFFUSE_SOURCE [PGL_FROM_OBJECT]: where diffuse comes from: PGL_FROM_OBJECT (0), u_material's
//     constant; PGL_FROM_VERTEX (1), x a_color; PGL_FROM_TEXTURE (2), x the texel of u_diffuse_map
#ifndef PGL_DIFFUSE_SOURCE
#define PGL_DIFFUSE_SOURCE PGL_FROM_OBJECT
#endif
// PGL_SPECULAR_SOURCE [PGL_FROM_OBJECT]: where specular comes from: PGL_FROM_OBJECT (0), u_material's
//     constant; PGL_FROM_VERTEX (1), x a_color; PGL_FROM_TEXTURE (2), x the texel of u_specular_map
#ifndef PGL_SPECULAR_SOURCE
#define PGL_SPECULAR_SOURCE PGL_FROM_OBJECT
#endif
// PGL_SHININESS_SOURCE [PGL_FROM_OBJECT]: where shininess comes from: PGL_FROM_OBJECT (0), u_material's
//     constant; PGL_FROM_VERTEX (1), x a_gloss; PGL_FROM_TEXTURE (2), x the texel of u_shininess_map (red
//     channel)
#ifndef PGL_SHININESS_SOURCE
#define PGL_SHININESS_SOURCE PGL_FROM_OBJECT
#endif
// PGL_MODULATE_TEXTURE [0]: 1: u_modulate_map multiplies the lit colour (GL_MODULATE)
#ifndef PGL_MODULATE_TEXTURE
#define PGL_MODULATE_TEXTURE 0
#endif
// PGL_SEPARATE_SPECULAR [0]: 1: the specular sum is clamped on its own and added after the modulation
//     (GL_SEPARATE_SPECULAR_COLOR)
#ifndef PGL_SEPARATE_SPECULAR
#define PGL_SEPARATE_SPECULAR 0
#endif

// What the knobs imply.
// Whether a material term is on and comes from a source (PGL_FROM_*); shininess is on with the specular term.
#define PGL_EMISSION_FROM(source) (PGL_USE_EMISSION && (PGL_EMISSION_SOURCE == source))
#define PGL_AMBIENT_FROM(source) (PGL_USE_AMBIENT && (PGL_AMBIENT_SOURCE == source))
#define PGL_DIFFUSE_FROM(source) (PGL_USE_DIFFUSE && (PGL_DIFFUSE_SOURCE == source))
#define PGL_SPECULAR_FROM(source) (PGL_USE_SPECULAR && (PGL_SPECULAR_SOURCE == source))
#define PGL_SHININESS_FROM(source) (PGL_USE_SPECULAR && (PGL_SHININESS_SOURCE == source))
// u_light[]'s first spotlight: the block holds directional, point, then spot lights
#define PGL_FIRST_SPOT_LIGHT (PGL_NUM_DIRECTIONAL_LIGHTS + PGL_NUM_POINT_LIGHTS)
// the light block's lights
#define PGL_NUM_LIGHTS (PGL_FIRST_SPOT_LIGHT + PGL_NUM_SPOT_LIGHTS)
// the lighting reads the surface normal
#define PGL_NEEDS_NORMAL (PGL_USE_DIFFUSE || PGL_USE_SPECULAR)
// the lighting reads the surface position (a local viewer, or a positional light)
#define PGL_NEEDS_POSITION ((PGL_USE_SPECULAR && PGL_LOCAL_VIEWER) || (PGL_NUM_POINT_LIGHTS > 0) || (PGL_NUM_SPOT_LIGHTS > 0) || PGL_LIGHT_TEXTURE)
// a colour term comes from a_color
#define PGL_NEEDS_COLOR (PGL_EMISSION_FROM(PGL_FROM_VERTEX) || PGL_AMBIENT_FROM(PGL_FROM_VERTEX) || PGL_DIFFUSE_FROM(PGL_FROM_VERTEX) || PGL_SPECULAR_FROM(PGL_FROM_VERTEX))
// the shininess comes from a_gloss
#define PGL_NEEDS_GLOSS PGL_SHININESS_FROM(PGL_FROM_VERTEX)
// a material term comes from a map
#define PGL_MATERIAL_MAPS (PGL_EMISSION_FROM(PGL_FROM_TEXTURE) || PGL_AMBIENT_FROM(PGL_FROM_TEXTURE) || PGL_DIFFUSE_FROM(PGL_FROM_TEXTURE) || PGL_SPECULAR_FROM(PGL_FROM_TEXTURE) || PGL_SHININESS_FROM(PGL_FROM_TEXTURE))
// a map is sampled at a_texcoord
#define PGL_NEEDS_TEXCOORD (PGL_MATERIAL_MAPS || PGL_MODULATE_TEXTURE)
// the result's alpha k_d.a varies over a surface (the diffuse term from the vertex colour or a map);
// otherwise it is the material's constant
#define PGL_VARYING_ALPHA (PGL_DIFFUSE_FROM(PGL_FROM_VERTEX) || PGL_DIFFUSE_FROM(PGL_FROM_TEXTURE))
// the specular sum is kept apart (separate specular only matters with the term on)
#define PGL_SPLIT_SPECULAR (PGL_SEPARATE_SPECULAR && PGL_USE_SPECULAR)
// the hybrid's fragment stage reads the position for the specular term
#define PGL_SPECULAR_NEEDS_POSITION (PGL_USE_SPECULAR && PGL_NEEDS_POSITION)
// the hybrid's fragment stage reads the vertex colour for the specular term
#define PGL_SPECULAR_NEEDS_COLOR PGL_SPECULAR_FROM(PGL_FROM_VERTEX)
// the hybrid's fragment stage samples a map for the specular term
#define PGL_SPECULAR_NEEDS_TEXCOORD (PGL_SPECULAR_FROM(PGL_FROM_TEXTURE) || PGL_SHININESS_FROM(PGL_FROM_TEXTURE) || PGL_MODULATE_TEXTURE)

// What the knobs must satisfy.
#if (((PGL_NUM_DIRECTIONAL_LIGHTS < 0) || (PGL_NUM_DIRECTIONAL_LIGHTS > 8)) || ((PGL_NUM_POINT_LIGHTS < 0) || (PGL_NUM_POINT_LIGHTS > 8)) || ((PGL_NUM_SPOT_LIGHTS < 0) || (PGL_NUM_SPOT_LIGHTS > 8)) || (PGL_NUM_LIGHTS > 8))
#error "pygl_lighting: light counts must be >= 0 and at most 8 lights in all"
#endif
#if (!((PGL_LIGHT_TEXTURE == 0) || (PGL_LIGHT_TEXTURE == 1) || (PGL_LIGHT_TEXTURE == 2)) || (PGL_LIGHT_TEXTURE && PGL_NUM_LIGHTS))
#error "pygl_lighting: PGL_LIGHT_TEXTURE must be 0, 1 or 2, and with 1 or 2 every PGL_NUM_*_LIGHTS must be 0"
#endif
#if (!((PGL_LIGHT_ATTENUATION == 0) || (PGL_LIGHT_ATTENUATION == 1) || (PGL_LIGHT_ATTENUATION == 2)) || ((PGL_LIGHT_ATTENUATION == 2) && PGL_LIGHT_TEXTURE))
#error "pygl_lighting: PGL_LIGHT_ATTENUATION must be 0, 1 or 2, and 2 (one attenuation, from the light block) not with PGL_LIGHT_TEXTURE"
#endif
#if (PGL_LIGHT_PRODUCTS && (PGL_TWO_SIDED || PGL_LIGHT_TEXTURE))
#error "pygl_lighting: PGL_LIGHT_PRODUCTS holds one material's products in the light block: not with PGL_TWO_SIDED or PGL_LIGHT_TEXTURE"
#endif
#if (!((PGL_LOCAL_VIEWER == 0) || (PGL_LOCAL_VIEWER == 1)) || !((PGL_ATTENUATION_CLAMP == 0) || (PGL_ATTENUATION_CLAMP == 1)) || !((PGL_LIGHT_AMBIENT == 0) || (PGL_LIGHT_AMBIENT == 1)) || !((PGL_LIGHT_ONE_COLOR == 0) || (PGL_LIGHT_ONE_COLOR == 1)) || !((PGL_LIGHT_PRODUCTS == 0) || (PGL_LIGHT_PRODUCTS == 1)) || !((PGL_USE_EMISSION == 0) || (PGL_USE_EMISSION == 1)) || !((PGL_USE_AMBIENT == 0) || (PGL_USE_AMBIENT == 1)) || !((PGL_USE_DIFFUSE == 0) || (PGL_USE_DIFFUSE == 1)) || !((PGL_USE_SPECULAR == 0) || (PGL_USE_SPECULAR == 1)) || !((PGL_TWO_SIDED == 0) || (PGL_TWO_SIDED == 1)) || !((PGL_OUTPUT_ID == 0) || (PGL_OUTPUT_ID == 1)) || !((PGL_MODULATE_TEXTURE == 0) || (PGL_MODULATE_TEXTURE == 1)) || !((PGL_SEPARATE_SPECULAR == 0) || (PGL_SEPARATE_SPECULAR == 1)))
#error "pygl_lighting: PGL_LOCAL_VIEWER, PGL_ATTENUATION_CLAMP, PGL_LIGHT_AMBIENT, PGL_LIGHT_ONE_COLOR, PGL_LIGHT_PRODUCTS, PGL_USE_EMISSION, PGL_USE_AMBIENT, PGL_USE_DIFFUSE, PGL_USE_SPECULAR, PGL_TWO_SIDED, PGL_OUTPUT_ID, PGL_MODULATE_TEXTURE, PGL_SEPARATE_SPECULAR must each be 0 or 1"
#endif
#if (!((PGL_SPECULAR_MODEL == PGL_PHONG) || (PGL_SPECULAR_MODEL == PGL_BLINN_PHONG)))
#error "pygl_lighting: PGL_SPECULAR_MODEL must be PGL_PHONG or PGL_BLINN_PHONG"
#endif
#if (!((PGL_EMISSION_SOURCE == PGL_FROM_OBJECT) || (PGL_EMISSION_SOURCE == PGL_FROM_VERTEX) || (PGL_EMISSION_SOURCE == PGL_FROM_TEXTURE)) || !((PGL_AMBIENT_SOURCE == PGL_FROM_OBJECT) || (PGL_AMBIENT_SOURCE == PGL_FROM_VERTEX) || (PGL_AMBIENT_SOURCE == PGL_FROM_TEXTURE)) || !((PGL_DIFFUSE_SOURCE == PGL_FROM_OBJECT) || (PGL_DIFFUSE_SOURCE == PGL_FROM_VERTEX) || (PGL_DIFFUSE_SOURCE == PGL_FROM_TEXTURE)) || !((PGL_SPECULAR_SOURCE == PGL_FROM_OBJECT) || (PGL_SPECULAR_SOURCE == PGL_FROM_VERTEX) || (PGL_SPECULAR_SOURCE == PGL_FROM_TEXTURE)) || !((PGL_SHININESS_SOURCE == PGL_FROM_OBJECT) || (PGL_SHININESS_SOURCE == PGL_FROM_VERTEX) || (PGL_SHININESS_SOURCE == PGL_FROM_TEXTURE)))
#error "pygl_lighting: PGL_EMISSION_SOURCE, PGL_AMBIENT_SOURCE, PGL_DIFFUSE_SOURCE, PGL_SPECULAR_SOURCE, PGL_SHININESS_SOURCE must each be PGL_FROM_OBJECT or PGL_FROM_VERTEX or PGL_FROM_TEXTURE"
#endif
// ---- end of pgl_config.glsl ------------------------------------------------------------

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

#version 330 core
// Generated from shaders/src/pgl_per_vertex.vert by `python -m pygl_lighting.shaders`: edit that source.
// pgl_per_vertex.vert - the historical OpenGL lighting equation per vertex (Gouraud shading),
// as fixed-function OpenGL did it: each vertex is lit in eye space and its colours clamped to
// [0, 1]; pgl_per_vertex.frag then shows the interpolated colour, after the texture environment.
// Material maps are sampled at the vertex's texture coordinates. Standalone: compiles as-is in
// any GL 3.3 core app. The equation, its defined answers, the material sources, the uniforms and
// the knobs are documented in the included sections below.
//
// Attributes
//   layout(location = 0) in vec3 a_position   object-space position
//   layout(location = 1) in vec3 a_normal     object-space normal (only if PGL_NEEDS_NORMAL)
//   layout(location = 2) in vec4 a_color      vertex colour (only if PGL_NEEDS_COLOR)
//   layout(location = 3) in vec2 a_texcoord   texture coordinates, (0, 0) at the image's
//                                             bottom left (only if PGL_NEEDS_TEXCOORD)
//   layout(location = 4) in float a_gloss     gloss in [0, 1] (only if PGL_NEEDS_GLOSS)
// Uniforms (besides the lighting ones)
//   mat4 u_model_view      object -> eye space
//   mat4 u_projection      eye -> clip space
//   mat3 u_normal_matrix   inverse transpose of mat3(u_model_view) (only if PGL_NEEDS_NORMAL)
// Outputs (varyings)
//   vec4 v_color           the lit, clamped vertex colour (the primary colour)
//   vec4 v_back_color      the same for back faces: u_back_material, the normal reversed
//                          (only if PGL_TWO_SIDED)
//   vec3 v_secondary, v_back_secondary   the clamped specular sums (only if PGL_SPLIT_SPECULAR:
//                          PGL_SEPARATE_SPECULAR with the specular term on)
//   vec2 v_texcoord        for the texture environment (only if PGL_MODULATE_TEXTURE)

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
#define PGL_STAGE_TERMS PGL_ALL_TERMS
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
// per vertex each vertex has its own light list (pgl_light_list.glsl)
#define PGL_LIGHT_CLUSTERS 0
// ---- pgl_light_list.glsl: many lights, from a texture through light lists (pygl_lighting) ------
//
// Only with PGL_LIGHT_TEXTURE (any number of lights, of any type, in one loop; with 2 every light
// is a point light, and the loop's paths for the other types compile away); otherwise the
// lights are the uniform block's u_light[] (pgl_parameters.glsl), looped over with compile-time
// counts. Textures, not a block or a buffer texture, because they work unchanged in GL 3.3 core
// and in WebGL2 (which has no texture buffers), and hold far more than a block's 16 KiB.
//
// Uniforms
//   sampler2D u_light_texture   RGBA32F, PGL_LIGHT_TEXELS texels a light: (position.xyz,
//       spotCosCutoff, or PGL_DIRECTIONAL_MARK for a directional light), (ambient.rgb, c0),
//       (diffuse.rgb, c1), (specular.rgb, c2), (spotDirection, spotExponent), so that a point
//       light needs only the first four (interface.LIGHT_TEXTURE_LAYOUT); light i's texel j at
//       texel index t = PGL_LIGHT_TEXELS * i + j, (t % PGL_LIGHT_ROW, t / PGL_LIGHT_ROW)
//   isampler2D u_light_list     R32I, entry e at (e % PGL_LIST_ROW, e / PGL_LIST_ROW):
//       entries 2c and 2c + 1 are list c's first entry and its end (lists alike share their
//       entries), then the lists' light indices. Per fragment (PGL_LIGHT_CLUSTERS) there is one per cluster
//       of the view: a screen tile of u_light_tile_size pixels square times a slice of eye-space
//       depth; u_light_clusters holds the counts (tiles across, tiles up, depth slices) and
//       u_light_depths = (z0, s) with slice floor(s * log(depth / z0)). Per vertex there is one
//       per vertex of the object's vertex buffer, list gl_VertexID. The host leaves a light out
//       of a list only where it proved that the light cannot change a point of that cluster (or
//       that vertex) by more than 1e-7, and all it leaves out by more than 4e-6
//       (pygl_lighting.clusters).

#if PGL_LIGHT_TEXTURE
#define PGL_LIGHT_TEXELS 5
#define PGL_LIGHT_ROW 320
#define PGL_DIRECTIONAL_MARK 2.0
#define PGL_LIST_ROW 16384

uniform sampler2D u_light_texture;
uniform isampler2D u_light_list;
#if PGL_LIGHT_CLUSTERS
uniform ivec3 u_light_clusters;
uniform int u_light_tile_size;
uniform vec2 u_light_depths;
#endif

// Rows of powers of two, so that the texel coordinates are masks and shifts, not divisions.
#define PGL_LIGHTS_PER_ROW (PGL_LIGHT_ROW / PGL_LIGHT_TEXELS)
#define PGL_LIGHTS_PER_ROW_LOG2 6
#define PGL_LIST_ROW_LOG2 14

/// Entry ``e`` of the light lists.
int pgl_list_entry(int e)
{
    return texelFetch(u_light_list, ivec2(e & (PGL_LIST_ROW - 1), e >> PGL_LIST_ROW_LOG2), 0).r;
}

/// Texel ``j`` of light ``index``.
vec4 pgl_light_texel(int index, int j)
{
    ivec2 at = ivec2(PGL_LIGHT_TEXELS * (index & (PGL_LIGHTS_PER_ROW - 1)) + j, index >> PGL_LIGHTS_PER_ROW_LOG2);
    return texelFetch(u_light_texture, at, 0);
}

/// Light ``index`` of the light texture; its spotDirection and spotExponent are read (from the
/// fifth texel) only for a spotlight, and left 0 otherwise.
pgl_LightSourceParameters pgl_fetch_light(int index)
{
    vec4 position = pgl_light_texel(index, 0);
    vec4 ambient = pgl_light_texel(index, 1);
    vec4 diffuse = pgl_light_texel(index, 2);
    vec4 specular = pgl_light_texel(index, 3);
    vec4 spot = vec4(0.0);
#if PGL_LIGHT_TEXTURE == 2
    // Point lights only: position.w 1 and the cutoff's cosine -1 (180 degrees) as constants, so
    // that the compiler drops the loop's directional and cone paths (llvmpipe runs both sides of
    // a branch its lanes take apart) and this fetch of the spot texel.
    float w = 1.0;
    float cos_cutoff = -1.0;
#else
    bool directional = position.w > 1.0;
    float w = directional ? 0.0 : 1.0;
    float cos_cutoff = position.w;
    if (!directional && position.w >= 0.0) {
        spot = pgl_light_texel(index, 4);
    }
#endif
    return pgl_LightSourceParameters(vec4(ambient.rgb, 1.0), vec4(diffuse.rgb, 1.0), vec4(specular.rgb, 1.0),
                                     vec4(position.xyz, w), spot.xyz, spot.w, cos_cutoff, ambient.w, diffuse.w,
                                     specular.w);
}

/// The entries [x, y) of the list of lights that may reach the point at eye-space position P:
/// its cluster's per fragment; per vertex, the vertex's own (P is not needed).
ivec2 pgl_light_range(vec3 P)
{
#if PGL_LIGHT_CLUSTERS
    ivec2 tile = min(ivec2(gl_FragCoord.xy) / u_light_tile_size, u_light_clusters.xy - 1);
    int slice = int(floor(u_light_depths.y * log(max(-P.z, 1e-30) / u_light_depths.x)));
    slice = clamp(slice, 0, u_light_clusters.z - 1);
    int cluster = (slice * u_light_clusters.y + tile.y) * u_light_clusters.x + tile.x;
    return ivec2(pgl_list_entry(2 * cluster), pgl_list_entry(2 * cluster + 1));
#else
    return ivec2(pgl_list_entry(2 * gl_VertexID), pgl_list_entry(2 * gl_VertexID + 1));
#endif
}
#endif
// ---- end of pgl_light_list.glsl ------------------------------------------------------------
// ---- pgl_lighting.glsl: the historical OpenGL lighting equation (pygl_lighting) -----------
//
//   colour = k_emission
//          + a_global * k_ambient
//          + sum over lights i of  f_att,i * ( I_ambient,i  * k_ambient
//                                            + I_diffuse,i  * k_diffuse  * max(N.L, 0)
//                                            + [N.L > 0] * I_specular,i * k_specular * S )
//   S     = (R.V)^n with R = 2(N.L)N - L      (Phong)
//         | (N.H)^n with H = (L+V)/|L+V|      (Blinn-Phong)
//   f_att = min(1, 1/(c0 + c1 d + c2 d^2))    positional lights (clamped: the lecture's form),
//           1/(c0 + c1 d + c2 d^2)            (unclamped: OpenGL 2.1's form);
//           1                                 directional lights
//         * spot                              spotlights: spot = max(-L.D, 0)^e inside the cone
//                                             (-L.D >= cos(cutoff), the edge included), else 0
//   result = vec4(clamp(colour, 0, 1), k_diffuse.a)
//
// With PGL_SEPARATE_SPECULAR the specular terms form a second sum, clamped on its own and added
// after the texture environment (pgl_texture_env.glsl); otherwise they are part of the one sum.
//
// All vectors are in eye space; the viewer sits at the eye-space origin (V = normalize(-P)), or
// at infinity (V = (0, 0, 1)) without PGL_LOCAL_VIEWER.
// Products of colours are per channel (R, G, B).
//
// Defined answers where the maths is undefined (the NumPy oracle gives the same ones):
//   - x^0 = 1, so with shininess 0 the specular term is I_s * k_s wherever N.L > 0;
//   - normalize(0) = 0: a zero-length normal, a light exactly at the surface point (d = 0)
//     or L = -V (half vector of zero length) make the dot products that use it 0;
//   - a zero attenuation denominator (c0 = 0, light exactly at the point): f_att = 1 clamped,
//     0 unclamped (instead of 1/0).
//
// The structs and uniforms it reads are declared in pgl_parameters.glsl, and with
// PGL_LIGHT_TEXTURE the light lists in pgl_light_list.glsl.
//
// Which terms it sums is the including stage's choice, PGL_STAGE_TERMS (see pgl_config.glsl): all
// of them, or those of one stage of the hybrid pair: the Gouraud terms (emission, ambient,
// diffuse) at the vertices, or the specular term alone, always kept apart, at the fragments.

#if PGL_STAGE_TERMS != PGL_ALL_TERMS && PGL_STAGE_TERMS != PGL_GOURAUD_TERMS && PGL_STAGE_TERMS != PGL_SPECULAR_TERMS
#error "pygl_lighting: PGL_STAGE_TERMS must be PGL_ALL_TERMS, PGL_GOURAUD_TERMS or PGL_SPECULAR_TERMS"
#endif
#define PGL_SUM_GOURAUD (PGL_STAGE_TERMS != PGL_SPECULAR_TERMS)
#define PGL_SUM_SPECULAR (PGL_USE_SPECULAR && PGL_STAGE_TERMS != PGL_GOURAUD_TERMS)
#define PGL_SPECULAR_APART (PGL_SPLIT_SPECULAR || PGL_STAGE_TERMS == PGL_SPECULAR_TERMS)

/// v / |v|, and the zero vector for a zero-length v (where normalize() is undefined).
vec3 pgl_safe_normalize(vec3 v)
{
    float len = length(v);
    return len > 0.0 ? v / len : vec3(0.0);
}

/// base^exponent for base >= 0, with x^0 = 1 for every x (pow(0, 0) is undefined in GLSL).
float pgl_power(float base, float exponent)
{
    return exponent == 0.0 ? 1.0 : pow(base, exponent);
}

/// Distance attenuation f_att = 1 / (c0 + c1 d + c2 d^2), clamped to at most 1 when
/// PGL_ATTENUATION_CLAMP (the lecture's min(1, ...)); unclamped as in OpenGL 2.1. Where the
/// denominator is 0 (c0 = 0 and the light exactly at the point): 1 clamped, 0 unclamped.
/// With PGL_LIGHT_ATTENUATION 0 every light has c = (1, 0, 0), so f_att = 1 in both forms; with 2
/// every positional light has the first one's c, read once for all of them.
float pgl_attenuation(pgl_LightSourceParameters light, float d)
{
#if PGL_LIGHT_ATTENUATION == 2
    pgl_LightSourceParameters c = u_light[PGL_NUM_DIRECTIONAL_LIGHTS];
#else
    pgl_LightSourceParameters c = light;
#endif
#if PGL_LIGHT_ATTENUATION
    float denominator = c.constantAttenuation
                      + c.linearAttenuation * d
                      + c.quadraticAttenuation * d * d;
#if PGL_ATTENUATION_CLAMP
    return denominator > 1.0 ? 1.0 / denominator : 1.0;
#else
    return denominator > 0.0 ? 1.0 / denominator : 0.0;
#endif
#else
    return 1.0;
#endif
}

/// Spotlight factor: max(-L.D, 0)^e where -L.D >= cos(cutoff) (a point on the cone's edge is
/// lit), 0 outside the cone; L points from the surface to the light.
float pgl_spot_factor(pgl_LightSourceParameters light, vec3 L)
{
    float cosine = dot(-L, pgl_safe_normalize(light.spotDirection));
    return cosine >= light.spotCosCutoff ? pgl_power(max(cosine, 0.0), light.spotExponent) : 0.0;
}

/// Specular factor S: (R.V)^n (Phong) or (N.H)^n (Blinn-Phong); N, L, V unit vectors.
float pgl_specular_factor(vec3 N, vec3 L, vec3 V, float shininess)
{
#if PGL_SPECULAR_MODEL == PGL_PHONG
    vec3 R = 2.0 * dot(L, N) * N - L;
    float cosine = max(dot(R, V), 0.0);
#else
    // N.H = N.(L + V) / |L + V|: one inversesqrt, not normalize's length and three divisions
    vec3 H = L + V;
    float length2 = dot(H, H);
    float cosine = length2 > 0.0 ? max(dot(N, H), 0.0) * inversesqrt(length2) : 0.0;
#endif
    return pgl_power(cosine, shininess);
}

/// The lights' sums at one point with the material left out of each light's term:
///   ambient = sum f_att I_a,   diffuse = sum f_att I_d max(N.L, 0),   specular = sum [N.L > 0] f_att I_s S.
/// The material multiplies each sum once (pgl_lighting), not each light's term: in llvmpipe every
/// distinct uniform a fragment reads costs more than the arithmetic, and so it reads k once.
struct pgl_LightTotals {
    vec3 ambient;
    vec3 diffuse;
    vec3 specular;
};

/// Light ``light``'s specular colour I_s: its diffuse colour where PGL_LIGHT_ONE_COLOR says every
/// light's are equal, so that a fragment reads one colour a light.
vec3 pgl_light_specular(pgl_LightSourceParameters light)
{
#if PGL_LIGHT_ONE_COLOR
    return light.diffuse.rgb;
#else
    return light.specular.rgb;
#endif
}

/// Adds one light's f_att * (I_a, I_d max(N.L, 0), [N.L > 0] I_s S) to ``totals``.
void pgl_add_light(inout pgl_LightTotals totals, pgl_LightSourceParameters light, float shininess,
                   vec3 N, vec3 L, vec3 V, float att)
{
#if PGL_USE_AMBIENT && PGL_SUM_GOURAUD && PGL_LIGHT_AMBIENT
    totals.ambient += att * light.ambient.rgb;
#endif
#if PGL_NEEDS_NORMAL
    float NdotL = dot(N, L);
#endif
#if PGL_USE_DIFFUSE && PGL_SUM_GOURAUD
    totals.diffuse += (att * max(NdotL, 0.0)) * light.diffuse.rgb;
#endif
#if PGL_SUM_SPECULAR
    // The gate [N.L > 0] is a factor, not an if: llvmpipe reads uniforms inside a branch one lane
    // at a time, and evaluates both sides anyway.
    float gated_att = NdotL > 0.0 ? att : 0.0;
    totals.specular += (gated_att * pgl_specular_factor(N, L, V, shininess)) * pgl_light_specular(light);
#endif
}

/// Adds a positional light's term at P: L and d from its position, times f_att (and the spot
/// factor for a spotlight).
void pgl_add_positional_light(inout pgl_LightTotals totals, pgl_LightSourceParameters light, float shininess,
                              vec3 P, vec3 N, vec3 V, bool spot)
{
    vec3 to_light = light.position.xyz - P;
    // d and L = to_light / d from one inversesqrt (0 and the zero vector where d = 0)
    float d2 = dot(to_light, to_light);
    float inverse_d = d2 > 0.0 ? inversesqrt(d2) : 0.0;
    float d = d2 * inverse_d;
    vec3 L = to_light * inverse_d;
    float factor = pgl_attenuation(light, d);
    if (spot) {
        factor *= pgl_spot_factor(light, L);
    }
    pgl_add_light(totals, light, shininess, N, L, V, factor);
}

/// The sums of the equation at one point: ``primary`` holds every term but, with
/// PGL_SEPARATE_SPECULAR, the specular ones, which go to ``secondary`` (0 otherwise).
struct pgl_LightSums {
    vec3 primary;
    vec3 secondary;
};

/// The whole equation at one surface point: eye-space position P, unit normal N, unit view V.
pgl_LightSums pgl_lighting(pgl_MaterialParameters material, vec3 P, vec3 N, vec3 V)
{
    pgl_LightTotals totals = pgl_LightTotals(vec3(0.0), vec3(0.0), vec3(0.0));
    float shininess = material.shininess;
#if PGL_NUM_LIGHTS > 0
    for (int i = 0; i < PGL_NUM_DIRECTIONAL_LIGHTS; ++i) {
        vec3 L = pgl_safe_normalize(u_light[i].position.xyz);
        pgl_add_light(totals, u_light[i], shininess, N, L, V, 1.0);
    }
    for (int i = PGL_NUM_DIRECTIONAL_LIGHTS; i < PGL_FIRST_SPOT_LIGHT; ++i) {
        pgl_add_positional_light(totals, u_light[i], shininess, P, N, V, false);
    }
    for (int i = PGL_FIRST_SPOT_LIGHT; i < PGL_NUM_LIGHTS; ++i) {
        pgl_add_positional_light(totals, u_light[i], shininess, P, N, V, true);
    }
#endif
#if PGL_LIGHT_TEXTURE
    // Lights of every type from the texture: a spotlight's cutoff is at most 90 degrees
    // (cos >= 0), a point light's 180 (cos = -1).
    ivec2 range = pgl_light_range(P);
    for (int e = range.x; e < range.y; ++e) {
        pgl_LightSourceParameters light = pgl_fetch_light(pgl_list_entry(e));
        if (light.position.w == 0.0) {
            pgl_add_light(totals, light, shininess, N, pgl_safe_normalize(light.position.xyz), V, 1.0);
        } else {
            pgl_add_positional_light(totals, light, shininess, P, N, V, light.spotCosCutoff >= 0.0);
        }
    }
#endif
    pgl_LightSums sums = pgl_LightSums(vec3(0.0), vec3(0.0));
#if PGL_USE_EMISSION && PGL_SUM_GOURAUD
    sums.primary += material.emission.rgb;
#endif
#if PGL_USE_AMBIENT && PGL_SUM_GOURAUD
    sums.primary += (u_light_model_ambient.rgb + totals.ambient) * material.ambient.rgb;
#endif
#if PGL_USE_DIFFUSE && PGL_SUM_GOURAUD
    sums.primary += totals.diffuse * material.diffuse.rgb;
#endif
#if PGL_SUM_SPECULAR && PGL_SPECULAR_APART
    sums.secondary = totals.specular * material.specular.rgb;
#elif PGL_SUM_SPECULAR
    sums.primary += totals.specular * material.specular.rgb;
#endif
    return sums;
}

/// The lit colour at a surface point with eye-space position P and (not necessarily unit)
/// eye-space normal, each sum clamped to [0, 1]: the primary colour
/// vec4(clamp(primary, 0, 1), k_d.a), and in ``secondary`` clamp(specular, 0, 1) with
/// PGL_SEPARATE_SPECULAR or in the hybrid's fragment stage (0 otherwise). Only what the enabled terms need is computed (P and the
/// normal may be left 0 when PGL_NEEDS_POSITION / _NORMAL are 0).
vec4 pgl_shade(pgl_MaterialParameters material, vec3 P, vec3 normal, out vec3 secondary)
{
#if PGL_NEEDS_NORMAL
    vec3 N = pgl_safe_normalize(normal);
#else
    vec3 N = vec3(0.0);
#endif
#if PGL_SUM_SPECULAR && PGL_LOCAL_VIEWER
    vec3 V = pgl_safe_normalize(-P);
#elif PGL_SUM_SPECULAR
    vec3 V = vec3(0.0, 0.0, 1.0);
#else
    vec3 V = vec3(0.0);
#endif
    pgl_LightSums sums = pgl_lighting(material, P, N, V);
    secondary = clamp(sums.secondary, 0.0, 1.0);
    return vec4(clamp(sums.primary, 0.0, 1.0), material.diffuse.a);
}
// ---- end of pgl_lighting.glsl --------------------------------------------------------------
// ---- pgl_material.glsl: where each material term comes from (pygl_lighting) ----------------
//
// Each material term is its constant in u_material (or u_back_material) times its source (with
// PGL_LIGHT_PRODUCTS the ambient, diffuse and specular constants are in the lights' products):
//   PGL_FROM_OBJECT    1                       k = constant
//   PGL_FROM_VERTEX    the vertex colour        k = constant * a_color   (GL_COLOR_MATERIAL, any
//                      (shininess: a_gloss)     subset of terms; n = constant * gloss)
//   PGL_FROM_TEXTURE   the texel at a_texcoord  k = constant * texel     (n = constant * texel.r)
// So a gloss value g in [0, 1] gives shininess n = g * u_material.shininess: the constant is the
// shininess of a gloss of 1. Alpha multiplies too, and k_diffuse.a is the result's alpha.
// Maps are sampled at level 0 with textureLod, in the stage that evaluates the equation (the
// vertex stage for per-vertex lighting): the reference samples no mipmaps.
//
// Uniforms (each only if its term is enabled and comes from a map)
//   sampler2D u_emission_map, u_ambient_map, u_diffuse_map, u_specular_map
//   sampler2D u_shininess_map   the gloss map (red channel)

#if PGL_EMISSION_FROM(PGL_FROM_TEXTURE)
uniform sampler2D u_emission_map;
#endif
#if PGL_AMBIENT_FROM(PGL_FROM_TEXTURE)
uniform sampler2D u_ambient_map;
#endif
#if PGL_DIFFUSE_FROM(PGL_FROM_TEXTURE)
uniform sampler2D u_diffuse_map;
#endif
#if PGL_SPECULAR_FROM(PGL_FROM_TEXTURE)
uniform sampler2D u_specular_map;
#endif
#if PGL_SHININESS_FROM(PGL_FROM_TEXTURE)
uniform sampler2D u_shininess_map;
#endif

/// The material at a surface point: each enabled term's constant times its source, given the
/// point's vertex colour, gloss and texture coordinates (unused ones may be anything).
pgl_MaterialParameters pgl_surface_material(pgl_MaterialParameters material, vec4 color, float gloss, vec2 uv)
{
#if PGL_LIGHT_PRODUCTS
    // The constants are in the lights' products (PGL_LIGHT_PRODUCTS): only the sources multiply.
    material.ambient.rgb = vec3(1.0);
    material.diffuse.rgb = vec3(1.0);
    material.specular.rgb = vec3(1.0);
#endif
#if PGL_EMISSION_FROM(PGL_FROM_VERTEX)
    material.emission *= color;
#elif PGL_EMISSION_FROM(PGL_FROM_TEXTURE)
    material.emission *= textureLod(u_emission_map, uv, 0.0);
#endif
#if PGL_AMBIENT_FROM(PGL_FROM_VERTEX)
    material.ambient *= color;
#elif PGL_AMBIENT_FROM(PGL_FROM_TEXTURE)
    material.ambient *= textureLod(u_ambient_map, uv, 0.0);
#endif
#if PGL_DIFFUSE_FROM(PGL_FROM_VERTEX)
    material.diffuse *= color;
#elif PGL_DIFFUSE_FROM(PGL_FROM_TEXTURE)
    material.diffuse *= textureLod(u_diffuse_map, uv, 0.0);
#endif
#if PGL_SPECULAR_FROM(PGL_FROM_VERTEX)
    material.specular *= color;
#elif PGL_SPECULAR_FROM(PGL_FROM_TEXTURE)
    material.specular *= textureLod(u_specular_map, uv, 0.0);
#endif
#if PGL_SHININESS_FROM(PGL_FROM_VERTEX)
    material.shininess *= gloss;
#elif PGL_SHININESS_FROM(PGL_FROM_TEXTURE)
    material.shininess *= textureLod(u_shininess_map, uv, 0.0).r;
#endif
    return material;
}
// ---- end of pgl_material.glsl --------------------------------------------------------------

layout(location = 0) in vec3 a_position;

uniform mat4 u_model_view;
uniform mat4 u_projection;

#if PGL_NEEDS_NORMAL
layout(location = 1) in vec3 a_normal;
uniform mat3 u_normal_matrix;
#endif
#if PGL_NEEDS_COLOR
layout(location = 2) in vec4 a_color;
#endif
#if PGL_NEEDS_TEXCOORD
layout(location = 3) in vec2 a_texcoord;
#endif
#if PGL_NEEDS_GLOSS
layout(location = 4) in float a_gloss;
#endif

out vec4 v_color;
#if PGL_TWO_SIDED
out vec4 v_back_color;
#endif
#if PGL_SPLIT_SPECULAR
out vec3 v_secondary;
#if PGL_TWO_SIDED
out vec3 v_back_secondary;
#endif
#endif
#if PGL_MODULATE_TEXTURE
out vec2 v_texcoord;
#endif

void main()
{
    vec4 position_eye = u_model_view * vec4(a_position, 1.0);
#if PGL_NEEDS_NORMAL
    vec3 normal = u_normal_matrix * a_normal;
#else
    vec3 normal = vec3(0.0);
#endif
#if PGL_NEEDS_COLOR
    vec4 color = a_color;
#else
    vec4 color = vec4(1.0);
#endif
#if PGL_NEEDS_TEXCOORD
    vec2 uv = a_texcoord;
#else
    vec2 uv = vec2(0.0);
#endif
#if PGL_NEEDS_GLOSS
    float gloss = a_gloss;
#else
    float gloss = 1.0;
#endif
    vec3 secondary;
    v_color = pgl_shade(pgl_surface_material(u_material, color, gloss, uv), position_eye.xyz, normal, secondary);
#if PGL_SPLIT_SPECULAR
    v_secondary = secondary;
#endif
#if PGL_TWO_SIDED
    v_back_color = pgl_shade(pgl_surface_material(u_back_material, color, gloss, uv), position_eye.xyz, -normal,
                             secondary);
#if PGL_SPLIT_SPECULAR
    v_back_secondary = secondary;
#endif
#endif
#if PGL_MODULATE_TEXTURE
    v_texcoord = uv;
#endif
    gl_Position = u_projection * position_eye;
}

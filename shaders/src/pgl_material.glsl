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

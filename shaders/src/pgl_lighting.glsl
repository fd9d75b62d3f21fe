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

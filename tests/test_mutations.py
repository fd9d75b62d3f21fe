"""check has teeth: each mutation of the shipped shaders (a wrong exponent, a dropped term, a
missing gate, an off-by-one light loop, swapped models, a wrong attenuation form, two-sided
lighting without its flip or its back material, ...) must make check fail on what users run it on:
the default scene or an example, in either shading; the few that cannot are argued in EQUIVALENT.
A mutation is applied to the text of the shipped files in memory and compiled by the renderer."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from pygl_lighting.errors import RenderError
from pygl_lighting.gl import Renderer
from pygl_lighting.gl import programs as programs_module
from pygl_lighting.scene_file import load_scene
from pygl_lighting.shaders import SHADER_PAIRS, read_shader
from pygl_lighting.verify import check_scene

EXAMPLES = sorted((Path(__file__).resolve().parent.parent / "examples").glob("*.json"))
SIZE = (80, 50)
SHIPPED = [name for pair in SHADER_PAIRS.values() for name in pair]

# (name, text in the shipped files, its replacement)
MUTATIONS = [
    ("exponent + 1", "return pgl_power(cosine, shininess);", "return pgl_power(cosine, shininess + 1.0);"),
    ("exponent halved", "return pgl_power(cosine, shininess);", "return pgl_power(cosine, 0.5 * shininess);"),
    ("specular gate dropped", "float gated_att = NdotL > 0.0 ? att : 0.0;", "float gated_att = att;"),
    ("diffuse without max(N.L, 0)", "(att * max(NdotL, 0.0)) * light.diffuse.rgb", "(att * NdotL) * light.diffuse.rgb"),
    ("diffuse with |N.L|", "(att * max(NdotL, 0.0)) * light.diffuse.rgb", "(att * abs(NdotL)) * light.diffuse.rgb"),
    ("light ambient dropped", "totals.ambient += att * light.ambient.rgb;", ""),
    ("global ambient dropped", "(u_light_model_ambient.rgb + totals.ambient) * material.ambient.rgb;",
     "totals.ambient * material.ambient.rgb;"),
    ("emission dropped", "sums.primary += material.emission.rgb;", ""),
    ("ambient not attenuated", "totals.ambient += att * light.ambient.rgb;", "totals.ambient += light.ambient.rgb;"),
    ("diffuse not attenuated", "(att * max(NdotL, 0.0)) * light.diffuse.rgb", "max(NdotL, 0.0) * light.diffuse.rgb"),
    ("specular not attenuated", "float gated_att = NdotL > 0.0 ? att : 0.0;", "float gated_att = NdotL > 0.0 ? 1.0 : 0.0;"),
    ("the diffuse sum without k_d", "sums.primary += totals.diffuse * material.diffuse.rgb;",
     "sums.primary += totals.diffuse;"),
    ("the specular sum without k_s", "sums.primary += totals.specular * material.specular.rgb;",
     "sums.primary += totals.specular;"),
    ("products times k_d again", "    material.diffuse.rgb = vec3(1.0);\n", ""),
    ("two colours read as one", "#else\n    return light.specular.rgb;", "#else\n    return light.diffuse.rgb;"),
    ("unattenuated lights at half strength", "    return 1.0;\n#endif\n}", "    return 0.5;\n#endif\n}"),
    ("d as d squared", "float d = d2 * inverse_d;", "float d = d2;"),
    ("one attenuation from the first light", "pgl_LightSourceParameters c = u_light[PGL_NUM_DIRECTIONAL_LIGHTS];",
     "pgl_LightSourceParameters c = u_light[0];"),
    ("linear attenuation dropped", "+ c.linearAttenuation * d", "+ 0.0 * d"),
    ("quadratic attenuation on d", "+ c.quadraticAttenuation * d * d;", "+ c.quadraticAttenuation * d;"),
    ("clamped form unclamped", "return denominator > 1.0 ? 1.0 / denominator : 1.0;", "return 1.0 / denominator;"),
    ("unclamped form clamped", "return denominator > 0.0 ? 1.0 / denominator : 0.0;",
     "return min(1.0, 1.0 / denominator);"),
    ("spot cone inverted", "return cosine >= light.spotCosCutoff ?", "return cosine <= light.spotCosCutoff ?"),
    ("spot exponent ignored", "pgl_power(max(cosine, 0.0), light.spotExponent) : 0.0;", "1.0 : 0.0;"),
    ("spot factor not applied", "factor *= pgl_spot_factor(light, L);", "factor *= 1.0;"),
    ("Phong R without the 2", "vec3 R = 2.0 * dot(L, N) * N - L;", "vec3 R = dot(L, N) * N - L;"),
    ("Blinn-Phong H not normalised", "max(dot(N, H), 0.0) * inversesqrt(length2)", "max(dot(N, H), 0.0)"),
    ("specular models swapped", "#if PGL_SPECULAR_MODEL == PGL_PHONG", "#if PGL_SPECULAR_MODEL != PGL_PHONG"),
    ("first directional light skipped", "for (int i = 0; i < PGL_NUM_DIRECTIONAL_LIGHTS; ++i)",
     "for (int i = 1; i < PGL_NUM_DIRECTIONAL_LIGHTS; ++i)"),
    ("last point light skipped", "for (int i = PGL_NUM_DIRECTIONAL_LIGHTS; i < PGL_FIRST_SPOT_LIGHT; ++i)",
     "for (int i = PGL_NUM_DIRECTIONAL_LIGHTS; i < PGL_FIRST_SPOT_LIGHT - 1; ++i)"),
    ("spotlights lit as point lights", "pgl_add_positional_light(totals, u_light[i], shininess, P, N, V, true);",
     "pgl_add_positional_light(totals, u_light[i], shininess, P, N, V, false);"),
    ("V pointing away from the eye", "vec3 V = pgl_safe_normalize(-P);", "vec3 V = pgl_safe_normalize(P);"),
    ("viewer at infinity behind", "vec3 V = vec3(0.0, 0.0, 1.0);", "vec3 V = vec3(0.0, 0.0, -1.0);"),
    ("normal not normalised", "vec3 N = pgl_safe_normalize(normal);", "vec3 N = normal;"),
    ("result not clamped", "return vec4(clamp(sums.primary, 0.0, 1.0), material.diffuse.a);",
     "return vec4(sums.primary, material.diffuse.a);"),
    ("alpha of 1", "return vec4(clamp(sums.primary, 0.0, 1.0), material.diffuse.a);",
     "return vec4(clamp(sums.primary, 0.0, 1.0), 1.0);"),
    ("L pointing away from the light", "vec3 to_light = light.position.xyz - P;",
     "vec3 to_light = P - light.position.xyz;"),
    ("directional L not normalised", "vec3 L = pgl_safe_normalize(u_light[i].position.xyz);",
     "vec3 L = u_light[i].position.xyz;"),
    ("texture modulation dropped", "primary *= textureLod(u_modulate_map, uv, 0.0);", ""),
    ("separate specular dropped", "return vec4(min(primary.rgb + secondary, 1.0), primary.a);",
     "return vec4(min(primary.rgb, 1.0), primary.a);"),
    ("vertex colour ignored", "material.diffuse *= color;", ""),
    ("diffuse map ignored", "material.diffuse *= textureLod(u_diffuse_map, uv, 0.0);", ""),
    ("normal matrix replaced by the model-view", "u_normal_matrix * a_normal", "mat3(u_model_view) * a_normal"),
    ("back faces lit with the front normal, per fragment", "gloss, uv), P, -normal", "gloss, uv), P, normal"),
    ("back faces lit with the front normal, per vertex", "gloss, uv), position_eye.xyz, -normal",
     "gloss, uv), position_eye.xyz, normal"),
    ("front material on back faces", "pgl_surface_material(u_back_material,", "pgl_surface_material(u_material,"),
    ("back faces with the front alpha", ": u_back_material.diffuse.a;", ": u_material.diffuse.a;"),
    ("texture modulating RGB only", "primary *= textureLod(u_modulate_map, uv, 0.0);",
     "primary.rgb *= textureLod(u_modulate_map, uv, 0.0).rgb;"),
    ("specular gate at N.L >= 0", "float gated_att = NdotL > 0.0 ? att : 0.0;", "float gated_att = NdotL >= 0.0 ? att : 0.0;"),
    ("spot cone edge unlit", "return cosine >= light.spotCosCutoff ?", "return cosine > light.spotCosCutoff ?"),
]

# Mutations no shipped example can catch, and why: each is argued in docs/oracle.md ("What check
# catches") with what would tell it apart; any other survivor gets an example that catches it.
EQUIVALENT: dict[str, str] = {
    "directional L not normalised": "the host sends unit directions (normalised in float64 by plan.pack_lights); "
                                    "the shader's normalize is there for hosts that do not",
    "specular gate at N.L >= 0": "N.L = 0 exactly lies within float32's reach of the gate, where the oracle "
                                 "takes either side as legitimate (docs/oracle.md, Switches)",
    "spot cone edge unlit": "-L.D = cos(cutoff) exactly lies within float32's reach of the cone's edge, where the "
                            "oracle takes either side as legitimate",
}


def _scenes():
    """The scenes users run check on: the default scene and every example, in both shadings."""
    for path in [None, *EXAMPLES]:
        scene = load_scene(path)
        for shading in ("fragment", "vertex"):
            yield f"{'default' if path is None else path.stem}, per {shading}", replace(scene, shading=shading)


def _passes(renderer: Renderer, scene) -> bool:
    """check's verdict; a program whose active names differ from the interface tables (a mutation
    that removes a uniform's or an attribute's only use) is refused, which fails the check too."""
    try:
        return check_scene(renderer, scene, SIZE).report.passed
    except RenderError:
        return False


@pytest.mark.slow
@pytest.mark.parametrize(("name", "old", "new"), MUTATIONS, ids=[m[0] for m in MUTATIONS])
def test_each_mutation_fails_check_on_the_shipped_scenes(ctx, monkeypatch, name, old, new):
    assert sum(old in read_shader(file) for file in SHIPPED) >= 1, f"the mutation no longer applies: {old!r}"
    monkeypatch.setattr(programs_module, "read_shader", lambda file: read_shader(file).replace(old, new))
    renderer = Renderer(ctx)
    caught = next((label for label, scene in _scenes() if not _passes(renderer, scene)), None)
    renderer.release()
    if name in EQUIVALENT:
        assert caught is None, f"{name} is caught by {caught}: drop it from EQUIVALENT"
    else:
        assert caught is not None, f"no shipped example fails check with {name!r}"


def test_there_are_at_least_30_mutations():
    assert len(MUTATIONS) >= 30 and len({m[0] for m in MUTATIONS}) == len(MUTATIONS)

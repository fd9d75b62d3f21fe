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

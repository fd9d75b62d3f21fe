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

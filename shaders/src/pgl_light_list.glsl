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

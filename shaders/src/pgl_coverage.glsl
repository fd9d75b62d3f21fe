// ---- pgl_coverage.glsl: the coverage output the pygl_lighting oracle reads ------------------
#if PGL_OUTPUT_ID
uniform int u_object_id;
layout(location = 1) out ivec2 o_id;
#endif

/// Writes (u_object_id, gl_PrimitiveID) to o_id when PGL_OUTPUT_ID; nothing otherwise.
void pgl_write_coverage()
{
#if PGL_OUTPUT_ID
    o_id = ivec2(u_object_id, gl_PrimitiveID);
#endif
}
// ---- end of pgl_coverage.glsl --------------------------------------------------------------

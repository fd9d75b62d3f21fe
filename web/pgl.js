// The page's core: draws a scene exported by pygl_lighting (export.web_scene) with the shader
// pack's GLSL ES 3.00 pairs on WebGL2, into an RGBA8 + RG32I (coverage) target. Everything that
// depends on the variant (defines, uniform values, lights, maps) comes from the scene JSON; what
// depends on the camera (u_model_view, u_projection, u_normal_matrix, the lights' eye-space
// position and spotDirection) is computed here, so the camera can orbit.
import { lookAt, multiply, normalMatrix, normalize, perspective, rotate, transform } from "./mat4.js";

const LIGHT_BLOCK_BINDING = 0;

/** ``source`` with ``#define NAME VALUE`` lines after its #version line (shaders.with_defines). */
export function withDefines(source, defines) {
  const newline = source.indexOf("\n");
  const lines = Object.entries(defines).map(([name, value]) => `#define ${name} ${value}`);
  return [source.slice(0, newline), ...lines, "#line 2", source.slice(newline + 1)].join("\n");
}

function compile(gl, type, source, name) {
  const shader = gl.createShader(type);
  gl.shaderSource(shader, source);
  gl.compileShader(shader);
  if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) throw new Error(`${name}: ${gl.getShaderInfoLog(shader)}`);
  return shader;
}

function link(gl, vertex, fragment, name) {
  const program = gl.createProgram();
  gl.attachShader(program, vertex);
  gl.attachShader(program, fragment);
  gl.linkProgram(program);
  if (!gl.getProgramParameter(program, gl.LINK_STATUS)) throw new Error(`object ${name}: ${gl.getProgramInfoLog(program)}`);
  return program;
}

function decode(base64, Type) {
  const bytes = Uint8Array.from(atob(base64), (c) => c.charCodeAt(0));
  return new Type(bytes.buffer);
}

/** The active uniforms of ``program`` (struct members by full name, arrays without "[0]"): name -> type. */
function activeUniforms(gl, program) {
  const types = new Map();
  const count = gl.getProgramParameter(program, gl.ACTIVE_UNIFORMS);
  for (let i = 0; i < count; i++) {
    const info = gl.getActiveUniform(program, i);
    const blockIndex = gl.getActiveUniforms(program, [i], gl.UNIFORM_BLOCK_INDEX)[0];
    if (blockIndex === -1) types.set(info.name.replace(/\[0\]$/, ""), info.type);
  }
  return types;
}

function setUniform(gl, location, type, value, name) {
  switch (type) {
    case gl.FLOAT: gl.uniform1f(location, value); break;
    case gl.FLOAT_VEC4: gl.uniform4fv(location, value); break;
    case gl.INT: case gl.SAMPLER_2D: gl.uniform1i(location, value); break;
    case gl.FLOAT_MAT3: gl.uniformMatrix3fv(location, false, value); break;
    case gl.FLOAT_MAT4: gl.uniformMatrix4fv(location, false, value); break;
    default: throw new Error(`uniform ${name}: no upload for GL type 0x${type.toString(16)}`);
  }
}

/** The texture for a map of the scene JSON: float32 RGBA texels, row 0 the image's bottom row. */
function createMap(gl, map) {
  if (map.filter === "LINEAR" && !gl.getExtension("OES_texture_float_linear")) {
    throw new Error("this WebGL2 cannot filter float textures (OES_texture_float_linear)");
  }
  const texture = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, texture);
  gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, map.width, map.height, 0, gl.RGBA, gl.FLOAT, decode(map.texels, Float32Array));
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl[map.filter]);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl[map.filter]);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl[map.wrap[0]]);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl[map.wrap[1]]);
  return { unit: map.unit, texture };
}

/** One object, uploaded: program, vertex array, maps, light buffer. */
class DrawObject {
  constructor(gl, object, shaderTexts) {
    this.object = object;
    const vertex = compile(gl, gl.VERTEX_SHADER, withDefines(shaderTexts[object.shaders.vert], object.defines), object.shaders.vert);
    const fragment = compile(gl, gl.FRAGMENT_SHADER, withDefines(shaderTexts[object.shaders.frag], object.defines), object.shaders.frag);
    this.program = link(gl, vertex, fragment, object.name);
    this.uniformTypes = activeUniforms(gl, this.program);
    const known = new Set([...Object.keys(object.uniforms), ...object.view_uniforms]);
    for (const name of this.uniformTypes.keys()) {
      if (!known.has(name)) throw new Error(`object ${object.name}: active uniform ${name} has no value in the scene`);
    }
    this.vao = gl.createVertexArray();
    gl.bindVertexArray(this.vao);
    for (const attribute of object.attributes) {
      const data = decode(attribute.data, Float32Array);
      gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer());
      gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
      gl.enableVertexAttribArray(attribute.location);
      gl.vertexAttribPointer(attribute.location, attribute.components, gl.FLOAT, false, 0, 0);
      this.vertexCount = data.length / attribute.components;
    }
    if (Number(object.defines.PGL_OUTPUT_ID)) {  // ES has no gl_PrimitiveID: each vertex carries its triangle's index
      const ids = Int32Array.from({ length: this.vertexCount }, (_, i) => Math.floor(i / 3));
      gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer());
      gl.bufferData(gl.ARRAY_BUFFER, ids, gl.STATIC_DRAW);
      gl.enableVertexAttribArray(object.primitive_id_location);
      gl.vertexAttribIPointer(object.primitive_id_location, 1, gl.INT, 0, 0);
    }
    gl.bindVertexArray(null);
    this.maps = object.maps.map((map) => createMap(gl, map));
    this.lightBuffer = object.lights.length ? gl.createBuffer() : null;
  }

  /** The std140 bytes of u_light[] with the lights moved to eye space by ``view`` (plan.pack_lights). */
  lightBlock(layout, view) {
    const data = new Float32Array((layout.stride / 4) * this.object.lights.length);
    this.object.lights.forEach((light, i) => {
      const values = { ...light.fields };
      if (light.type === "directional") {
        values.position = [...normalize(rotate(view, light.vector)), 0];
      } else {
        values.position = [...transform(view, [...light.vector, 1]).slice(0, 3), 1];
      }
      values.spotDirection = normalize(rotate(view, light.spot_direction));
      for (const field of layout.fields) {
        data.set([values[field.name]].flat(), (i * layout.stride + field.offset) / 4);
      }
    });
    return data;
  }

  draw(gl, layout, view, projection) {
    const modelView = multiply(view, this.object.model);
    const values = { ...this.object.uniforms, u_model_view: modelView, u_projection: projection,
      u_normal_matrix: normalMatrix(modelView) };
    gl.useProgram(this.program);
    for (const [name, type] of this.uniformTypes) {
      setUniform(gl, gl.getUniformLocation(this.program, name), type, values[name], name);
    }
    for (const { unit, texture } of this.maps) {
      gl.activeTexture(gl.TEXTURE0 + unit);
      gl.bindTexture(gl.TEXTURE_2D, texture);
    }
    if (this.lightBuffer) {
      gl.bindBuffer(gl.UNIFORM_BUFFER, this.lightBuffer);
      gl.bufferData(gl.UNIFORM_BUFFER, this.lightBlock(layout, view), gl.DYNAMIC_DRAW);
      gl.uniformBlockBinding(this.program, gl.getUniformBlockIndex(this.program, layout.block), LIGHT_BLOCK_BINDING);
      gl.bindBufferBase(gl.UNIFORM_BUFFER, LIGHT_BLOCK_BINDING, this.lightBuffer);
    }
    if (this.object.cull_back_faces) gl.enable(gl.CULL_FACE); else gl.disable(gl.CULL_FACE);
    gl.bindVertexArray(this.vao);
    gl.drawArrays(gl.TRIANGLES, 0, this.vertexCount);
    gl.bindVertexArray(null);
  }
}

/** The shader files a scene uses, fetched from ``shaderRoot`` (the pack's folder): path -> text. */
export async function fetchShaders(scene, shaderRoot) {
  const paths = [...new Set(scene.objects.flatMap((o) => [o.shaders.vert, o.shaders.frag]))];
  const texts = await Promise.all(paths.map(async (path) => {
    const response = await fetch(`${shaderRoot}/${path}`);
    if (!response.ok) throw new Error(`${shaderRoot}/${path}: HTTP ${response.status}`);
    return response.text();
  }));
  return Object.fromEntries(paths.map((path, i) => [path, texts[i]]));
}

/** A scene uploaded to ``gl``, drawn into its own RGBA8 + RG32I + depth target of a given size. */
export class SceneRenderer {
  constructor(gl, scene, shaderTexts) {
    this.gl = gl;
    this.scene = scene;
    this.objects = scene.objects.map((object) => new DrawObject(gl, object, shaderTexts));
    this.target = null;
  }

  _ensureTarget(width, height) {
    const gl = this.gl;
    if (this.target && this.target.width === width && this.target.height === height) return this.target;
    const color = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, color);
    gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA8, width, height);
    const ids = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, ids);
    gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RG32I, width, height);
    const depth = gl.createRenderbuffer();
    gl.bindRenderbuffer(gl.RENDERBUFFER, depth);
    gl.renderbufferStorage(gl.RENDERBUFFER, gl.DEPTH_COMPONENT24, width, height);
    const framebuffer = gl.createFramebuffer();
    gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, color, 0);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT1, gl.TEXTURE_2D, ids, 0);
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.RENDERBUFFER, depth);
    gl.drawBuffers([gl.COLOR_ATTACHMENT0, gl.COLOR_ATTACHMENT1]);
    if (gl.checkFramebufferStatus(gl.FRAMEBUFFER) !== gl.FRAMEBUFFER_COMPLETE) throw new Error("incomplete render target");
    this.target = { width, height, framebuffer };
    return this.target;
  }

  /** Draw with ``camera`` ({eye, target, up, fov_y_deg, near, far}) into the target. */
  render(camera, width, height) {
    const gl = this.gl;
    const target = this._ensureTarget(width, height);
    gl.bindFramebuffer(gl.FRAMEBUFFER, target.framebuffer);
    gl.viewport(0, 0, width, height);
    gl.clearBufferfv(gl.COLOR, 0, this.scene.background);
    gl.clearBufferiv(gl.COLOR, 1, [0, 0, 0, 0]);
    gl.clearBufferfv(gl.DEPTH, 0, [1.0]);
    gl.enable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LESS);
    const view = lookAt(camera.eye, camera.target, camera.up);
    const projection = perspective(camera.fov_y_deg, width / height, camera.near, camera.far);
    for (const object of this.objects) object.draw(gl, this.scene.light_block, view, projection);
  }

  /** The target's pixels, bottom row first: RGBA8 colour and (object index + 1, triangle) ids. */
  readPixels() {
    const gl = this.gl;
    const { width, height, framebuffer } = this.target;
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, framebuffer);
    const color = new Uint8Array(width * height * 4);
    gl.readBuffer(gl.COLOR_ATTACHMENT0);
    gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, color);
    const ids = new Int32Array(width * height * 4);
    gl.readBuffer(gl.COLOR_ATTACHMENT1);
    gl.readPixels(0, 0, width, height, gl.RGBA_INTEGER, gl.INT, ids);
    return { width, height, color, ids };
  }

  /** Copy the colour target onto the canvas (the default framebuffer). */
  present() {
    const gl = this.gl;
    const { width, height, framebuffer } = this.target;
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, framebuffer);
    gl.readBuffer(gl.COLOR_ATTACHMENT0);
    gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, null);
    gl.blitFramebuffer(0, 0, width, height, 0, 0, gl.canvas.width, gl.canvas.height, gl.COLOR_BUFFER_BIT, gl.NEAREST);
  }
}

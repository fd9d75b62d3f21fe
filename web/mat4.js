// Column-major 4x4 and 3x3 matrices in plain arrays of float64 (JavaScript numbers), the same
// formulas as pygl_lighting.transforms (pyrr): the page computes its view-dependent uniforms in
// float64 and rounds them to float32 only on upload, as the Python host does.

export function subtract(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
export function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
export function cross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
export function normalize(v) { const n = Math.sqrt(dot(v, v)); return [v[0] / n, v[1] / n, v[2] / n]; }

/** m (column-major 4x4) times column vector v (4 components). */
export function transform(m, v) {
  const out = [0, 0, 0, 0];
  for (let row = 0; row < 4; row++) {
    for (let col = 0; col < 4; col++) out[row] += m[col * 4 + row] * v[col];
  }
  return out;
}

/** The upper 3x3 of m times the 3-vector v (a direction). */
export function rotate(m, v) {
  return [0, 1, 2].map((row) => m[row] * v[0] + m[4 + row] * v[1] + m[8 + row] * v[2]);
}

export function multiply(a, b) {
  const out = new Array(16).fill(0);
  for (let col = 0; col < 4; col++) {
    for (let row = 0; row < 4; row++) {
      for (let k = 0; k < 4; k++) out[col * 4 + row] += a[k * 4 + row] * b[col * 4 + k];
    }
  }
  return out;
}

/** World -> eye space: the eye at the origin looking down -Z, up towards +Y (gluLookAt). */
export function lookAt(eye, target, up) {
  const f = normalize(subtract(target, eye));
  const s = normalize(cross(f, up));
  const u = normalize(cross(s, f));
  return [s[0], u[0], -f[0], 0, s[1], u[1], -f[1], 0, s[2], u[2], -f[2], 0,
    -dot(s, eye), -dot(u, eye), dot(f, eye), 1];
}

/** Eye -> clip space: OpenGL's symmetric frustum, depth to [-1, 1] (pyrr's formula). */
export function perspective(fovYDeg, aspect, near, far) {
  const ymax = near * Math.tan((fovYDeg * Math.PI) / 360.0);
  const xmax = ymax * aspect;
  const e = (2.0 * near) / (xmax - -xmax);
  const f = (2.0 * near) / (ymax - -ymax);
  const c = -(far + near) / (far - near);
  const d = (-2.0 * far * near) / (far - near);
  return [e, 0, 0, 0, 0, f, 0, 0, 0, 0, c, -1, 0, 0, d, 0];
}

/** The inverse transpose of m's upper 3x3, column-major 3x3: keeps normals perpendicular. */
export function normalMatrix(m) {
  const [a, b, c, d, e, f, g, h, i] = [m[0], m[4], m[8], m[1], m[5], m[9], m[2], m[6], m[10]]; // rows
  const cofactors = [e * i - f * h, -(d * i - f * g), d * h - e * g,
    -(b * i - c * h), a * i - c * g, -(a * h - b * g),
    b * f - c * e, -(a * f - c * d), a * e - b * d]; // row-major cofactor matrix
  const det = a * cofactors[0] + b * cofactors[1] + c * cofactors[2];
  // inverse = adjugate / det = cofactors^T / det, so its transpose is cofactors / det.
  return [0, 1, 2].flatMap((col) => [0, 1, 2].map((row) => cofactors[row * 3 + col] / det));
}

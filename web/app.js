// The page: a panel to switch scenes, orbit controls, and window.pgl for tests and scripts.
// The server (pygl-lighting serve) gives /scenes.json (names), /scene.json?name=NAME (a scene as
// export.web_scene makes it) and the shader pack's ES pairs under /shaders/.
import { SceneRenderer, fetchShaders } from "./pgl.js";
import { cross, dot, normalize, subtract } from "./mat4.js";

const canvas = document.getElementById("view");
const gl = canvas.getContext("webgl2", { antialias: false, preserveDrawingBuffer: true });
const select = document.getElementById("scenes");
const errorLine = document.getElementById("error");
let current = null; // { renderer, camera }

async function loadScene(name) {
  const response = await fetch(`scene.json?name=${encodeURIComponent(name)}`);
  if (!response.ok) throw new Error(`scene ${name}: HTTP ${response.status} ${await response.text()}`);
  const scene = await response.json();
  const renderer = new SceneRenderer(gl, scene, await fetchShaders(scene, "shaders"));
  current = { renderer, camera: { ...scene.camera } };
  return current;
}

function draw() {
  if (!current) return;
  canvas.width = canvas.clientWidth;
  canvas.height = canvas.clientHeight;
  current.renderer.render(current.camera, canvas.width, canvas.height);
  current.renderer.present();
}

/** Orbit: drag turns the eye around the target (about the up axis and the camera's right axis). */
function orbit(dx, dy) {
  const camera = current.camera;
  const offset = subtract(camera.eye, camera.target);
  const distance = Math.sqrt(dot(offset, offset));
  const up = normalize(camera.up);
  const right = normalize(cross(up, offset));
  const turn = (v, axis, angle) => { // Rodrigues' rotation of v about a unit axis
    const c = Math.cos(angle), s = Math.sin(angle), k = cross(axis, v), d = dot(axis, v) * (1 - c);
    return [0, 1, 2].map((i) => v[i] * c + k[i] * s + axis[i] * d);
  };
  let next = turn(offset, up, -dx * 0.01);
  const pitched = turn(next, right, -dy * 0.01);
  if (Math.abs(dot(normalize(pitched), up)) < 0.99) next = pitched; // never over the pole
  camera.eye = next.map((v, i) => camera.target[i] + (v / Math.sqrt(dot(next, next))) * distance);
  draw();
}

function zoom(factor) {
  const camera = current.camera;
  camera.eye = camera.eye.map((v, i) => camera.target[i] + (v - camera.target[i]) * factor);
  draw();
}

async function show(name) {
  errorLine.textContent = "";
  try {
    await loadScene(name);
    draw();
  } catch (error) {
    errorLine.textContent = String(error.message || error);
    throw error;
  }
}

canvas.addEventListener("pointerdown", (event) => {
  canvas.setPointerCapture(event.pointerId);
  const move = (e) => current && orbit(e.movementX, e.movementY);
  canvas.addEventListener("pointermove", move);
  canvas.addEventListener("pointerup", () => canvas.removeEventListener("pointermove", move), { once: true });
});
canvas.addEventListener("wheel", (event) => { event.preventDefault(); if (current) zoom(Math.exp(event.deltaY * 0.001)); });
window.addEventListener("resize", draw);
select.addEventListener("change", () => show(select.value));

/** For tests and scripts: render scene ``name`` at its own camera into a width x height target;
 *  returns the pixels (bottom row first) as plain arrays. */
window.pgl = {
  async render(name, width, height) {
    const { renderer, camera } = await loadScene(name);
    renderer.render(camera, width, height);
    const { color, ids } = renderer.readPixels();
    return { width, height, color: Array.from(color), ids: Array.from(ids) };
  },
};

const names = await (await fetch("scenes.json")).json();
for (const name of names) select.add(new Option(name, name));
select.value = new URLSearchParams(location.search).get("scene") || names[0];
window.pgl.ready = show(select.value).then(() => true, () => false);

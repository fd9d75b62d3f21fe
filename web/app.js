// The page: a panel to switch scenes and edit their lights and materials, orbit controls, and
// window.pgl for tests and scripts. The server (pygl-lighting serve) gives /scenes.json (names),
// /scene.json?name=NAME&edits=JSON (a scene as export.web_scene makes it, with the edits applied
// and, under "editable", the values the controls show), /scene-stamp.json?name=NAME (the scene
// file's stamp, polled to reload it when it changes) and the shader pack's ES pairs under /shaders/.
import { SceneRenderer, fetchShaders } from "./pgl.js";
import { cross, dot, normalize, subtract } from "./mat4.js";

const STAMP_POLL_MS = 1000;
const canvas = document.getElementById("view");
const gl = canvas.getContext("webgl2", { antialias: false, preserveDrawingBuffer: true });
const select = document.getElementById("scenes");
const controls = document.getElementById("controls");
const errorLine = document.getElementById("error");
// { name, renderer, camera, editable, edits: {lights: {i: {...}}, objects: {i: {...}}}, applied, stamp }
let current = null;

async function fetchScene(name, edits) {
  const query = new URLSearchParams({ name });
  if (edits) query.set("edits", edits);
  const response = await fetch(`scene.json?${query}`);
  if (!response.ok) throw new Error(`scene ${name}: HTTP ${response.status} ${await response.text()}`);
  const scene = await response.json();
  return { scene, renderer: new SceneRenderer(gl, scene, await fetchShaders(scene, "shaders")) };
}

async function fetchStamp(name) {
  const response = await fetch(`scene-stamp.json?${new URLSearchParams({ name })}`);
  if (!response.ok) throw new Error(`scene ${name}: HTTP ${response.status} ${await response.text()}`);
  return JSON.stringify((await response.json()).stamp);
}

/** Scene ``name`` as its file says (no edits), at its own camera. */
async function loadScene(name) {
  const stamp = await fetchStamp(name);
  const { scene, renderer } = await fetchScene(name, "");
  return { name, renderer, camera: { ...scene.camera }, editable: scene.editable, edits: { lights: {}, objects: {} },
           applied: "", stamp };
}

/** Draw at the canvas's size in device pixels (its CSS size times devicePixelRatio). */
function draw() {
  if (!current) return;
  const ratio = window.devicePixelRatio || 1;
  canvas.width = Math.max(1, Math.round(canvas.clientWidth * ratio));
  canvas.height = Math.max(1, Math.round(canvas.clientHeight * ratio));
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

// ---- the controls: a light's colours and position, a material's colours and shininess ----------

const toHex = (rgb) => "#" + rgb.slice(0, 3).map((c) => Math.round(255 * Math.min(Math.max(c, 0), 1))
  .toString(16).padStart(2, "0")).join("");
const fromHex = (hex, alpha) => [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16) / 255).concat([alpha]);

function field(label, input) {
  const row = document.createElement("label");
  row.append(`${label} `, input);
  return row;
}

function input(id, attributes, onInput) {
  const element = Object.assign(document.createElement("input"), { id, ...attributes });
  element.addEventListener("input", () => onInput(element));
  return element;
}

/** One group of controls: ``group`` "lights" or "objects", item ``index`` with its ``values``. */
function itemControls(group, index, values, title) {
  const box = document.createElement("fieldset");
  box.append(Object.assign(document.createElement("legend"), { textContent: title }));
  const prefix = `${group === "lights" ? "light" : "object"}-${index}`;
  const edit = (name, value) => {
    current.edits[group][index] = { ...current.edits[group][index], [name]: value };
    window.pgl.settled = window.pgl.settled.then(applyEdits);
  };
  for (const name of ["emission", "ambient", "diffuse", "specular"]) {
    if (!(name in values)) continue;
    const alpha = values[name][3];
    box.append(field(name, input(`${prefix}-${name}`, { type: "color", value: toHex(values[name]) },
                                 (e) => edit(name, fromHex(e.value, alpha)))));
  }
  if ("vector" in values) {
    const vector = [...values.vector];
    const row = document.createElement("div");
    row.append(values.type === "directional" ? "towards the light " : "position ");
    vector.forEach((v, axis) => row.append(input(`${prefix}-vector-${axis}`, { type: "number", step: "0.1", value: v },
      (e) => { if (e.value !== "") { vector[axis] = Number(e.value); edit("vector", [...vector]); } })));
    box.append(row);
  }
  if ("shininess" in values) {
    const shown = Object.assign(document.createElement("span"), { textContent: values.shininess });
    box.append(field("shininess", input(`${prefix}-shininess`, { type: "range", min: 0, max: 128, step: 1,
      value: values.shininess }, (e) => { shown.textContent = e.value; edit("shininess", Number(e.value)); })), shown);
  }
  return box;
}

function showControls(editable) {
  controls.replaceChildren(
    ...editable.lights.map((light, i) => itemControls("lights", i, light, `light ${i} (${light.type})`)),
    ...editable.objects.map((object, i) => itemControls("objects", i, object, object.name)));
}

/** Draw the current scene with its latest edits (the server plans the edited scene); a bad edit
 *  leaves the last good image, its error shown. */
async function applyEdits() {
  const edits = JSON.stringify(current.edits);
  if (edits === current.applied) return;
  const shown = current;
  try {
    const { renderer } = await fetchScene(shown.name, edits);
    if (current !== shown) return; // another scene came meanwhile
    Object.assign(current, { renderer, applied: edits });
    errorLine.textContent = "";
    draw();
  } catch (error) {
    errorLine.textContent = String(error.message || error);
  }
}

// ---- scenes: switching, and reloading a file that changed --------------------------------------

async function show(name) {
  errorLine.textContent = "";
  try {
    current = await loadScene(name);
    showControls(current.editable);
    draw();
  } catch (error) {
    errorLine.textContent = String(error.message || error);
    throw error;
  }
}

/** The file's values replace the edits; the camera the user orbited to stays. */
async function reloadIfChanged() {
  const shown = current;
  if (!shown) return;
  try {
    if (await fetchStamp(shown.name) === shown.stamp || current !== shown) return;
    const loaded = await loadScene(shown.name);
    if (current !== shown) return;
    current = { ...loaded, camera: shown.camera };
    showControls(current.editable);
    errorLine.textContent = "";
    draw();
    window.pgl.reloads += 1;
  } catch (error) { // e.g. a file that no longer loads: the last good scene stays
    errorLine.textContent = String(error.message || error);
  }
}

canvas.addEventListener("pointerdown", (event) => {
  canvas.setPointerCapture(event.pointerId);
  const move = (e) => current && orbit(e.movementX, e.movementY);
  canvas.addEventListener("pointermove", move);
  canvas.addEventListener("pointerup", () => canvas.removeEventListener("pointermove", move), { once: true });
});
canvas.addEventListener("wheel", (event) => { event.preventDefault(); if (current) zoom(Math.exp(event.deltaY * 0.001)); });
window.addEventListener("resize", draw); // also when devicePixelRatio changes (the browser's zoom)
select.addEventListener("change", () => show(select.value));

/** For tests and scripts. ``render``: scene ``name`` as its file says, at its own camera, into a
 *  width x height target; ``frame``: the scene on screen (its edits included) likewise; both
 *  return the pixels (bottom row first) as plain arrays. ``settled``: a promise of the last edit
 *  drawn; ``reloads``: how many times the file was read again on change. */
window.pgl = {
  async render(name, width, height) {
    const { renderer, camera } = await loadScene(name);
    return pixels(renderer, camera, width, height);
  },
  frame(width, height) {
    const result = pixels(current.renderer, current.camera, width, height);
    draw();
    return result;
  },
  settled: Promise.resolve(),
  reloads: 0,
};

function pixels(renderer, camera, width, height) {
  renderer.render(camera, width, height);
  const { color, ids } = renderer.readPixels();
  return { width, height, color: Array.from(color), ids: Array.from(ids) };
}

const names = await (await fetch("scenes.json")).json();
for (const name of names) select.add(new Option(name, name));
select.value = new URLSearchParams(location.search).get("scene") || names[0];
window.pgl.ready = show(select.value).then(() => true, () => false);
setInterval(reloadIfChanged, STAMP_POLL_MS);

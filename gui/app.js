// Front end of `fast gui`: panels that send inputs to the server's JSON API and draw what comes back.
// The server owns every number (shape, pose, IK, mass properties); this file only displays them.
// Frames: the manikin frame of the library (metres; x forward, y left, z up) is the scene's frame.

import * as THREE from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";

const token = new URLSearchParams(location.search).get("token") || "";
const $ = (id) => document.getElementById(id);
let info = null;     // GET /api/info
let current = null;  // state of the working manikin (api.hpp: Api::state)
let pending = 0;     // requests in flight (the browser test waits for 0)

// ---- server calls -------------------------------------------------------------------------------

async function api(method, path, body) {
  pending++;
  document.body.dataset.busy = "1";
  try {
    const raw = body instanceof ArrayBuffer;  // a file's bytes (mesh upload), else JSON
    const res = await fetch(path, {
      method,
      headers: { "X-Fast-Token": token, ...(body === undefined ? {} : { "Content-Type": raw ? "application/octet-stream" : "application/json" }) },
      body: body === undefined ? undefined : raw ? body : JSON.stringify(body),
    });
    if (!res.ok) {
      let msg = `${res.status} ${res.statusText}`;
      try { msg = (await res.json()).error || msg; } catch (_) { /* not JSON */ }
      throw new Error(msg);
    }
    return path.includes("format=bin") ? await res.arrayBuffer() : await res.json();
  } finally {
    if (--pending === 0) document.body.dataset.busy = "0";
  }
}

// Show a server error next to the field that caused it (key = data-for), or clear it.
function fieldError(key, err) {
  const el = document.querySelector(`.err[data-for="${key}"]`);
  if (el) el.textContent = err ? err.message || String(err) : "";
  if (err) $("status").textContent = "error: " + (err.message || err);
}

// Run an edit after those before it (in the order the user made them); its error goes next to
// `key`, a new state redraws everything.
let queue = Promise.resolve();
function edit(key, work) {
  pending++;  // busy from the moment the edit is queued (the browser test waits for idle)
  document.body.dataset.busy = "1";
  queue = queue.then(() => runEdit(key, work)).finally(() => {
    if (--pending === 0) document.body.dataset.busy = "0";
  });
  return queue;
}
async function runEdit(key, work) {
  fieldError(key, null);
  try {
    const s = await work();
    if (s && s.id) await setState(s);
    $("status").textContent = "ready";
  } catch (e) {
    fieldError(key, e);
    if (current) showState(current, true);  // the fields go back to the server's values
  }
}

// ---- the 3-D view -------------------------------------------------------------------------------

const view = $("view");
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
renderer.setClearColor(0xeef1f5);
view.appendChild(renderer.domElement);
const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(35, 1, 0.01, 100);
camera.up.set(0, 0, 1);
camera.position.set(5, -2, 1.2);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.set(0, 0, 0.9);
scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 2.0));
const sun = new THREE.DirectionalLight(0xffffff, 1.5);
sun.position.set(3, -2, 5);
scene.add(sun);
const grid = new THREE.GridHelper(4, 20, 0x99a, 0xccd);
grid.rotation.x = Math.PI / 2;  // the floor is the manikin frame's x-y plane
scene.add(grid);
const cgMarker = new THREE.Mesh(new THREE.SphereGeometry(0.03, 20, 12),
  new THREE.MeshBasicMaterial({ color: 0xd01010, depthTest: false }));
cgMarker.renderOrder = 10;
scene.add(cgMarker);

// IK handles: one sphere per effector at the position the server reports; drag one and release:
// the server's IK solver moves the chain toward it (nearest reachable pose, residual shown).
const handles = {};
const handleGroup = new THREE.Group();
scene.add(handleGroup);
function placeHandles(effectors) {
  for (const [name, p] of Object.entries(effectors)) {
    if (!handles[name]) {
      handles[name] = new THREE.Mesh(new THREE.SphereGeometry(0.035, 16, 10),
        new THREE.MeshBasicMaterial({ color: 0x10a050, transparent: true, opacity: 0.75, depthTest: false }));
      handles[name].renderOrder = 11;
      handles[name].userData.effector = name;
      handleGroup.add(handles[name]);
    }
    handles[name].position.set(...p);
  }
}

// The skeleton (bones between joint centres) and the principal axes of inertia at the cg, on demand.
const skeleton = new THREE.LineSegments(new THREE.BufferGeometry(),
  new THREE.LineBasicMaterial({ color: 0x202020, depthTest: false }));
skeleton.renderOrder = 9;
const axes = new THREE.LineSegments(new THREE.BufferGeometry(),
  new THREE.LineBasicMaterial({ vertexColors: true, depthTest: false }));
axes.renderOrder = 9;
const jointAxes = new THREE.LineSegments(new THREE.BufferGeometry(),
  new THREE.LineBasicMaterial({ vertexColors: true, depthTest: false }));
jointAxes.renderOrder = 9;
skeleton.frustumCulled = axes.frustumCulled = jointAxes.frustumCulled = false;  // geometry replaced on every state
scene.add(skeleton, axes, jointAxes);
const dofColours = [[0.85, 0.1, 0.1], [0.1, 0.6, 0.1], [0.1, 0.2, 0.9]];
function placeOverlays(s) {
  skeleton.geometry.setAttribute("position",
    new THREE.Float32BufferAttribute(s.skeleton_m.flatMap((b) => [...b.from_m, ...b.to_m]), 3));
  const c = s.mass.cg_m, L = 0.45;
  axes.geometry.setAttribute("position", new THREE.Float32BufferAttribute(
    s.principal_axes_manikin.flatMap((a) => [c[0] - L * a[0], c[1] - L * a[1], c[2] - L * a[2], c[0] + L * a[0], c[1] + L * a[1], c[2] + L * a[2]]), 3));
  axes.geometry.setAttribute("color", new THREE.Float32BufferAttribute([1, 0, 0, 1, 0, 0, 0, 0.6, 0, 0, 0.6, 0, 0, 0, 1, 0, 0, 1], 3));
  // each DOF's rotation axis at its joint centre (the child's end of the bone): first red, then green, blue
  const jp = [], jc = [];
  for (const b of s.skeleton_m)
    Object.values(b.axes).forEach((a, k) => {
      jp.push(...b.to_m, b.to_m[0] + 0.09 * a[0], b.to_m[1] + 0.09 * a[1], b.to_m[2] + 0.09 * a[2]);
      jc.push(...dofColours[k % 3], ...dofColours[k % 3]);
    });
  jointAxes.geometry.setAttribute("position", new THREE.Float32BufferAttribute(jp, 3));
  jointAxes.geometry.setAttribute("color", new THREE.Float32BufferAttribute(jc, 3));
  jointAxes.visible = $("show-joint-axes").checked;
  skeleton.geometry.computeBoundingSphere();
  axes.geometry.computeBoundingSphere();
  skeleton.visible = $("show-skeleton").checked;
  axes.visible = $("show-axes").checked;
  redraw();
}
$("show-skeleton").addEventListener("change", () => { skeleton.visible = $("show-skeleton").checked; redraw(); });
$("show-axes").addEventListener("change", () => { axes.visible = $("show-axes").checked; redraw(); });
$("show-joint-axes").addEventListener("change", () => { jointAxes.visible = $("show-joint-axes").checked; redraw(); });

let body = null;  // THREE.Mesh of the manikin
let meshTags = null, vertexTag = null, tagNames = [];
let hovered = -1;

// A distinct colour per tag: segments warm/neutral, items blue, joint fillers grey.
function tagColour(name, i) {
  if (name.startsWith("joint_")) return new THREE.Color(0xb0a89e);
  if (!info || !info.segments.includes(name)) return new THREE.Color(0x3a6fd8);
  return new THREE.Color().setHSL((0.05 + 0.09 * (i % 7)) % 1, 0.45, 0.62);
}

function paint() {
  const col = body.geometry.attributes.color;
  for (let v = 0; v < vertexTag.length; v++) {
    const t = vertexTag[v];
    const c = t === hovered ? new THREE.Color(0xffd400) : tagColour(tagNames[t], t);
    col.setXYZ(v, c.r, c.g, c.b);
  }
  col.needsUpdate = true;
  redraw();
}

// The binary mesh (api.hpp: mesh_binary) into a coloured BufferGeometry.
function buildMesh(buf) {
  const head = new DataView(buf);
  const hlen = head.getUint32(8, true);
  const header = JSON.parse(new TextDecoder().decode(new Uint8Array(buf, 12, hlen)));
  let off = Math.ceil((12 + hlen) / 4) * 4;
  const nv = header.vertices, nt = header.triangles;
  const positions = new Float32Array(buf, off, 3 * nv); off += 12 * nv;
  const indices = new Uint32Array(buf, off, 3 * nt); off += 12 * nt;
  meshTags = new Uint32Array(buf, off, nt);
  tagNames = header.tag_names;
  vertexTag = new Uint32Array(nv);
  for (let t = 0; t < nt; t++) for (let k = 0; k < 3; k++) vertexTag[indices[3 * t + k]] = meshTags[t];
  const g = new THREE.BufferGeometry();
  g.setAttribute("position", new THREE.BufferAttribute(positions, 3));
  g.setAttribute("color", new THREE.BufferAttribute(new Float32Array(3 * nv), 3));
  g.setIndex(new THREE.BufferAttribute(indices, 1));
  g.computeVertexNormals();
  g.computeBoundingBox();
  if (body) { scene.remove(body); body.geometry.dispose(); }
  body = new THREE.Mesh(g, new THREE.MeshStandardMaterial({ vertexColors: true, roughness: 0.8 }));
  scene.add(body);
  hovered = -1;
  paint();
}

function resize() {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h);
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
  redraw();
}
window.addEventListener("resize", resize);

// Front (from +x), side (from −y: x forward to the right), top (from +z).
function setView(which) {
  const box = body ? body.geometry.boundingBox : new THREE.Box3(new THREE.Vector3(-0.3, -0.3, 0), new THREE.Vector3(0.3, 0.3, 1.8));
  const c = box.getCenter(new THREE.Vector3());
  const d = 2.4 * Math.max(box.max.z - box.min.z, box.max.x - box.min.x, 0.5) / (2 * Math.tan((camera.fov * Math.PI) / 360));
  const dir = { front: [1, 0, 0], side: [0, -1, 0], top: [-1e-3, 0, 1] }[which];
  camera.position.set(c.x + d * dir[0] * 0.5, c.y + d * dir[1] * 0.5, c.z + d * dir[2] * 0.5);
  controls.target.copy(c);
  controls.update();
}
document.querySelectorAll("[data-view]").forEach((b) => b.addEventListener("click", () => setView(b.dataset.view)));

const raycaster = new THREE.Raycaster();
function pointer(ev) {
  const r = renderer.domElement.getBoundingClientRect();
  raycaster.setFromCamera(new THREE.Vector2(((ev.clientX - r.left) / r.width) * 2 - 1, -((ev.clientY - r.top) / r.height) * 2 + 1), camera);
}
let dragging = null;  // {handle, plane}
renderer.domElement.addEventListener("pointerdown", (ev) => {
  pointer(ev);
  const hit = raycaster.intersectObjects(handleGroup.children)[0];
  if (!hit || !current) return;
  const normal = camera.getWorldDirection(new THREE.Vector3());
  dragging = { handle: hit.object, plane: new THREE.Plane().setFromNormalAndCoplanarPoint(normal, hit.object.position) };
  controls.enabled = false;
  renderer.domElement.setPointerCapture(ev.pointerId);
});
renderer.domElement.addEventListener("pointerup", (ev) => {
  if (!dragging) return;
  const { handle } = dragging;
  dragging = null;
  controls.enabled = true;
  renderer.domElement.releasePointerCapture(ev.pointerId);
  const e = handle.userData.effector;
  $("effector").value = e;
  ["tx", "ty", "tz"].forEach((k, i) => { $(k).value = handle.position.getComponent(i).toFixed(4); });
  edit("reach", async () => {
    const s = await api("POST", `/api/manikins/${current.id}/reach`,
      { effector: e, target_m: handle.position.toArray(), clamp: true });
    $("residual").textContent = s.ik.residual_m.toExponential(2);
    return s;
  });
});
renderer.domElement.addEventListener("pointermove", (ev) => {
  if (!body) return;
  pointer(ev);
  if (dragging) {
    raycaster.ray.intersectPlane(dragging.plane, dragging.handle.position);
    redraw();
    return;
  }
  const hit = raycaster.intersectObject(body)[0];
  const t = hit ? meshTags[hit.faceIndex] : -1;
  if (t !== hovered) {
    hovered = t;
    $("hover").textContent = t >= 0 ? tagNames[t] : "";
    paint();
  }
});

// Draw only when something changed (SwiftShader and laptops: no redraw loop at idle).
let needsRender = true;
const redraw = () => { needsRender = true; };
controls.addEventListener("change", redraw);
function animate() {
  requestAnimationFrame(animate);
  if (!needsRender) return;
  needsRender = false;
  renderer.render(scene, camera);
}

// ---- panels -------------------------------------------------------------------------------------

const fmt = (x, n = 4) => Number(x).toFixed(n);

// A field takes the server's value unless the user is typing in it (`force`: after a refused edit).
let forceFields = false;
function setField(el, v) {
  if (forceFields || el !== document.activeElement) el.value = v;
}

function showState(s, force = false) {
  forceFields = force;
  const sp = s.spec;
  setField($("sex"), sp.sex);
  setField($("stature"), sp.stature_m.toFixed(3));
  setField($("stature-num"), sp.stature_m.toFixed(3));
  setField($("mass"), sp.mass_kg.toFixed(1));
  setField($("mass-num"), sp.mass_kg.toFixed(1));
  setField($("pose"), sp.pose);
  for (const el of document.querySelectorAll("#joints input[data-key]")) setField(el, s.angles_deg[el.dataset.key] ?? 0);
  const m = s.mass;
  $("m-mass").textContent = fmt(m.mass_kg, 3);
  $("m-cg").textContent = m.cg_m.map((x) => fmt(x)).join(", ");
  $("m-principal").textContent = m.principal_moments_kg_m2.map((x) => fmt(x, 3)).join(", ");
  $("m-inertia").innerHTML = m.inertia_kg_m2.map((r) => `<tr>${r.map((x) => `<td>${fmt(x)}</td>`).join("")}</tr>`).join("");
  $("warnings").innerHTML = "";
  for (const w of m.warnings) $("warnings").appendChild(Object.assign(document.createElement("li"), { textContent: w }));
  cgMarker.position.set(...m.cg_m);
  redraw();
  placeHandles(s.effectors_m);
  placeOverlays(s);
  $("attached").innerHTML = "";
  s.equipment.forEach((name, i) => {
    const item = s.spec.equipment[i];
    const li = document.createElement("li");
    li.dataset.item = name;
    li.append(name + " ");
    const b = Object.assign(document.createElement("button"), { textContent: "remove" });
    b.dataset.item = name;
    b.addEventListener("click", () => edit(`place-${name}`, () => api("DELETE", `/api/manikins/${current.id}/equipment/${encodeURIComponent(name)}`)));
    li.appendChild(b);
    // placement on the body: offset (m, standing manikin axes) and rotation (deg about x, y, z)
    const row = document.createElement("div");
    row.className = "row";
    const fields = (key, values, step, unit) => {
      const inputs = values.map((v) => Object.assign(document.createElement("input"), { type: "number", step, value: v }));
      inputs.forEach((el, k) => { el.dataset.place = `${key}.${k}`; });
      row.append(Object.assign(document.createElement("span"), { className: "unit", textContent: key.replace(/_(m|deg)$/, "") }),
        ...inputs, Object.assign(document.createElement("span"), { className: "unit", textContent: unit }));
      return inputs;
    };
    const offset = fields("offset_m", item.offset_m, 0.01, "m");
    const rotation = fields("rotation_deg", item.rotation_deg, 5, "deg");
    const err = Object.assign(document.createElement("span"), { className: "err" });
    err.dataset.for = `place-${name}`;
    row.appendChild(err);
    const send = () => {
      const body = { offset_m: offset.map((el) => Number(el.value)), rotation_deg: rotation.map((el) => Number(el.value)) };
      const now = current.spec.equipment[i];
      if (JSON.stringify([now.offset_m, now.rotation_deg]) === JSON.stringify([body.offset_m, body.rotation_deg])) return;  // no change
      edit(`place-${name}`, () => api("PUT", `/api/manikins/${current.id}/equipment/${encodeURIComponent(name)}`, body));
    };
    [...offset, ...rotation].forEach((el) => el.addEventListener("change", send));
    li.appendChild(row);
    $("attached").appendChild(li);
  });
  if (s.name && !$("save-name").value) $("save-name").value = s.name;
  $("undo").disabled = !s.undo;
  $("redo").disabled = !s.redo;
  updateExportLink();
  forceFields = false;
}

async function setState(s) {
  const first = !body;
  current = s;
  sessionStorage.setItem("fast-gui-id", s.id);
  showState(s);
  buildMesh(await api("GET", `/api/manikins/${s.id}/mesh?format=bin`));
  if (first) setView("front");
}

function updateExportLink() {
  if (!current) return;
  const q = new URLSearchParams({ format: $("export-format").value, frame: $("export-frame").value,
    surface: $("export-surface").value, token });
  $("export").href = `/api/manikins/${current.id}/export?${q}`;
}
["export-format", "export-frame", "export-surface"].forEach((id) => $(id).addEventListener("change", updateExportLink));

function bodyEdit(key, payload) {
  if (current && !("preset" in payload) && Object.entries(payload).every(([k, v]) => current.spec[k] === v)) return;  // no change
  edit(key, () => api("PUT", `/api/manikins/${current.id}/body`, payload));
}
$("sex").addEventListener("change", () => bodyEdit("sex", { sex: $("sex").value }));
for (const [slider, num, key, field] of [["stature", "stature-num", "stature", "stature_m"], ["mass", "mass-num", "mass", "mass_kg"]]) {
  $(slider).addEventListener("input", () => { $(num).value = $(slider).value; });
  $(slider).addEventListener("change", () => bodyEdit(key, { [field]: Number($(slider).value) }));
  $(num).addEventListener("change", () => bodyEdit(key, { [field]: Number($(num).value) }));
}
$("new").addEventListener("click", () => edit("stature", async () => {
  const s = await api("POST", "/api/manikins", { stature_m: Number($("stature-num").value), mass_kg: Number($("mass-num").value), sex: $("sex").value });
  if (current) api("DELETE", `/api/manikins/${current.id}`).catch(() => {});
  $("save-name").value = "";
  return s;
}));

function buildPanels() {
  for (const p of [5, 50, 95]) {
    const b = Object.assign(document.createElement("button"), { textContent: `P${p}` });
    b.dataset.preset = p;
    b.title = `${p}th percentile stature and mass of the survey, for the selected sex`;
    b.addEventListener("click", () => bodyEdit("preset", { preset: p, sex: $("sex").value }));
    $("presets").appendChild(b);
  }
  for (const name of info.poses) $("pose").appendChild(new Option(name, name));
  $("pose").addEventListener("change", () => edit("pose", () => api("PUT", `/api/manikins/${current.id}/pose`, { pose: $("pose").value })));
  for (const e of info.effectors) $("effector").appendChild(new Option(e, e));
  $("reach").addEventListener("click", () => edit("reach", async () => {
    const s = await api("POST", `/api/manikins/${current.id}/reach`,
      { effector: $("effector").value, target_m: ["tx", "ty", "tz"].map((k) => Number($(k).value)) });
    $("residual").textContent = s.ik.residual_m.toExponential(2);
    return s;
  }));
  for (const j of info.joints) {
    const d = document.createElement("details");
    d.dataset.joint = j.name;
    d.appendChild(Object.assign(document.createElement("summary"), { textContent: j.name }));
    for (const dof of j.dofs) {
      const key = `${j.name}.${dof.name}`;
      const row = document.createElement("div");
      row.className = "row";
      const slider = Object.assign(document.createElement("input"), { type: "range", min: dof.min_deg, max: dof.max_deg, step: 1 });
      const num = Object.assign(document.createElement("input"), { type: "number", step: 1 });
      slider.dataset.key = num.dataset.key = key;
      const err = Object.assign(document.createElement("span"), { className: "err" });
      err.dataset.for = key;
      row.append(Object.assign(document.createElement("label"), { textContent: `${dof.name.replace(/_deg$/, "")} [${dof.min_deg}, ${dof.max_deg}]` }),
        slider, num, Object.assign(document.createElement("span"), { className: "unit", textContent: "deg" }), err);
      slider.addEventListener("input", () => { num.value = slider.value; });
      const send = (v) => edit(key, () => api("PUT", `/api/manikins/${current.id}/pose`, { angles_deg: { [key]: Number(v) } }));
      slider.addEventListener("change", () => send(slider.value));
      num.addEventListener("change", () => send(num.value));
      d.appendChild(row);
    }
    $("joints").appendChild(d);
  }
  for (const e of info.equipment) $("item").appendChild(new Option(`${e.name} (${e.mass_kg} kg)`, e.name));
  for (const seg of info.segments) $("upload-segment").appendChild(new Option(seg, seg));
  $("upload-segment").value = "upper_torso";
  for (const a of info.anchors) $("upload-anchor").appendChild(new Option(a, a));
  $("upload").addEventListener("click", () => edit("upload", async () => {
    const file = $("upload-file").files[0];
    if (!file) throw new Error("choose an STL or OBJ file first");
    const format = file.name.toLowerCase().endsWith(".obj") ? "obj" : "stl";
    const q = new URLSearchParams({ name: $("upload-name").value || file.name.replace(/\.[^.]*$/, "").replace(/[^A-Za-z0-9._-]/g, "_"),
      mass_kg: $("upload-mass").value, mesh_scale: $("upload-scale").value, segment: $("upload-segment").value,
      anchor: $("upload-anchor").value, format });
    return api("POST", `/api/manikins/${current.id}/equipment/upload?${q}`, await file.arrayBuffer());
  }));
  $("add-item").addEventListener("click", () => edit("item", () => api("POST", `/api/manikins/${current.id}/equipment`, { item: $("item").value })));
  $("save").addEventListener("click", () => edit("save", async () => {
    const s = await api("POST", "/api/db/save", { id: current.id, name: $("save-name").value, replace: $("replace").checked });
    await refreshList();
    return s;
  }));
}

async function refreshList() {
  const rows = await api("GET", "/api/db");
  const ul = $("saved");
  ul.innerHTML = "";
  for (const r of rows) {
    const li = document.createElement("li");
    li.dataset.name = r.name;
    li.append(`${r.name}: ${r.sex}, ${r.stature_m.toFixed(3)} m, ${r.mass_kg.toFixed(1)} kg, ${r.pose}, ${r.equipment_items} item(s) `);
    const button = (label, fn) => {
      const b = Object.assign(document.createElement("button"), { textContent: label });
      b.dataset.action = label;
      b.addEventListener("click", fn);
      li.appendChild(b);
    };
    button("load", () => edit("db", async () => {
      const s = await api("POST", "/api/db/load", { name: r.name });
      if (current) api("DELETE", `/api/manikins/${current.id}`).catch(() => {});
      $("save-name").value = r.name;
      return s;
    }));
    button("rename", () => edit("db", async () => {
      await api("POST", "/api/db/rename", { from: r.name, to: $("save-name").value });
      await refreshList();
    }));
    button("delete", () => edit("db", async () => { await api("DELETE", `/api/db/${encodeURIComponent(r.name)}`); await refreshList(); }));
    ul.appendChild(li);
  }
}

// ---- jobs: long work on the server, progress by server-sent events, cancel -----------------------

const jobLog = {};  // id → [{state, fraction, message}] as received (the browser test reads it)
// Show a job (POST /api/jobs/... answer) with its progress bar and cancel button; `onEnd(job)` when it ends.
function watchJob(job, onEnd) {
  const li = document.createElement("li");
  li.dataset.job = job.id;
  const bar = Object.assign(document.createElement("progress"), { max: 1, value: job.fraction });
  const msg = Object.assign(document.createElement("span"), { className: "msg", textContent: job.message });
  const cancel = Object.assign(document.createElement("button"), { textContent: "cancel" });
  cancel.dataset.action = "cancel";
  cancel.addEventListener("click", () => api("POST", `/api/jobs/${job.id}/cancel`, {}).catch((e) => fieldError("jobs", e)));
  li.append(`${job.title} `, bar, " ", msg, " ", cancel);
  $("jobs").prepend(li);
  jobLog[job.id] = [];
  let ended = false;
  const show = (j) => {
    jobLog[job.id].push({ state: j.state, fraction: j.fraction, message: j.message });
    bar.value = j.fraction;
    msg.textContent = j.state === "failed" ? `failed: ${j.error}` : j.message;
    li.dataset.state = j.state;
  };
  // EventSource sends no headers: the token goes in the query, as for downloads
  const es = new EventSource(`/api/jobs/${job.id}/events?token=${token}`);
  es.addEventListener("progress", (ev) => show(JSON.parse(ev.data)));
  es.addEventListener("end", (ev) => {
    if (ended) return;
    ended = true;
    es.close();
    const j = JSON.parse(ev.data);
    show(j);
    cancel.remove();
    if (onEnd) onEnd(j);
  });
}

// The union export as a job (seconds to a minute): the file is fetched when it is done.
$("export").addEventListener("click", (ev) => {
  if ($("export-surface").value !== "union" || !current) return;  // shells: the plain link
  ev.preventDefault();
  fieldError("export", null);
  api("POST", "/api/jobs/export", { id: current.id, format: $("export-format").value, frame: $("export-frame").value, surface: "union" })
    .then((job) => watchJob(job, (j) => {
      if (j.state !== "done") return;
      const a = Object.assign(document.createElement("a"), { href: `/api/jobs/${j.id}/file?token=${token}`, download: j.result.filename });
      document.body.appendChild(a);
      a.click();
      a.remove();
    }))
    .catch((e) => fieldError("export", e));
});

// ---- the Tests panel: aero tests of the working manikin ------------------------------------------

let shownTest = null;
async function refreshTests() {
  const rows = await api("GET", "/api/tests");
  const ul = $("tests");
  ul.innerHTML = "";
  for (const t of rows) {
    const li = document.createElement("li");
    li.dataset.test = t.name;
    li.append(`${t.name}: ${t.manikin}, ${t.done}/${t.runs} runs done${t.failed ? `, ${t.failed} failed` : ""}, ` +
      `α ${Math.min(...t.alpha_deg)}–${Math.max(...t.alpha_deg)}°, ${t.airspeed_m_s} m/s `);
    const button = (label, fn) => {
      const b = Object.assign(document.createElement("button"), { textContent: label });
      b.dataset.action = label;
      b.addEventListener("click", fn);
      li.appendChild(b);
    };
    button("run", () => runTest(t.name));
    button("show", () => showTest(t.name).catch((e) => fieldError("tests", e)));
    button("delete", async () => {
      fieldError("tests", null);
      try {
        await api("DELETE", `/api/tests/${encodeURIComponent(t.name)}`);
        if (shownTest === t.name) { $("test-view").innerHTML = ""; shownTest = null; }
      } catch (e) { fieldError("tests", e); }
      await refreshTests();
    });
    ul.appendChild(li);
  }
}

async function runTest(name) {
  fieldError("tests", null);
  try {
    const job = await api("POST", "/api/jobs/aero-run", { test: name, backend: $("test-backend").value, jobs: Number($("test-jobs").value) });
    watchJob(job, async (j) => {
      await refreshTests().catch(() => {});
      if (j.state === "failed") fieldError("tests", new Error(j.error));
      else if (j.result && j.result.succeeded + j.result.skipped_done > 0) await showTest(name).catch((e) => fieldError("tests", e));
    });
  } catch (e) { fieldError("tests", e); }
}

const betaColours = ["#1f5fbf", "#d0602a", "#2a9d4a", "#8a3ab9", "#b8a000"];
// One coefficient against α (canvas): the runs' means with ±2 standard-error bars (circles, per β)
// and the fitted polynomial at each β (lines). The numbers are the server's (the library's fit).
function plotCoefficient(c) {
  const W = 384, H = 190, L = 52, R = 16, T = 16, B = 30;
  const cv = Object.assign(document.createElement("canvas"), { width: W, height: H });
  cv.dataset.coefficient = c.name;
  const xs = [], ys = [];
  for (const p of c.points) {
    const e = 2 * (p.standard_error || 0);
    xs.push(p.alpha_deg); ys.push(p.mean - e, p.mean + e);
  }
  for (const k of c.curves) { xs.push(...k.alpha_deg); ys.push(...k.value); }
  let [x0, x1] = [Math.min(...xs), Math.max(...xs)], [y0, y1] = [Math.min(...ys), Math.max(...ys)];
  if (x1 - x0 < 1e-9) { x0 -= 1; x1 += 1; }
  const pad = Math.max(0.08 * (y1 - y0), 1e-3);
  y0 -= pad; y1 += pad;
  const px = (a) => L + ((a - x0) / (x1 - x0)) * (W - L - R), py = (v) => T + ((y1 - v) / (y1 - y0)) * (H - T - B);
  const g = cv.getContext("2d");
  g.fillStyle = "#fff"; g.fillRect(0, 0, W, H);
  g.strokeStyle = "#999"; g.lineWidth = 1;
  g.strokeRect(L, T, W - L - R, H - T - B);
  g.fillStyle = "#333"; g.font = "11px sans-serif";
  g.fillText(`${c.name}${c.fit ? `  (fit order ${c.fit.order}, R² ${c.fit.r_squared == null ? "–" : c.fit.r_squared.toFixed(4)})` : ""}`, L, 11);
  for (let k = 0; k <= 4; k++) {
    const a = x0 + ((x1 - x0) * k) / 4, v = y0 + ((y1 - y0) * k) / 4;
    g.fillText(a.toFixed(0), px(a) - 8, H - B + 13);
    g.fillText(v.toPrecision(3), 2, py(v) + 4);
  }
  g.fillText("α, deg", W / 2, H - 3);
  if (y0 < 0 && y1 > 0) { g.strokeStyle = "#ccc"; g.beginPath(); g.moveTo(L, py(0)); g.lineTo(W - R, py(0)); g.stroke(); }
  const betas = [...new Set([...c.points.map((p) => p.beta_deg), ...c.curves.map((k) => k.beta_deg)])].sort((a, b) => a - b);
  const colour = (b) => betaColours[betas.indexOf(b) % betaColours.length];
  g.lineWidth = 2;
  for (const k of c.curves) {
    g.strokeStyle = colour(k.beta_deg);
    g.beginPath();
    k.alpha_deg.forEach((a, i) => (i ? g.lineTo : g.moveTo).call(g, px(a), py(k.value[i])));
    g.stroke();
  }
  g.lineWidth = 1.5;
  for (const p of c.points) {
    const e = 2 * (p.standard_error || 0);
    g.strokeStyle = "#c01818"; g.fillStyle = "#c01818";
    g.beginPath(); g.moveTo(px(p.alpha_deg), py(p.mean - e)); g.lineTo(px(p.alpha_deg), py(p.mean + e)); g.stroke();
    g.beginPath(); g.arc(px(p.alpha_deg), py(p.mean), 4, 0, 2 * Math.PI); g.fill();
  }
  // where each run's mean is drawn, for the browser test's pixel check
  cv.dataset.points = JSON.stringify(c.points.map((p) => [Math.round(px(p.alpha_deg)), Math.round(py(p.mean))]));
  return cv;
}

function table(headers, rows) {
  const t = Object.assign(document.createElement("table"), { className: "numbers" });
  t.innerHTML = `<tr>${headers.map((h) => `<th>${h}</th>`).join("")}</tr>` +
    rows.map((r) => `<tr>${r.map((x) => `<td>${x}</td>`).join("")}</tr>`).join("");
  return t;
}
const num = (x, n = 3) => (x == null || !Number.isFinite(x) ? "–" : Number(x).toPrecision(n));

async function showTest(name) {
  fieldError("tests", null);
  const a = await api("POST", `/api/tests/${encodeURIComponent(name)}/analysis`, { order: Number($("test-order").value) });
  const t = await api("GET", `/api/tests/${encodeURIComponent(name)}`);
  shownTest = name;
  const v = $("test-view");
  v.innerHTML = "";
  v.dataset.test = name;
  const h = (text) => v.appendChild(Object.assign(document.createElement("h3"), { textContent: text }));
  h(`${name}: coefficients (runs ±2 SE, fits)`);
  for (const c of a.coefficients.filter((c) => ["CX", "CZ", "Cm"].includes(c.name))) v.appendChild(plotCoefficient(c));
  h("trim and terminal velocity");
  if (a.trim) {
    v.appendChild(table(["α", "θ", "γ", "V", "dCm/dα"], [[`${num(a.trim.alpha_deg, 4)}°`, `${num(a.trim.theta_deg, 3)}°`,
      `${num(a.trim.gamma_deg, 3)}°`, `${num(a.trim.airspeed_m_s, 4)} m/s`, `${num(a.trim.dCm_dalpha_per_rad)} /rad${a.trim.statically_stable ? " (stable)" : " (unstable)"}`]]));
  }
  if (a.terminal.length) {
    const tv = v.appendChild(table(["altitude", "density", "terminal velocity"], a.terminal.map((x) => [`${x.altitude_m} m`,
      `${num(x.density_kg_m3, 4)} kg/m³`, `${num(x.airspeed_m_s, 4)} m/s${x.trimmed ? "" : " (no trim: smallest |Cm|)"}`])));
    tv.dataset.testid = "terminal";
  }
  if (a.modes.length) {
    h("modes");
    v.appendChild(table(["mode", "λ, 1/s", "ζ", "period", "t½ / t×2"], a.modes.map((m) => [`${m.family} ${m.name}`,
      `${num(m.re_per_s)}${m.im_rad_s ? ` ± ${num(Math.abs(m.im_rad_s))}i` : ""}`, num(m.zeta),
      m.period_s == null ? "–" : `${num(m.period_s)} s`, m.t_half_s != null ? `${num(m.t_half_s)} s` : m.t_double_s != null ? `×2 ${num(m.t_double_s)} s` : "–"])));
  }
  for (const n of a.notes) v.appendChild(Object.assign(document.createElement("div"), { className: "hint", textContent: n }));
  const q = `?token=${token}`;
  if (a.report_files.includes("root_locus.svg")) {
    h("root locus");
    v.appendChild(Object.assign(document.createElement("img"), { src: `/api/tests/${encodeURIComponent(name)}/report/root_locus.svg${q}`, width: 400 }));
  }
  const link = Object.assign(document.createElement("a"), { href: `/api/tests/${encodeURIComponent(name)}/report/report.html${q}`, target: "_blank", textContent: "HTML report" });
  link.dataset.testid = "report-link";
  v.appendChild(Object.assign(document.createElement("div"), { className: "row" })).appendChild(link);
  // one run's flow: pressure in the plane of the inflow through the cg
  const done = t.runs.filter((r) => r.status === "done");
  if (done.length) {
    h("flow of one run: pressure through the cg (x, z)");
    const row = v.appendChild(Object.assign(document.createElement("div"), { className: "row" }));
    const sel = document.createElement("select");
    sel.id = "slice-run";
    for (const r of done) sel.appendChild(new Option(r.label, r.label));
    row.appendChild(sel);
    const err = Object.assign(document.createElement("span"), { className: "err" });
    err.dataset.for = "slice";
    row.appendChild(err);
    const holder = v.appendChild(document.createElement("div"));
    const load = () => api("GET", `/api/tests/${encodeURIComponent(name)}/runs/${encodeURIComponent(sel.value)}/slice`)
      .then((s) => { holder.innerHTML = ""; holder.appendChild(drawSlice(s)); fieldError("slice", null); })
      .catch((e) => fieldError("slice", e));
    const surfHolder = v.appendChild(document.createElement("div"));
    const loadSurface = () => api("GET", `/api/tests/${encodeURIComponent(name)}/runs/${encodeURIComponent(sel.value)}/surface`)
      .then((s) => { surfHolder.innerHTML = ""; surfHolder.appendChild(drawSurface(s)); })
      .catch((e) => fieldError("slice", e));
    sel.addEventListener("change", () => { load(); loadSurface(); });
    await load();
    await loadSurface();
  }
}

// The pressure on the body (the server's sample per triangle) in a 3-D view of its own: the run's
// surface in CFD axes (the stream along +x), seen first from upstream; orbit, pan and zoom as in the
// main view. Blue (low) to red (high), unlit so that the colour is the pressure.
let surfaceRenderer = null;
function drawSurface(s) {
  const W = 380, H = 300, P = s.positions_m, I = s.indices;
  const lo = s.min ?? 0, hi = s.max ?? 1, mid = 0.5 * (lo + hi), half = Math.max(0.5 * (hi - lo), 1e-12);
  const pos = new Float32Array(9 * s.triangles), col = new Float32Array(9 * s.triangles);
  for (let t = 0; t < s.triangles; t++) {
    const p = s.pressure_pa[t];
    let rgb = [0.6, 0.6, 0.6];
    if (p != null) {
      const u = Math.max(-1, Math.min(1, (p - mid) / half));
      rgb = u < 0 ? [1 + u, 1 + u, 1] : [1, 1 - u, 1 - u];
    }
    for (let k = 0; k < 3; k++)
      for (let c = 0; c < 3; c++) {
        pos[9 * t + 3 * k + c] = P[3 * I[3 * t + k] + c];
        col[9 * t + 3 * k + c] = rgb[c];
      }
  }
  const geo = new THREE.BufferGeometry();
  geo.setAttribute("position", new THREE.BufferAttribute(pos, 3));
  geo.setAttribute("color", new THREE.BufferAttribute(col, 3));
  geo.computeBoundingBox();
  const scene3 = new THREE.Scene();
  scene3.add(new THREE.Mesh(geo, new THREE.MeshBasicMaterial({ vertexColors: true, side: THREE.DoubleSide })));
  if (surfaceRenderer) { surfaceRenderer.dispose(); surfaceRenderer.forceContextLoss(); }
  const r = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  surfaceRenderer = r;
  r.setSize(W, H);
  r.setClearColor(0xffffff);
  const centre = geo.boundingBox.getCenter(new THREE.Vector3());
  const size = Math.max(geo.boundingBox.getSize(new THREE.Vector3()).length(), 1e-6);
  const cam = new THREE.PerspectiveCamera(35, W / H, size / 100, size * 50);
  cam.up.set(0, 0, 1);
  cam.position.set(centre.x - 1.3 * size, centre.y, centre.z);  // upstream, looking along +x
  const orbit = new OrbitControls(cam, r.domElement);
  orbit.target.copy(centre);
  orbit.update();
  const render = () => r.render(scene3, cam);
  orbit.addEventListener("change", render);
  render();
  r.domElement.dataset.surface = s.label;
  const wrap = document.createElement("div");
  wrap.append(r.domElement, Object.assign(document.createElement("div"), { className: "caption",
    textContent: `pressure on the body, ${s.label} (3-D, CFD axes, stream along +x; drag to turn): ${num(lo)} (blue) to ${num(hi)} Pa (red); q = ${num(s.dynamic_pressure_pa)} Pa` }));
  return wrap;
}

// A blue–white–red map of the slice's pressure (the server's numbers; min and max of the fluid
// cells), the body's cells in dark grey.
function drawSlice(s) {
  const scale = Math.max(1, Math.floor(400 / s.nx));
  const cv = Object.assign(document.createElement("canvas"), { width: s.nx * scale, height: s.nz * scale });
  cv.dataset.slice = s.label;
  const g = cv.getContext("2d");
  const lo = s.min ?? 0, hi = s.max ?? 1, mid = 0.5 * (lo + hi), half = Math.max(0.5 * (hi - lo), 1e-12);
  for (let k = 0; k < s.nz; k++)
    for (let i = 0; i < s.nx; i++) {
      let rgb;
      if (s.solid[k][i]) rgb = [60, 60, 60];
      else {
        const u = Math.max(-1, Math.min(1, (s.pressure_pa[k][i] - mid) / half));
        rgb = u < 0 ? [255 * (1 + u), 255 * (1 + u), 255] : [255, 255 * (1 - u), 255 * (1 - u)];
      }
      g.fillStyle = `rgb(${rgb.map(Math.round).join(",")})`;
      g.fillRect(i * scale, (s.nz - 1 - k) * scale, scale, scale);  // z up
    }
  const wrap = document.createElement("div");
  wrap.append(cv, Object.assign(document.createElement("div"), { className: "caption",
    textContent: `${s.label}, t = ${num(s.time_s)} s, y = ${num(s.y_m)} m: p from ${num(lo)} (blue) to ${num(hi)} Pa (red); body dark` }));
  return wrap;
}

function buildTestsPanel(backends) {
  for (const b of backends.backends) $("test-backend").appendChild(new Option(b, b));
  $("test-backend").value = backends.default;
  $("test-jobs").value = backends.jobs;
  $("test-create").addEventListener("click", () => edit("test-create", async () => {
    const grid = $("test-grid").value.trim();
    await api("POST", "/api/tests", { id: current.id, name: $("test-name").value, alpha: $("test-alpha").value,
      beta: $("test-beta").value, speed_m_s: Number($("test-speed").value), grid: /^\d+$/.test(grid) ? Number(grid) : grid,
      flow_lengths: Number($("test-lengths").value) });
    await refreshTests();
  }));
}

// ---- undo, redo, keyboard ----------------------------------------------------------------------

const undo = () => current && edit("db", () => api("POST", `/api/manikins/${current.id}/undo`));
const redo = () => current && edit("db", () => api("POST", `/api/manikins/${current.id}/redo`));
$("undo").addEventListener("click", undo);
$("redo").addEventListener("click", redo);
document.addEventListener("keydown", (ev) => {
  if (ev.target.closest("input, select, textarea")) return;  // typing in a field
  const k = ev.key.toLowerCase();
  if ((ev.ctrlKey || ev.metaKey) && k === "z") { ev.preventDefault(); (ev.shiftKey ? redo : undo)(); return; }
  if ((ev.ctrlKey || ev.metaKey) && k === "y") { ev.preventDefault(); redo(); return; }
  if (ev.ctrlKey || ev.metaKey || ev.altKey) return;
  const toggle = (id) => { $(id).checked = !$(id).checked; $(id).dispatchEvent(new Event("change")); };
  if (k === "1") setView("front");
  else if (k === "2") setView("side");
  else if (k === "3") setView("top");
  else if (k === "k") toggle("show-skeleton");
  else if (k === "a") toggle("show-axes");
  else if (k === "j") toggle("show-joint-axes");
  else if (ev.key === "?") $("panel-help").open = !$("panel-help").open;
});

// ---- start --------------------------------------------------------------------------------------

async function start() {
  resize();
  animate();
  try {
    info = await api("GET", "/api/info");
  } catch (e) {
    $("status").textContent = "error: " + e.message;
    return;
  }
  buildPanels();
  await refreshList().catch((e) => fieldError("db", e));
  try {
    buildTestsPanel(await api("GET", "/api/backends"));
    await refreshTests();
  } catch (e) { fieldError("tests", e); }
  // the manikin of this tab before a reload, else the survey's median man
  const id = sessionStorage.getItem("fast-gui-id");
  let s = null;
  if (id) s = await api("GET", `/api/manikins/${id}`).catch(() => null);
  if (!s) s = await api("POST", "/api/manikins", { preset: 50, sex: "male" });
  await setState(s);
  $("status").textContent = "ready";
  document.body.dataset.ready = "1";
}

// For the browser test: the server state and the drawn mesh, read only.
window.fastGui = {
  state: () => current,
  meshHeight: () => (body ? body.geometry.boundingBox.max.z - body.geometry.boundingBox.min.z : 0),
  triangles: () => (meshTags ? meshTags.length : 0),
  jobs: () => jobLog,
  cgMarker: () => cgMarker.position.toArray(),
  // a handle's position on the screen, pixels in the page (for dragging it)
  handleOnScreen: (name) => {
    const p = handles[name].position.clone().project(camera), r = renderer.domElement.getBoundingClientRect();
    return [r.left + ((p.x + 1) / 2) * r.width, r.top + ((1 - p.y) / 2) * r.height];
  },
};
start();

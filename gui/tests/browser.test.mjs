// Browser test of `fast gui`: Debian's chromium (headless, SwiftShader WebGL) driven by playwright-core.
// Starts `fast gui` on a free loopback port with a scratch database, walks the user's journey (create,
// change stature, pose, reach, equip, save, reload, load), checks the numbers on the page against the
// server's API and the `fast manikin` command (the library by another path), and the pixels of the
// drawn body. Exits 0 on success, 1 on a failure, 77 (skipped) without chromium or node_modules.
//   node gui/tests/browser.test.mjs --fast build/bin/fast [--out DIR]

import { spawn, execFileSync } from "node:child_process";
import { existsSync, mkdtempSync, rmSync, writeFileSync, mkdirSync } from "node:fs";
import { tmpdir } from "node:os";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";

const guiDir = resolve(dirname(fileURLToPath(import.meta.url)), "..");
const args = process.argv.slice(2);
const opt = (name, fallback) => (args.includes(name) ? args[args.indexOf(name) + 1] : fallback);
const fast = resolve(opt("--fast", "build/bin/fast"));
const outDir = resolve(opt("--out", join(tmpdir(), "fast-gui-browser-test")));
const chromium = "/usr/bin/chromium";

function skip(why) {
  console.log(`SKIP: ${why}`);
  process.exit(77);
}
if (!existsSync(chromium)) skip(`${chromium} is absent (apt install chromium; scripts/setup.sh does)`);
if (!existsSync(join(guiDir, "node_modules", "playwright-core")) || !existsSync(join(guiDir, "node_modules", "three")))
  skip(`${guiDir}/node_modules is absent (npm ci in gui/; scripts/setup.sh does)`);
if (!existsSync(fast)) {
  console.error(`FAIL: no fast binary at ${fast}`);
  process.exit(1);
}
const { chromium: pw } = await import(join(guiDir, "node_modules", "playwright-core", "index.mjs"));

const work = mkdtempSync(join(tmpdir(), "fast-gui-test-"));
mkdirSync(outDir, { recursive: true });
let server = null, browser = null, failed = false;
const t0 = Date.now();
const log = (...a) => console.log(`browser test [${((Date.now() - t0) / 1000).toFixed(1)} s]:`, ...a);
function check(ok, what) {
  if (!ok) throw new Error(`check failed: ${what}`);
  log("ok:", what);
}
const near = (a, b, tol) => Math.abs(a - b) <= tol;

// `fast manikin` in a database of its own: the library's numbers by another path.
function cliCg(spec, equip) {
  const db = join(work, "cli.db");
  const name = `c${Math.random().toString(36).slice(2, 8)}`;
  const create = ["--db", db, "-q", "manikin", "create", name, "--stature", String(spec.stature_m), "--mass",
    String(spec.mass_kg), "--sex", spec.sex, "--pose", spec.pose, ...equip.flatMap((e) => ["--equip", e])];
  execFileSync(fast, create, { stdio: "ignore", timeout: 30000 });
  return JSON.parse(execFileSync(fast, ["--db", db, "manikin", "show", name, "--json"], { timeout: 30000 })).cg_m;
}

// Start `fast gui --port 0` and read the URL it prints (bounded wait).
function startServer() {
  return new Promise((res, rej) => {
    const child = spawn(fast, ["--db", join(work, "gui.db"), "gui", "--port", "0", "--static-dir", guiDir],
      { stdio: ["ignore", "pipe", "pipe"] });
    server = child;
    let out = "";
    const timer = setTimeout(() => rej(new Error(`fast gui printed no URL in 20 s: ${out}`)), 20000);
    child.stdout.on("data", (d) => {
      out += d;
      const m = out.match(/(http:\/\/127\.0\.0\.1:\d+\/\?token=[0-9a-f]+)/);
      if (m) { clearTimeout(timer); res(m[1]); }
    });
    child.stderr.on("data", (d) => process.stderr.write(d));
    child.on("exit", (code) => { clearTimeout(timer); rej(new Error(`fast gui exited (${code}): ${out}`)); });
  });
}

async function idle(page) {
  await page.waitForFunction(() => document.body.dataset.busy === "0", null, { timeout: 30000 });
}
const state = (page) => page.evaluate(() => window.fastGui.state());

// Fraction of non-background pixels in a box of the canvas (fractions of its size), from the drawing buffer.
function coverage(page, x0, y0, x1, y1) {
  return page.evaluate(([x0, y0, x1, y1]) => {
    const src = document.querySelector("#view canvas");
    const c = Object.assign(document.createElement("canvas"), { width: src.width, height: src.height });
    const g = c.getContext("2d");
    g.drawImage(src, 0, 0);
    const w = Math.round((x1 - x0) * c.width), h = Math.round((y1 - y0) * c.height);
    const d = g.getImageData(Math.round(x0 * c.width), Math.round(y0 * c.height), w, h).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4)
      if (Math.abs(d[i] - 0xee) + Math.abs(d[i + 1] - 0xf1) + Math.abs(d[i + 2] - 0xf5) > 40) n++;
    return n / (w * h);
  }, [x0, y0, x1, y1]);
}
function pixel(page, fx, fy) {
  return page.evaluate(([fx, fy]) => {
    const src = document.querySelector("#view canvas");
    const c = Object.assign(document.createElement("canvas"), { width: src.width, height: src.height });
    const g = c.getContext("2d");
    g.drawImage(src, 0, 0);
    return Array.from(g.getImageData(Math.round(fx * c.width), Math.round(fy * c.height), 1, 1).data);
  }, [fx, fy]);
}

try {
  const url = await startServer();
  log("server", url.replace(/token=.*/, "token=…"), "pid", server.pid);
  browser = await pw.launch({ executablePath: chromium, headless: true, timeout: 30000,
    args: ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader"] });
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  page.setDefaultTimeout(15000);
  const pageErrors = [];
  page.on("pageerror", (e) => pageErrors.push(e.message));
  await page.goto(url, { timeout: 30000 });
  await page.waitForFunction(() => document.body.dataset.ready === "1", null, { timeout: 45000 });
  check(await page.evaluate(() => !!document.createElement("canvas").getContext("webgl2")), "WebGL 2 available");

  // the API refuses a request without the token
  const base = url.replace(/\/\?token=.*/, "");
  check(await page.evaluate(async (b) => (await fetch(b + "/api/info")).status, base) === 401, "no token: 401");

  // create: a new manikin of 1.80 m, 80 kg
  await page.fill("#stature-num", "1.80");
  await page.dispatchEvent("#stature-num", "change");
  await idle(page);
  await page.fill("#mass-num", "80");
  await page.dispatchEvent("#mass-num", "change");
  await idle(page);
  await page.click("#new");
  await idle(page);
  let s = await state(page);
  check(s.spec.stature_m === 1.8 && s.spec.mass_kg === 80, `new manikin 1.80 m, 80 kg: ${JSON.stringify(s.spec).slice(0, 200)}`);
  const h0 = await page.evaluate(() => window.fastGui.meshHeight());
  check(near(h0, s.mesh_bounds_m[1][2] - s.mesh_bounds_m[0][2], 1e-5), `drawn mesh height ${h0.toFixed(4)} m = the server's`);

  // change the stature: the drawn mesh gets shorter by what the server's mesh says
  await page.fill("#stature-num", "1.60");
  await page.dispatchEvent("#stature-num", "change");
  await idle(page);
  s = await state(page);
  const h1 = await page.evaluate(() => window.fastGui.meshHeight());
  check(s.spec.stature_m === 1.6, "stature 1.60 m sent");
  check(near(h1, s.mesh_bounds_m[1][2] - s.mesh_bounds_m[0][2], 1e-5) && h1 < h0 - 0.15,
    `mesh height ${h0.toFixed(4)} → ${h1.toFixed(4)} m`);

  // a named pose
  await page.selectOption("#pose", "box");
  await idle(page);
  s = await state(page);
  check(s.spec.pose === "box" && Object.keys(s.angles_deg).length > 0, "pose box");

  // an angle beyond its limit: the server's message next to the field, the angle unchanged
  const elbow = '#joints input[type=number][data-key="elbow_r.flexion_deg"]';
  const before = s.angles_deg["elbow_r.flexion_deg"] ?? 0;
  await page.click('#joints details[data-joint="elbow_r"] > summary');
  await page.fill(elbow, "170");
  await page.dispatchEvent(elbow, "change");
  await idle(page);
  const msg = await page.textContent('.err[data-for="elbow_r.flexion_deg"]');
  check(msg.includes("elbow_r") && msg.includes("150"), `limit message shown: "${msg}"`);
  check((await state(page)).angles_deg["elbow_r.flexion_deg"] === before && (await page.inputValue(elbow)) === String(before),
    "angle unchanged after the refusal");

  // IK: reach a point the solver can reach (the nearest point to a far target), residual shown
  const far = await page.evaluate(async ([b, id, t]) => (await (await fetch(`${b}/api/manikins/${id}/reach`, {
    method: "POST", headers: { "X-Fast-Token": t, "Content-Type": "application/json" },
    body: JSON.stringify({ effector: "hand_r", target_m: [0.6, -0.5, 1.2], clamp: true }) })).json()),
    [base, s.id, new URL(url).searchParams.get("token")]);
  const target = far.ik.reached_m;
  await page.selectOption("#pose", "standing");  // the arm away from the target again (the call above moved it)
  await idle(page);
  await page.selectOption("#effector", "hand_r");
  await page.fill("#tx", String(target[0]));
  await page.fill("#ty", String(target[1]));
  await page.fill("#tz", String(target[2]));
  await page.click("#reach");
  await idle(page);
  const residual = Number(await page.textContent("#residual"));
  s = await state(page);
  check(residual < 1e-3 && near(residual, s.ik.residual_m, 1e-5 + 0.01 * residual), `IK residual shown: ${residual} m`);
  check(s.ik.iterations > 0 && Object.entries(s.angles_deg).some(([k, v]) => k.startsWith("shoulder_r") && v !== 0), `the arm moved (${s.ik.iterations} iterations)`);

  // equipment: the cg display moves to where `fast manikin` puts it
  await page.selectOption("#pose", "box");  // back to a named pose (the CLI builds the same)
  await idle(page);
  s = await state(page);
  const cgNoEquip = cliCg(s.spec, []);
  const shown0 = (await page.textContent("#m-cg")).split(",").map(Number);
  check(shown0.every((x, i) => near(x, cgNoEquip[i], 6e-5)), `cg shown ${shown0} = fast manikin's ${cgNoEquip.map((x) => x.toFixed(4))}`);
  await page.selectOption("#item", "container");
  await page.click("#add-item");
  await idle(page);
  s = await state(page);
  const cgEquip = cliCg(s.spec, ["container"]);
  const shown1 = (await page.textContent("#m-cg")).split(",").map(Number);
  check(shown1.every((x, i) => near(x, cgEquip[i], 6e-5)), `cg with container ${shown1} = fast manikin's`);
  const moved = shown1.map((x, i) => x - shown0[i]), libMoved = cgEquip.map((x, i) => x - cgNoEquip[i]);
  check(moved.every((x, i) => near(x, libMoved[i], 1.2e-4)) && Math.hypot(...libMoved) > 0.005,
    `cg moved by (${moved.map((x) => x.toFixed(4))}) m, the library: (${libMoved.map((x) => x.toFixed(4))}) m`);
  const marker = await page.evaluate(() => window.fastGui.cgMarker());
  check(marker.every((x, i) => near(x, s.mass.cg_m[i], 1e-9)), "cg marker at the cg");
  check((await page.textContent("#attached")).includes("container"), "container listed");
  // move the container 5 cm on the body: the cg shown follows the server's, then undo puts it back
  const offsetX = '#attached li[data-item="container"] input[data-place="offset_m.0"]';
  await page.fill(offsetX, String(s.spec.equipment[0].offset_m[0] - 0.05));
  await page.dispatchEvent(offsetX, "change");
  await idle(page);
  const placed = await state(page);
  const shownPlaced = (await page.textContent("#m-cg")).split(",").map(Number);
  check(near(placed.spec.equipment[0].offset_m[0], s.spec.equipment[0].offset_m[0] - 0.05, 1e-12) &&
    shownPlaced.every((x, i) => near(x, placed.mass.cg_m[i], 6e-5)) && Math.abs(placed.mass.cg_m[0] - s.mass.cg_m[0]) > 1e-3,
    `container moved: cg x ${s.mass.cg_m[0].toFixed(4)} → ${placed.mass.cg_m[0].toFixed(4)} m`);
  await page.click("#undo");
  await idle(page);
  check((await state(page)).mass.cg_m.every((x, i) => near(x, cgEquip[i], 1e-9)), "undo: container back in place");

  // the picture: front view, body in the centre of the canvas, background in the corners
  await page.click('[data-view="front"]');
  await page.waitForTimeout(300);
  const centre = await coverage(page, 0.45, 0.3, 0.55, 0.7), corner = await coverage(page, 0, 0, 0.08, 0.08);
  check(centre > 0.5 && corner < 0.05, `body drawn in the centre (${(100 * centre).toFixed(0)} % of it), corners empty`);
  await page.screenshot({ path: join(outDir, "gui_front.png") });
  // the skeleton on demand: drawn lines change pixels where the body was
  const bodyOnly = await coverage(page, 0.2, 0.05, 0.8, 0.95);
  await page.check("#show-skeleton");
  await page.check("#show-axes");
  await page.check("#show-joint-axes");
  await page.waitForTimeout(300);
  await page.screenshot({ path: join(outDir, "gui_skeleton.png") });
  const darkAfter = await page.evaluate(() => {
    const src = document.querySelector("#view canvas");
    const c = Object.assign(document.createElement("canvas"), { width: src.width, height: src.height });
    const g = c.getContext("2d");
    g.drawImage(src, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i] < 50 && d[i + 1] < 50 && d[i + 2] < 50) n++;
    return n;
  });
  check(darkAfter > 200 && bodyOnly > 0.1, `skeleton drawn (${darkAfter} dark pixels)`);
  await page.uncheck("#show-skeleton");
  await page.uncheck("#show-axes");
  await page.uncheck("#show-joint-axes");
  await page.waitForTimeout(200);
  // hover: the segment under the pointer is named and drawn in the highlight colour
  const box = await page.locator("#view canvas").boundingBox();
  const px0 = await pixel(page, 0.5, 0.45);
  await page.mouse.move(box.x + 0.5 * box.width, box.y + 0.45 * box.height);
  await page.waitForTimeout(300);
  const hoverName = await page.textContent("#hover");
  const px1 = await pixel(page, 0.5, 0.45);
  check(hoverName.length > 0, `hover names the segment: ${hoverName}`);
  check(Math.abs(px1[0] - px0[0]) + Math.abs(px1[1] - px0[1]) + Math.abs(px1[2] - px0[2]) > 60,
    `the hovered segment changes colour (${px0.slice(0, 3)} → ${px1.slice(0, 3)})`);
  await page.screenshot({ path: join(outDir, "gui_hover.png") });

  // a malformed mesh upload: the server's message next to the upload button, nothing attached
  writeFileSync(join(work, "broken.stl"), "solid broken\nfacet normal 0 0 1\n");
  await page.setInputFiles("#upload-file", join(work, "broken.stl"));
  await page.fill("#upload-mass", "2");
  await page.click("#upload");
  await idle(page);
  const upErr = await page.textContent('.err[data-for="upload"]');
  check(upErr.length > 0 && (await state(page)).equipment.join() === "container", `malformed upload refused: "${upErr}"`);

  // undo and redo by the keyboard: the container off and on again
  await page.locator("#view canvas").click({ position: { x: 5, y: 5 } });  // focus off the fields
  await page.keyboard.press("Control+z");
  await idle(page);
  check((await state(page)).equipment.length === 0 && !(await page.textContent("#attached")).includes("container"), "Ctrl+Z: container removed");
  await page.keyboard.press("Control+y");
  await idle(page);
  s = await state(page);
  check(s.equipment.join() === "container" && s.mass.cg_m.every((x, i) => near(x, cgEquip[i], 1e-9)), "Ctrl+Y: container back, cg as before");

  // save, reload the page, load it back
  await page.fill("#save-name", "jumper");
  await page.click("#save");
  await idle(page);
  check(await page.isVisible('#saved li[data-name="jumper"]'), "saved: listed");
  const tReload = Date.now();
  await page.reload({ timeout: 45000 });  // a navigation, like goto: the page and three.js again (slow under load)
  log(`reloaded in ${((Date.now() - tReload) / 1000).toFixed(1)} s`);
  await page.waitForFunction(() => document.body.dataset.ready === "1", null, { timeout: 45000 });
  await page.click('#saved li[data-name="jumper"] button[data-action="load"]');
  await idle(page);
  const loaded = await state(page);
  check(loaded.name === "jumper" && loaded.equipment.join() === "container" && loaded.spec.pose === "box", "loaded after reload");
  check(loaded.mass.cg_m.every((x, i) => near(x, cgEquip[i], 1e-9)), "loaded cg = fast manikin's");
  await page.click('[data-view="front"]');
  await page.waitForTimeout(300);
  await page.evaluate(() => { document.getElementById("panels").scrollTop = 0; });
  await page.screenshot({ path: join(outDir, "gui_loaded.png") });

  // drag the left hand's handle in the front view: the server's IK moves the arm, residual shown
  const hand0 = loaded.effectors_m.hand_l;
  const [hx, hy] = await page.evaluate(() => window.fastGui.handleOnScreen("hand_l"));
  await page.mouse.move(hx, hy);
  await page.mouse.down();
  for (let k = 1; k <= 5; k++) await page.mouse.move(hx + 8 * k, hy - 12 * k);
  await page.mouse.up();
  await idle(page);
  const dragged = await state(page);
  const hand1 = dragged.effectors_m.hand_l;
  const shownResidual = Number(await page.textContent("#residual"));
  check(dragged.ik && dragged.ik.effector === "hand_l" && Math.hypot(...hand1.map((x, i) => x - hand0[i])) > 0.02,
    `dragging the hand handle moved the hand by ${Math.hypot(...hand1.map((x, i) => x - hand0[i])).toFixed(3)} m`);
  check(near(shownResidual, dragged.ik.residual_m, 1e-6 + 0.01 * dragged.ik.residual_m), `residual shown ${shownResidual} m`);

  // the Tests panel: a tiny aero test of the loaded manikin (6 cells per body length, two runs of
  // 2 body lengths of flow), run by the real fast-flow with the local back end, its progress watched
  // (server-sent events), then its plots drawn
  check(existsSync(join(dirname(fast), "fast-flow")), "fast-flow built beside fast");
  const backends = await page.$$eval("#test-backend option", (o) => o.map((x) => x.value));
  check(backends.join() === "local", `run on: ${backends.join()} (no cluster back end without fast.toml [run])`);
  const fillTest = async (name, alpha) => {
    await page.fill("#test-name", name);
    await page.fill("#test-alpha", alpha);
    await page.fill("#test-beta", "0");
    await page.fill("#test-speed", "50");
    await page.fill("#test-grid", "6");
    await page.fill("#test-lengths", "2");
    await page.click("#test-create");
    await idle(page);
  };
  await fillTest("bad", "80:100:0");
  const badMsg = await page.textContent('.err[data-for="test-create"]');
  check(/alpha/i.test(badMsg) && !(await page.$('#tests li[data-test="bad"]')), `a zero-step α range refused: "${badMsg}"`);
  await fillTest("tiny", "80,100");
  check(await page.isVisible('#tests li[data-test="tiny"]'), "test tiny created and listed");
  check((await page.textContent('.err[data-for="test-create"]')) === "", "the error is cleared");
  const tRun = Date.now();
  await page.click('#tests li[data-test="tiny"] button[data-action="run"]');
  await page.waitForSelector('#jobs li[data-state="done"]', { timeout: 60000 });
  const runS = (Date.now() - tRun) / 1000;
  const jobLog = await page.evaluate(() => {
    const j = window.fastGui.jobs();
    return Object.values(j)[Object.keys(j).length - 1];
  });
  const fr = jobLog.map((e) => e.fraction);
  check(jobLog.length >= 2 && jobLog.at(-1).state === "done" && fr.at(-1) === 1, `run job: ${jobLog.length} events, ended done in ${runS.toFixed(1)} s`);
  check(fr.every((f, i) => i === 0 || f >= fr[i - 1]) && fr.some((f) => f < 1), `progress monotone: ${fr.map((f) => f.toFixed(2)).join(" ")}`);
  // the runs as `fast aero test show --json` reads them from the database (the library by another path)
  const shown = JSON.parse(execFileSync(fast, ["--db", join(work, "gui.db"), "aero", "test", "show", "tiny", "--json"], { timeout: 30000 }));
  check(shown.runs.length === 2 && shown.runs.every((r) => r.status === "done"), "fast aero test show: both runs done");
  await page.waitForSelector('#test-view canvas[data-coefficient="Cm"]', { timeout: 30000 });
  await page.waitForSelector("#test-view canvas[data-slice]", { timeout: 30000 });
  await idle(page);
  // pixels: each run's mean is drawn (red) where the plot puts it, the fitted line (blue) is drawn,
  // the corners are background
  for (const c of ["CX", "CZ", "Cm"]) {
    const px = await page.evaluate((c) => {
      const cv = document.querySelector(`#test-view canvas[data-coefficient="${c}"]`);
      const d = cv.getContext("2d").getImageData(0, 0, cv.width, cv.height).data;
      const at = (x, y) => Array.from(d.slice(4 * (y * cv.width + x), 4 * (y * cv.width + x) + 3));
      let blue = 0;
      for (let i = 0; i < d.length; i += 4) if (Math.abs(d[i] - 0x1f) < 40 && Math.abs(d[i + 1] - 0x5f) < 40 && d[i + 2] > 150) blue++;
      return { points: JSON.parse(cv.dataset.points).map(([x, y]) => at(x, y)), blue, corner: at(cv.width - 2, cv.height - 2) };
    }, c);
    const red = (p) => p[0] > 150 && p[1] < 80 && p[2] < 80;
    check(px.points.length === 2 && px.points.every(red), `${c}: both runs drawn at their means (${JSON.stringify(px.points)})`);
    check(px.blue > 100, `${c}: the fit drawn (${px.blue} px)`);
    check(px.corner.every((x) => x === 255), `${c}: background in the corner`);
  }
  // the CX plot's points are the runs of `fast aero test show` (same α)
  const plotted = shown.runs.map((r) => r.alpha_deg).sort((a, b) => a - b).join();
  check(plotted === "80,100", `the runs at α ${plotted}`);
  const terminalText = await page.textContent('[data-testid="terminal"]').catch(() => "");
  log("terminal velocity:", terminalText.replace(/\s+/g, " "));
  // the report through its token-protected link
  const href = await page.getAttribute('[data-testid="report-link"]', "href");
  const report = await page.evaluate(async (h) => { const r = await fetch(h); return [r.status, r.headers.get("content-type"), (await r.text()).length]; }, href);
  check(report[0] === 200 && report[1].startsWith("text/html") && report[2] > 1000, `HTML report served (${report[2]} bytes)`);
  const noToken = await page.evaluate(async (h) => (await fetch(h.replace(/\?token=.*/, ""))).status, href);
  check(noToken === 401, "the report without the token: 401");
  // the flow slice: the pressure field drawn in several colours, the body dark
  const slice = await page.evaluate(() => {
    const cv = document.querySelector("#test-view canvas[data-slice]");
    const d = cv.getContext("2d").getImageData(0, 0, cv.width, cv.height).data;
    const colours = new Set();
    let dark = 0;
    for (let i = 0; i < d.length; i += 4) {
      colours.add(`${d[i]},${d[i + 1]},${d[i + 2]}`);
      if (d[i] === 60 && d[i + 1] === 60 && d[i + 2] === 60) dark++;
    }
    return { colours: colours.size, dark };
  });
  check(slice.colours > 10 && slice.dark > 0, `flow slice drawn: ${slice.colours} colours, ${slice.dark} body pixels`);
  // the pressure on the body: drawn, and the server's numbers are physical — the triangles facing the
  // flow (normal against +x, CFD axes) carry a higher mean pressure than those facing downstream
  await page.waitForSelector("#test-view canvas[data-surface]", { timeout: 30000 });
  const surface = await page.evaluate(async () => {
    const label = document.getElementById("slice-run").value, test = document.getElementById("test-view").dataset.test;
    const token = new URLSearchParams(location.search).get("token");
    const s = await (await fetch(`/api/tests/${test}/runs/${encodeURIComponent(label)}/surface?token=${token}`)).json();
    const P = s.positions_m, I = s.indices;
    let up = 0, nUp = 0, down = 0, nDown = 0;
    for (let t = 0; t < s.triangles; t++) {
      const p = s.pressure_pa[t];
      if (p == null) continue;
      const a = I.slice(3 * t, 3 * t + 3).map((v) => P.slice(3 * v, 3 * v + 3));
      const u = a[1].map((x, i) => x - a[0][i]), w = a[2].map((x, i) => x - a[0][i]);
      const nx = u[1] * w[2] - u[2] * w[1];
      if (nx < 0) { up += p; nUp++; } else { down += p; nDown++; }
    }
    // the 3-D view (WebGL, drawing buffer kept): copied to a 2-D canvas to read its pixels
    const cv = document.querySelector("#test-view canvas[data-surface]");
    const copy = Object.assign(document.createElement("canvas"), { width: cv.width, height: cv.height });
    const g = copy.getContext("2d");
    g.drawImage(cv, 0, 0);
    const d = g.getImageData(0, 0, copy.width, copy.height).data;
    let drawn = 0, red = 0, blue = 0;
    for (let i = 0; i < d.length; i += 4) {
      if (d[i] !== 255 || d[i + 1] !== 255 || d[i + 2] !== 255) drawn++;
      if (d[i] > d[i + 2] + 60) red++;
      if (d[i + 2] > d[i] + 60) blue++;
    }
    return { up: up / nUp, down: down / nDown, drawn: drawn / (copy.width * copy.height), red, blue,
      sampled: s.triangles - s.unsampled, triangles: s.triangles };
  });
  check(surface.sampled > 0.9 * surface.triangles && surface.drawn > 0.05 && surface.red > 0 && surface.blue > 0,
    `surface pressure drawn in 3-D (${(100 * surface.drawn).toFixed(0)} % of the view, ${surface.red} red and ${surface.blue} blue pixels, ${surface.sampled}/${surface.triangles} triangles sampled)`);
  check(surface.up > surface.down, `windward mean pressure ${surface.up.toFixed(0)} Pa > leeward ${surface.down.toFixed(0)} Pa`);
  await page.evaluate(() => document.querySelector("#test-view canvas[data-slice]").scrollIntoView());
  await page.screenshot({ path: join(outDir, "gui_flow.png") });
  // the union export runs as a job: its steps are shown, cancel stops it
  await page.selectOption("#export-surface", "union");
  await page.click("#export");
  await page.waitForFunction(() => [...document.querySelectorAll("#jobs li .msg")].some((m) => /union step/.test(m.textContent)), null, { timeout: 30000 });
  await page.click('#jobs li:first-child button[data-action="cancel"]');
  const tCancel = Date.now();
  await page.waitForSelector('#jobs li:first-child[data-state="cancelled"]', { timeout: 30000 });
  check(true, `union export: steps shown, cancelled ${((Date.now() - tCancel) / 1000).toFixed(1)} s after the click`);
  await page.selectOption("#export-surface", "shells");
  await page.evaluate(() => document.getElementById("panel-tests").scrollIntoView());
  await page.screenshot({ path: join(outDir, "gui_tests.png") });

  check(pageErrors.length === 0, `no page errors ${pageErrors.join("; ")}`);
  log("screenshots in", outDir);
} catch (e) {
  failed = true;
  console.error("FAIL:", e.message);
} finally {
  if (browser) await browser.close().catch(() => {});
  if (server && server.exitCode === null) {
    server.removeAllListeners("exit");
    process.kill(server.pid, "SIGTERM");
  }
  rmSync(work, { recursive: true, force: true });
}
process.exit(failed ? 1 : 0);

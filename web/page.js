// The browser page: the desktop sandbox's controls (the seed's arrow keys,
// Space, click-and-drag and +/-, and the tools, views and panel) on a World and
// a View from ooze.js (src/web/bindings.cpp). The world steps in real time on
// the page's animation frames, within a budget that keeps the page responsive.
'use strict';

const GRAVITY = 9.81;          // m/s², what the arrow keys set (app/tools.hpp)
const STEP_BUDGET_MS = 14;     // stepping per animation frame, at most
const BRUSH_MIN = 0.02, BRUSH_MAX = 0.5;
const $ = (id) => document.getElementById(id);

const page = {
  ooze: null, world: null, view: null,
  scene: 'dam_break', overrides: [],
  paused: false, tool: 'emit', material: 0, brush: 0.06,
  mouse: {x: 0, y: 0, inside: false},   // device pixels from the canvas's top-left
  left: false, right: false, grabbing: false, eraseKey: false,
  lastDrag: null, emitted: 0,
  gravityBeforeOff: [0, -GRAVITY],
  lastAction: '', screenshots: 0,
  clock: {last: 0, windowStart: 0, frames: 0, simStart: 0, fps: 0, realtime: 1},
};

function worldAt(px, py) {
  return [page.view.worldX(px, py), page.view.worldY(px, py)];
}

function say(text, ok) {
  const box = $('message');
  box.textContent = text;
  box.classList.toggle('ok', !!ok);
}

// ---- scenes ------------------------------------------------------------

// ?scene=NAME&KEY=VALUE...: a built-in scene and `ooze run --set` overrides.
function readUrl() {
  const params = new URLSearchParams(location.search);
  page.scene = params.get('scene') || 'dam_break';
  page.overrides = [];
  for (const [key, value] of params) if (key !== 'scene') page.overrides.push(`${key}=${value}`);
}

function writeUrl() {
  const params = new URLSearchParams();
  params.set('scene', page.scene);
  for (const o of page.overrides) {
    const eq = o.indexOf('=');
    params.append(o.slice(0, eq), o.slice(eq + 1));
  }
  history.replaceState(null, '', `?${params}`);
}

function afterLoad(what) {
  page.material = page.world.firstUsedMaterial();
  const g = [page.world.gravityX(), page.world.gravityY()];
  page.gravityBeforeOff = Math.hypot(g[0], g[1]) > 0 ? g : [0, -GRAVITY];
  fillMaterials();
  page.lastAction = what;
  resetClock();
}

function loadBuiltin(name, overrides) {
  const problems = page.world.loadBuiltin(name, overrides.join('\n'));
  if (problems) {
    say(problems);
    return false;
  }
  page.scene = name;
  page.overrides = overrides;
  $('scene').value = name;
  writeUrl();
  say(overrides.length ? `loaded ${name} with ${overrides.join(', ')}` : `loaded ${name}`, true);
  afterLoad(`load ${name}`);
  return true;
}

function loadFile(file) {
  const reader = new FileReader();
  reader.onload = () => {
    // The same messages as `ooze check FILE`: file:line:column: key: problem.
    const problems = page.world.loadText(String(reader.result), file.name, '');
    if (problems) {
      say(problems);
      page.lastAction = 'load refused';
      return;
    }
    say(`loaded ${file.name}`, true);
    history.replaceState(null, '', location.pathname);
    afterLoad(`load ${file.name}`);
  };
  reader.readAsText(file);
}

function fillScenes() {
  const select = $('scene');
  for (const name of page.ooze.builtinSceneNames().split('\n').filter(Boolean)) {
    const option = document.createElement('option');
    option.value = option.textContent = name;
    select.append(option);
  }
  select.onchange = () => loadBuiltin(select.value, []);
  $('scene-file').onchange = (e) => e.target.files[0] && loadFile(e.target.files[0]);
  const stage = $('stage');
  stage.addEventListener('dragover', (e) => {
    e.preventDefault();
    stage.classList.add('dragging');
  });
  stage.addEventListener('dragleave', () => stage.classList.remove('dragging'));
  stage.addEventListener('drop', (e) => {
    e.preventDefault();
    stage.classList.remove('dragging');
    if (e.dataTransfer.files[0]) loadFile(e.dataTransfer.files[0]);
  });
}

// ---- materials and their parameters --------------------------------------

function fillMaterials() {
  const select = $('material');
  select.replaceChildren();
  for (let i = 0; i < page.world.materialCount(); ++i) {
    const option = document.createElement('option');
    option.value = i;
    option.textContent = page.world.materialName(i);
    select.append(option);
  }
  select.value = page.material;
  select.onchange = () => chooseMaterial(Number(select.value));
  fillParameters();
}

function chooseMaterial(index) {
  const n = page.world.materialCount();
  page.material = ((index % n) + n) % n;
  $('material').value = page.material;
  page.lastAction = `material ${page.world.materialName(page.material)}`;
  fillParameters();
}

// The desktop panel's sliders (include/ooze/material_parameters.hpp), live.
function fillParameters() {
  const table = JSON.parse(page.world.materialParametersJson(page.material));
  $('parameters-of').textContent = `(${table.name})`;
  const box = $('parameters');
  box.replaceChildren();
  for (const p of table.parameters) {
    const row = document.createElement('label');
    row.className = 'parameter';
    row.title = p.help;
    const name = document.createElement('span');
    name.textContent = p.unit ? `${p.label} (${p.unit})` : p.label;
    const slider = document.createElement('input');
    slider.type = 'range';
    slider.step = 'any';
    // A logarithmic slider spans five decades below its top; when the range
    // starts at 0, its lowest position is 0.
    const floor = Math.max(p.min, p.max * 1e-5);
    const toSlider = (v) => (p.logarithmic ? Math.log10(Math.max(v, floor)) : v);
    const fromSlider = (s) =>
      (!p.logarithmic ? s : s <= Math.log10(floor) && p.min === 0 ? 0 : Math.pow(10, s));
    slider.min = toSlider(p.min);
    slider.max = toSlider(p.max);
    slider.value = toSlider(p.value);
    const value = document.createElement('output');
    value.textContent = Number(p.value.toPrecision(3));
    slider.oninput = () => {
      const v = fromSlider(Number(slider.value));
      const problem = page.world.setMaterialParameter(page.material, p.key, v);
      if (problem) say(problem);
      value.textContent = Number(v.toPrecision(3));
    };
    row.append(name, slider, value);
    box.append(row);
  }
}

// ---- gravity, tools and input ---------------------------------------------

function setGravity(gx, gy, what) {
  page.world.setGravity(gx, gy);
  page.lastAction = what;
}

function toggleZeroGravity() {
  const g = [page.world.gravityX(), page.world.gravityY()];
  if (Math.hypot(g[0], g[1]) > 0) {
    page.gravityBeforeOff = g;
    setGravity(0, 0, 'gravity off');
  } else {
    setGravity(page.gravityBeforeOff[0], page.gravityBeforeOff[1], 'gravity on');
  }
}

function dropBody(circle, x, y) {
  const size = Number($('body-size').value), density = Number($('body-density').value);
  const problem = page.world.dropBody(circle, x, y, size, density);
  if (problem) say(problem);
  page.lastAction = problem ? `${circle ? 'circle' : 'box'} refused` : `body ${circle ? 'circle' : 'box'}`;
}

function setBrush(radius) {
  page.brush = Math.min(BRUSH_MAX, Math.max(BRUSH_MIN, radius));
  $('brush').value = page.brush;
  $('brush-value').textContent = `${page.brush.toFixed(3)} m`;
}

function togglePause() {
  page.paused = !page.paused;
  $('pause').textContent = page.paused ? 'Resume' : 'Pause';
  page.lastAction = page.paused ? 'pause' : 'resume';
  resetClock();
}

function stepOnce() {
  if (!page.paused) togglePause();
  page.world.step(1);
  page.lastAction = 'step';
}

function reset() {
  page.world.reset();
  page.lastAction = 'reset';
  resetClock();
}

function screenshot() {
  page.view.draw(page.world, canvas().width, canvas().height, ...viewFlags());
  canvas().toBlob((blob) => {
    const a = document.createElement('a');
    a.href = URL.createObjectURL(blob);
    a.download = `ooze_${String(++page.screenshots).padStart(4, '0')}.png`;
    a.click();
    URL.revokeObjectURL(a.href);
    page.lastAction = `screenshot ${a.download}`;
  }, 'image/png');
}

const KEYS = {
  ArrowUp: () => setGravity(0, GRAVITY, 'gravity up'),
  ArrowDown: () => setGravity(0, -GRAVITY, 'gravity down'),
  ArrowLeft: () => setGravity(-GRAVITY, 0, 'gravity left'),
  ArrowRight: () => setGravity(GRAVITY, 0, 'gravity right'),
  ' ': toggleZeroGravity,
  '+': () => chooseMaterial(page.material + 1),
  '=': () => chooseMaterial(page.material + 1),
  '-': () => chooseMaterial(page.material - 1),
  p: togglePause,
  n: stepOnce,
  r: reset,
  b: () => dropBody(false, ...worldAt(page.mouse.x, page.mouse.y)),
  c: () => dropBody(true, ...worldAt(page.mouse.x, page.mouse.y)),
  e: () => { page.eraseKey = true; },
  d: () => toggleView('view-density'),
  v: () => toggleView('view-velocity'),
  o: () => toggleView('view-particles'),
  s: () => toggleView('view-springs'),
  g: () => toggleView('view-grid'),
  F12: screenshot,
  Tab: () => { $('panel').hidden = !$('panel').hidden; },
};
// 1-9: the built-in scenes in the picker's order, as on the desktop.
for (let k = 1; k <= 9; ++k)
  KEYS[String(k)] = () => {
    const names = [...$('scene').options].map((o) => o.value);
    if (k <= names.length) loadBuiltin(names[k - 1], []);
  };

function toggleView(id) {
  $(id).checked = !$(id).checked;
  page.lastAction = `view ${id.slice(5)} ${$(id).checked ? 'on' : 'off'}`;
}

function onKeyDown(e) {
  if (e.target.tagName === 'INPUT' || e.target.tagName === 'SELECT') return;
  const action = KEYS[e.key.length === 1 ? e.key.toLowerCase() : e.key] || KEYS[e.key];
  if (!action) return;
  e.preventDefault();
  if (!e.repeat || e.key === 'e') action();
}

function pixelOf(e) {
  const dpr = window.devicePixelRatio || 1;
  return [e.offsetX * dpr, e.offsetY * dpr];
}

function onMouseDown(e) {
  canvas().focus();
  [page.mouse.x, page.mouse.y] = pixelOf(e);
  const at = worldAt(page.mouse.x, page.mouse.y);
  page.lastDrag = at;
  const grab = e.button === 2 || (e.button === 0 && page.tool === 'grab');
  if (e.button === 0 && (page.tool === 'box' || page.tool === 'circle')) {
    dropBody(page.tool === 'circle', ...at);
  } else if (grab) {
    page.right = true;
    // Grab the body under the cursor (a mouse joint), else push the fluid.
    page.grabbing = page.world.grab(...at);
    page.lastAction = page.grabbing ? 'grab' : 'push';
  } else if (e.button === 0) {
    page.left = true;
    page.emitted = 0;
  }
  e.preventDefault();
}

function onMouseUp(e) {
  if (e.button === 0 && page.left) {
    page.left = false;
    if (page.tool === 'emit') page.lastAction = `emit ${page.emitted} particles`;
  }
  if (page.right && (e.button === 2 || (e.button === 0 && page.tool === 'grab'))) {
    page.right = false;
    page.lastAction = page.grabbing ? 'release' : 'push end';
    page.grabbing = false;
    page.world.release();
  }
}

// Held buttons act every frame: emitting, erasing, pushing, dragging a body.
function applyInput(seconds) {
  if (!page.mouse.inside && !page.left && !page.right) return;
  const at = worldAt(page.mouse.x, page.mouse.y);
  const from = page.lastDrag || at;
  page.lastDrag = at;
  if (page.left && page.tool === 'emit')
    page.emitted += page.world.emitDragged(page.material, from[0], from[1], at[0], at[1], seconds, page.brush);
  if ((page.left && page.tool === 'erase') || page.eraseKey) page.world.erase(at[0], at[1], page.brush);
  if ((page.left && page.tool === 'push') || (page.right && !page.grabbing)) page.world.push(at[0], at[1], page.brush);
  if (page.grabbing) page.world.dragGrab(at[0], at[1]);
}

function wireInput() {
  const c = canvas();
  c.addEventListener('mousedown', onMouseDown);
  window.addEventListener('mouseup', onMouseUp);
  c.addEventListener('mousemove', (e) => {
    [page.mouse.x, page.mouse.y] = pixelOf(e);
    page.mouse.inside = true;
  });
  c.addEventListener('mouseleave', () => { page.mouse.inside = false; });
  c.addEventListener('contextmenu', (e) => e.preventDefault());
  c.addEventListener('wheel', (e) => {
    e.preventDefault();
    setBrush(page.brush * (e.deltaY < 0 ? 1.15 : 1 / 1.15));
    page.lastAction = `brush ${page.brush.toFixed(3)} m`;
  }, {passive: false});
  window.addEventListener('keydown', onKeyDown);
  window.addEventListener('keyup', (e) => { if (e.key === 'e') page.eraseKey = false; });
  for (const radio of document.querySelectorAll('input[name=tool]'))
    radio.onchange = () => { page.tool = radio.value; page.lastAction = `tool ${page.tool}`; };
  $('brush').oninput = () => setBrush(Number($('brush').value));
  $('pause').onclick = togglePause;
  $('step').onclick = stepOnce;
  $('reset').onclick = reset;
  $('screenshot').onclick = screenshot;
  for (const id of VIEWS)
    $(id).onchange = () => { page.lastAction = `view ${id.slice(5)} ${$(id).checked ? 'on' : 'off'}`; };
}

// ---- the frame -------------------------------------------------------------

function canvas() {
  return $('canvas');
}

const VIEWS = ['view-surface', 'view-particles', 'view-density', 'view-velocity', 'view-springs',
               'view-grid'];

function viewFlags() {
  return VIEWS.map((id) => $(id).checked);
}

function resetClock() {
  const c = page.clock;
  c.windowStart = performance.now();
  c.frames = 0;
  c.simStart = page.world ? page.world.time() : 0;
  c.realtime = 1;
}

// fps and simulated seconds per wall second, over windows of about a second.
function tickClock(now) {
  const c = page.clock;
  ++c.frames;
  const wall = (now - c.windowStart) / 1000;
  if (wall < 1) return;
  c.fps = c.frames / wall;
  c.realtime = (page.world.time() - c.simStart) / wall;
  c.windowStart = now;
  c.frames = 0;
  c.simStart = page.world.time();
}

function statusText() {
  const w = page.world, c = page.clock;
  const gx = w.gravityX(), gy = w.gravityY();
  const gravity = gx === 0 && gy === 0 ? 'gravity off' : `gravity (${gx.toFixed(2)}, ${gy.toFixed(2)})`;
  const behind = !page.paused && c.realtime < 0.9;
  let text = `${w.sceneName()}  t = ${w.time().toFixed(2)} s  ${w.particleCount()} particles` +
             `  ${w.bodyCount()} bodies\nfps ${c.fps.toFixed(0)}  real time ${c.realtime.toFixed(2)}` +
             `  ${w.lastSubsteps()} substeps  ${gravity}\n` +
             `material ${w.materialName(page.material)}  tool ${page.tool}  brush ${page.brush.toFixed(3)} m`;
  if (page.paused) text += '  paused';
  if (behind) text += '\nbehind real time: fewer particles, or a coarser spacing, would keep up';
  if (w.failed()) text += `\nfailed: ${w.failure()}`;
  if (page.lastAction) text += `\n${page.lastAction}`;
  return {text, behind};
}

function frame(now) {
  const c = page.clock;
  const seconds = c.last ? Math.min((now - c.last) / 1000, 0.1) : 0;
  c.last = now;
  const dpr = window.devicePixelRatio || 1;
  const cv = canvas();
  const width = Math.max(1, Math.round(cv.clientWidth * dpr));
  const height = Math.max(1, Math.round(cv.clientHeight * dpr));
  if (cv.width !== width || cv.height !== height) [cv.width, cv.height] = [width, height];
  applyInput(seconds);
  if (!page.paused) page.world.advance(seconds, STEP_BUDGET_MS);
  page.view.draw(page.world, width, height, ...viewFlags());
  $('legend').hidden = !$('view-density').checked;
  tickClock(now);
  const status = statusText();
  $('status').textContent = status.text;
  $('status').classList.toggle('behind', status.behind);
  requestAnimationFrame(frame);
}

createOoze().then((ooze) => {
  page.ooze = ooze;
  page.world = new ooze.World();
  page.view = new ooze.View();
  const problem = page.view.open('#canvas');
  if (problem) {
    $('status').textContent = problem;
    return;
  }
  $('legend-bar').style.background = ooze.densityLegendCss();
  $('legend-low').textContent = ooze.densityLegendLow().toFixed(2);
  $('legend-high').textContent = ooze.densityLegendHigh().toFixed(2);
  fillScenes();
  wireInput();
  setBrush(page.brush);
  readUrl();
  if (!loadBuiltin(page.scene, page.overrides)) {
    const problems = $('message').textContent;
    loadBuiltin('dam_break', []);
    say(problems);
  }
  canvas().focus();
  requestAnimationFrame(frame);
});

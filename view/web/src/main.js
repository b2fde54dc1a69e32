// tthex view's page: wires the controls to the API and the 3D view.
import * as THREE from 'three';
import { ApiError, getBlob, getJson, postJson } from './api.js';
import { drawHistogram, drawLegend, formatValue } from './colour.js';
import { View } from './scene.js';

const $ = (id) => document.getElementById(id) || document.querySelector(`[data-testid="${id}"]`);
const AXES = { x: 0, y: 1, z: 2 };

const state = {
  summary: null,
  origin: [0, 0, 0],
  metric: 'scaled_jacobian',
  values: null, lo: 0, hi: 1,
  threshold: -Infinity,
  clipAxis: '', clipOffset: 0,
  node: null,   // {id, local, info}
  // counts the user's selections: an answer or a refresh that started
  // before a newer selection must not overwrite it
  selections: 0,
  refusal: null,
  regionTool: false,
  busy: 0,
};
// For tests and the bench: readiness, timings, versions.
window.__tthex = { ready: false, loads: 0, moduleStart: performance.now() / 1000 };

// The first answers are asked for before WebGL starts (its context takes
// seconds in a software renderer), so the two overlap.
const firstFetch = {
  summary: getJson('/api/summary'),
  boundary: getBlob('/api/boundary'),
  metric: getBlob('/api/metric?name=scaled_jacobian'),
};
const view = new View($('view'));

function status(text, busy = false) {
  $('status').textContent = text;
  $('status').classList.toggle('busy', busy);
}

function message(text, kind = '') {
  $('message').textContent = text;
  $('message').className = `message ${kind}`;
}

// Runs a step with the status line showing it; errors go to the message.
async function step(label, f) {
  state.busy++;
  status(`${label}...`, true);
  const t0 = performance.now();
  try {
    const r = await f();
    status(`${label}: done in ${((performance.now() - t0) / 1000).toFixed(2)} s`);
    return r;
  } catch (e) {
    message(e instanceof ApiError ? e.message : String(e), 'error');
    status(`${label}: failed`);
    return null;
  } finally {
    state.busy--;
  }
}

function showSummary(s) {
  state.summary = s;
  state.origin = s.origin;
  const q = s.quality.metrics.scaled_jacobian || {};
  $('source').textContent = s.source;
  $('hex-count').textContent = s.hexes;
  $('node-count').textContent = s.nodes;
  $('transition-count').textContent = s.transition;
  $('face-count').textContent = s.boundary_faces;
  $('sj-min').textContent = formatValue(q.min);
  $('sj-mean').textContent = formatValue(q.mean);
  $('inverted-count').textContent = s.quality.inverted;
  $('version').textContent = s.version;
  $('undo').disabled = s.undo === 0;
  $('redo').disabled = s.redo === 0;
  $('undo').title = s.undo ? `undo: ${s.undo_steps[s.undo_steps.length - 1]}` : 'nothing to undo';
  for (const n of [4, 8]) $(`coarsen-${n}`).disabled = !s.coarsen_built[String(n)] || !state.node;
  const sel = $('metric');
  if (!sel.options.length) {
    for (const m of s.metrics) sel.add(new Option(m.replace(/_/g, ' '), m, false, m === state.metric));
  }
}

const metricPath = () => `/api/metric?name=${encodeURIComponent(state.metric)}`;

async function loadMetric(prefetched = null) {
  const b = prefetched || await getBlob(metricPath());
  if (view.surface) view.surface.values = b.arrays.boundary_values;
  state.values = b.arrays.histogram;
  state.cells = b.meta.cells;
  state.lo = b.meta.min ?? 0;
  state.hi = b.meta.max ?? 1;
  if (state.hi <= state.lo) state.hi = state.lo + 1e-9;
  const slider = $('threshold');
  if (!Number.isFinite(state.threshold)) {
    // scaled Jacobian: start at 0.2 (a common floor); others: nothing highlighted
    const t0 = state.metric === 'scaled_jacobian' ? 0.2 : state.lo;
    slider.value = Math.round(1000 * Math.min(1, Math.max(0, (t0 - state.lo) / (state.hi - state.lo))));
  }
  state.threshold = state.lo + (slider.value / 1000) * (state.hi - state.lo);
  recolour();
}

function recolour() {
  if (!state.values) return;
  const k = Number($('threshold').value), thr = k === 0 ? -Infinity : state.threshold;
  view.colourBy(state.lo, state.hi, thr);
  drawLegend($('legend'), state.lo, state.hi, state.metric.replace(/_/g, ' '));
  const under = drawHistogram($('histogram'), state.values, state.cells, state.lo, state.hi, k);
  $('threshold-value').textContent = Number.isFinite(thr) ? formatValue(thr) : 'off';
  $('highlight-count').textContent = under;
}

async function loadCut() {
  if (!state.clipAxis) {
    view.setCut(null);
    view.setClip(null);
    $('clip-info').textContent = '';
    return;
  }
  const a = AXES[state.clipAxis];
  const b = await getBlob(`/api/cut?axis=${state.clipAxis}&offset=${state.clipOffset}` +
    `&metric=${encodeURIComponent(state.metric)}`);
  view.setCut(b.meta.faces ? b : null);
  view.setClip(a, state.clipOffset - state.origin[a]);
  $('clip-info').textContent = `${b.meta.cut_cells} cells cut, ${b.meta.kept_cells} kept, ${b.meta.faces} faces exposed`;
  recolour();
}

// Everything after the mesh changed (or at start).
async function reload(summary) {
  const t0 = performance.now();
  // all three at once: the server answers them one after the other, the
  // page decodes one while the next arrives
  const first = window.__tthex.loads === 0;
  const selection = state.selections;
  const [s, boundary, metric] = await Promise.all([
    first ? firstFetch.summary : summary ? Promise.resolve(summary) : getJson('/api/summary'),
    first ? firstFetch.boundary : getBlob('/api/boundary'),
    first ? firstFetch.metric : getBlob(metricPath())]);
  const t1 = performance.now();
  showSummary(s);
  view.setSurface(boundary);
  view.setEdges($('edges').checked);
  const t2 = performance.now();
  await loadMetric(metric);
  await loadCut();
  if (!window.__tthex.loads) view.fit();
  // the selected node's counts changed; unless the user picked another
  // node meanwhile (that selection is newer than this refresh)
  if (state.node && state.selections === selection) await selectNode(state.node.id, false);
  const t3 = performance.now();
  view.renderNow();
  const t4 = performance.now();
  // where the time goes: fetch, build, colour/clip, first frame (seconds)
  window.__tthex.phases = [t1 - t0, t2 - t1, t3 - t2, t4 - t3].map((t) => +(t / 1000).toFixed(3));
  window.__tthex.loads++;
  window.__tthex.version = s.version;
  window.__tthex.loadSeconds = (performance.now() - t0) / 1000;
  return boundary;
}

function nodeLocal(pos) {
  return new THREE.Vector3(pos[0] - state.origin[0], pos[1] - state.origin[1], pos[2] - state.origin[2]);
}

async function selectNode(id, announce = true) {
  hideRefusal();
  const selection = ++state.selections;
  try {
    const info = await getJson(`/api/node/${encodeURIComponent(id)}`);
    if (selection !== state.selections) return;  // a newer selection won
    state.node = { id: info.id, local: nodeLocal(info.position), info };
    const p = info.position.map((x) => formatValue(x)).join(', ');
    $('node-info').textContent = `node ${info.id}\nposition (${p})\n${info.elements} elements` +
      `${info.transition_elements ? ` (${info.transition_elements} transition)` : ''}, ` +
      `${info.on_boundary ? 'on the boundary' : 'interior'}`;
    $('node-info').classList.remove('dim');
    // a refresh (announce false) leaves the field alone: the user may be
    // typing the next id into it
    if (announce) $('node-input').value = info.id;
    view.showMarker(state.node.local);
    if (announce) message('');
  } catch (e) {
    if (selection !== state.selections) return;
    state.node = null;
    view.showMarker(null);
    $('node-info').textContent = e.message;
    $('node-info').classList.add('dim');
    if (announce) message(e.message, 'error');
  }
  $('coarsen-2').disabled = !state.node;  // 4 and 8: showSummary, as built
  if (state.summary) showSummary(state.summary);
}

function hideRefusal() {
  state.refusal = null;
  $('refusal').hidden = true;
}

function placeRefusal() {
  if (!state.refusal || !state.node) return;
  const s = view.toScreen(state.node.local);
  const el = $('refusal');
  el.style.left = `${Math.min(s.x, view.canvas.clientWidth - 330)}px`;
  el.style.top = `${s.y}px`;
  el.hidden = false;
}

function showRefusal(attempt) {
  const el = $('refusal');
  el.innerHTML = '';
  const b = document.createElement('b');
  b.textContent = `node ${attempt.node}: refused (${attempt.rule})`;
  el.append(b, document.createElement('br'), attempt.explanation);
  state.refusal = attempt;
  placeRefusal();
}

async function coarsen(body, label) {
  const before = state.summary ? state.summary.hexes : 0;
  const r = await step(label, () => postJson('/api/coarsen', body));
  if (!r) return;
  await reload(r.summary);
  if (r.merged) {
    hideRefusal();
    message(`${label}: merged ${r.merged} pair${r.merged > 1 ? 's' : ''}` +
      `${r.refused ? `, ${r.refused} refused` : ''}; hexes ${before} -> ${r.summary.hexes}`, 'ok');
  } else {
    const first = r.attempts.find((a) => !a.merged);
    const rules = Object.entries(r.refused_by).map(([k, n]) => `${k} ${n}`).join(', ');
    if (first && state.node && first.node === state.node.id) {
      message(`${label}: nothing merged (${rules})`, 'error');
      showRefusal(first);  // the rule in words, next to the node
    } else {
      message(`${label}: nothing merged (${rules})\n${first ? first.explanation : ''}`, 'error');
    }
  }
}

async function simple(path, label, body = {}) {
  const r = await step(label, () => postJson(path, body));
  if (r) {
    hideRefusal();
    await reload(r.summary);
  }
  return r;
}

function wire() {
  $('metric').addEventListener('change', async () => {
    state.metric = $('metric').value;
    state.threshold = -Infinity;
    await step(`colour by ${state.metric}`, async () => {
      await loadMetric();
      await loadCut();  // the cut faces carry their values
    });
  });
  $('threshold').addEventListener('input', () => {
    state.threshold = state.lo + ($('threshold').value / 1000) * (state.hi - state.lo);
    recolour();
  });
  const clipOffset = () => {
    const a = AXES[state.clipAxis], s = state.summary.bounds;
    return s.lo[a] + ($('clip-offset').value / 1000) * (s.hi[a] - s.lo[a]);
  };
  let clipTimer = null;
  const clip = () => {
    state.clipAxis = $('clip-axis').value;
    $('clip-offset').disabled = !state.clipAxis;
    if (state.clipAxis) state.clipOffset = clipOffset();
    $('clip-value').textContent = state.clipAxis ? formatValue(state.clipOffset) : '';
    clearTimeout(clipTimer);
    clipTimer = setTimeout(() => step('clip', loadCut), 30);
  };
  $('clip-axis').addEventListener('change', clip);
  $('clip-offset').addEventListener('input', clip);
  const go = () => {
    const v = $('node-input').value.trim();
    if (v) selectNode(v);
  };
  $('node-go').addEventListener('click', go);
  $('node-input').addEventListener('keydown', (e) => { if (e.key === 'Enter') go(); });
  for (const n of [2, 4, 8])
    $(`coarsen-${n}`).addEventListener('click', () => state.node && coarsen({ nodes: [state.node.id], n }, `coarsen ${n} at node ${state.node.id}`));
  $('coarsen-region').addEventListener('click', () => {
    const spec = $('region-spec').value.trim();
    if (spec) coarsen({ region: spec, n: 2 }, `coarsen 2 in ${spec}`);
  });
  $('region-spec').addEventListener('input', () => { $('coarsen-region').disabled = !$('region-spec').value.trim(); });
  $('region-tool').addEventListener('click', () => {
    state.regionTool = !state.regionTool;
    $('region-tool').classList.toggle('active', state.regionTool);
    view.controls.enabled = !state.regionTool;
    status(state.regionTool ? 'box region: drag a rectangle over the surface' : 'ready');
  });
  $('undo').addEventListener('click', () => simple('/api/undo', 'undo'));
  $('redo').addEventListener('click', () => simple('/api/redo', 'redo'));
  $('smooth').addEventListener('click', async () => {
    const r = await simple('/api/smooth', 'smooth');
    if (r) message(`smoothed (${r.method}, ${r.sweeps} sweeps, ${r.moves} moves): scaled Jacobian min ` +
      `${formatValue(r.before.min)} -> ${formatValue(r.after.min)}, mean ${formatValue(r.before.mean)} -> ${formatValue(r.after.mean)}`, 'ok');
  });
  $('save').addEventListener('click', async () => {
    const path = $('save-path').value.trim();
    const r = await step(`save ${path}`, () => postJson('/api/save', { path }));
    if (r) message(`saved ${r.saved} (${(r.bytes / 1024).toFixed(1)} KiB)${r.note ? `\nnote: ${r.note}` : ''}`, 'ok');
  });
  $('fit').addEventListener('click', () => view.fit());
  $('edges').addEventListener('change', () => view.setEdges($('edges').checked));
  view.controls.addEventListener('change', placeRefusal);
  wirePointer();
}

// Click picks a node; with the region tool a drag draws the box.
function wirePointer() {
  const canvas = $('view'), rubber = $('rubber');
  let down = null;
  canvas.addEventListener('pointerdown', (e) => { down = { x: e.offsetX, y: e.offsetY, cx: e.clientX, cy: e.clientY }; });
  canvas.addEventListener('pointermove', (e) => {
    if (!down || !state.regionTool) return;
    Object.assign(rubber.style, {
      left: `${Math.min(down.x, e.offsetX)}px`, top: `${Math.min(down.y, e.offsetY)}px`,
      width: `${Math.abs(e.offsetX - down.x)}px`, height: `${Math.abs(e.offsetY - down.y)}px`,
    });
    rubber.hidden = false;
  });
  canvas.addEventListener('pointerup', (e) => {
    if (!down) return;
    const moved = Math.hypot(e.clientX - down.cx, e.clientY - down.cy);
    if (state.regionTool && moved > 4) {
      rubber.hidden = true;
      const box = view.boundsInRect({ x0: Math.min(down.x, e.offsetX), x1: Math.max(down.x, e.offsetX),
        y0: Math.min(down.y, e.offsetY), y1: Math.max(down.y, e.offsetY) });
      if (box) setRegion(box);
      else message('no surface node inside the rectangle', 'error');
    } else if (moved <= 4) {
      const hit = view.pick(e.clientX, e.clientY);
      if (hit) selectNode(hit.id);
    }
    down = null;
  });
}

function setRegion(box) {
  // a little slack, so nodes on the box's faces are inside
  const pad = (view.radius || 1) * 1e-6;
  const lo = box.min.toArray().map((v, k) => v + state.origin[k] - pad);
  const hi = box.max.toArray().map((v, k) => v + state.origin[k] + pad);
  const f = (v) => Number(v.toPrecision(8));
  $('region-spec').value = `box:${[...lo, ...hi].map(f).join(',')}`;
  $('coarsen-region').disabled = false;
  view.showBox(box.min.clone().addScalar(-pad), box.max.clone().addScalar(pad));
  message('box set from the surface nodes in the rectangle; edit it or press "Coarsen region"');
}

async function start() {
  wire();
  status('loading the boundary...', true);
  try {
    const b = await reload();
    const secs = performance.now() / 1000;  // since the page was opened
    window.__tthex.firstLoadSeconds = secs;
    status(`ready: ${b.meta.faces} boundary faces, ${state.summary.hexes} hexes, loaded in ${secs.toFixed(2)} s`);
    window.__tthex.ready = true;
  } catch (e) {
    status(`could not load: ${e.message}`);
    message(e.message, 'error');
  }
}

start();

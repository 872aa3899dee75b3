// HapticTwin live view: fetches the model, loads its glTF, follows the twin's
// state over the WebSocket and draws it every animation frame.

import { Viewer } from './viewer.js';
import { JointPanel, setStatus } from './panel.js';
import { StateStream, endpoint } from './connection.js';

const RETRY_MS = 2000;

// test and debugging hook (read by tests/view-test.mjs)
const hook = {
  ready: false,        // glTF loaded and the first state applied
  get meshCount() { return viewer.meshCount; },
  get framesRendered() { return viewer.framesRendered; },
  get messages() { return stream.messages; },
  get messageRate() { return stream.rate; },
  lastState: null,     // the state shown now (applied in the last frame)
  model: null,
  connection: 'connecting',
  warnings: [],
  setRobotVisible: (v) => viewer.setRobotVisible(v),
  // the work cell: its meshes (0 without a scene), and hiding it (used by the contact test)
  get sceneMeshCount() { return viewer.sceneMeshCount(); },
  setSceneVisible: (v) => viewer.setSceneVisible(v),
  // per model body (body_base first): its tint now (0, -1, 1, 'contact'), and the emissive
  // and base colours of each of its materials as hex ('rrggbb'), now and untinted (own), e.g.
  // to see a contact tint undone
  get bodyTints() { return [...viewer.bodyTint]; },
  bodyEmissive: (k) => (viewer.bodyMats[k] ?? []).map((e) => e.mat.emissive?.getHexString() ?? null),
  bodyOwnEmissive: (k) => (viewer.bodyMats[k] ?? []).map((e) => e.emissive?.getHexString() ?? null),
  bodyColor: (k) => (viewer.bodyMats[k] ?? []).map((e) => e.mat.color?.getHexString() ?? null),
  bodyOwnColor: (k) => (viewer.bodyMats[k] ?? []).map((e) => e.color?.getHexString() ?? null),
  frame: () => viewer.frameRobot(),
};
window.__haptictwin = hook;

const viewer = new Viewer(document.getElementById('viewport'));
const panelEl = document.getElementById('panel');
viewer.insetLeft = () => (panelEl.offsetWidth > 0 ? panelEl.offsetLeft + panelEl.offsetWidth : 0);
let panel = null;
let pending = null;      // newest state not yet drawn
let shown = null;
let framed = false;
let modelJson = '';

async function fetchModel() {
  const url = endpoint('api/model');
  const r = await fetch(url, { cache: 'no-store' });
  if (!r.ok) throw new Error(`GET ${url}: HTTP ${r.status}`);
  const text = await r.text();
  return { url, text, model: JSON.parse(text) };
}

async function loadModel() {
  for (;;) {
    try {
      const { url, text, model } = await fetchModel();
      setStatus('loading meshes…');
      const meshUrl = new URL(model.mesh_url || 'api/model.glb', url).href;
      const warnings = await viewer.loadModel(meshUrl, model.bodies ?? []);
      modelJson = text;
      hook.model = model;
      hook.warnings = [...(model.warnings ?? []), ...warnings];
      panel = new JointPanel({ ...model, warnings: hook.warnings });
      viewer.resize(); // the panel's width is known now
      return;
    } catch (e) {
      console.warn('model not loaded:', e);
      setStatus(`no model (${e.message}); retrying…`, 'bad');
      await new Promise((res) => setTimeout(res, RETRY_MS));
    }
  }
}

const stream = new StateStream({
  onState: (s) => {
    pending = s;
  },
  onStatus: (st) => {
    hook.connection = st;
  },
  // the app may have been restarted with another model: reload if it changed
  onReopen: async () => {
    try {
      const { text } = await fetchModel();
      if (modelJson && text !== modelJson) window.location.reload();
    } catch {
      /* keep the old model */
    }
  },
});

function statusLine() {
  const conn = stream.status;
  const parts = [conn === 'connected' ? '● connected' : conn === 'connecting' ? '○ connecting…' : '○ disconnected, retrying every 2 s'];
  if (shown) {
    parts.push(String(shown.state ?? '?'));
    parts.push(`t = ${Number(shown.t).toFixed(3)} s`);
  }
  parts.push(`${stream.rate} msg/s`);
  return [parts.join(' · '), conn === 'connected' ? 'ok' : 'bad'];
}

let lastStatus = '';
viewer.start(() => {
  if (pending && panel) {
    const s = pending;
    pending = null;
    viewer.applyState(s);
    panel.update(s);
    shown = s;
    hook.lastState = s;
    if (!framed) {
      viewer.frameRobot();
      framed = true;
    }
    hook.ready = true;
  }
  if (panel) {
    const [text, cls] = statusLine();
    if (text !== lastStatus) {
      setStatus(text, cls);
      lastStatus = text;
    }
  }
});

window.addEventListener('keydown', (e) => {
  if (e.key === 'f' && !e.ctrlKey && !e.metaKey && !e.altKey) viewer.frameRobot();
});
document.querySelector('#panel header').addEventListener('click', () => {
  panelEl.classList.toggle('collapsed');
  viewer.resize();
});

loadModel();
stream.start();

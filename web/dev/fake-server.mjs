#!/usr/bin/env node
// DEVELOPMENT AID ONLY — not part of the product.
//
// A stand-in for the C++ apps' --serve option, so the page in web/ can be
// developed and its headless test run without building the C++ side. It
// implements the same contract (see web/README.md):
//   GET /            and every static file of web/dist
//   GET /api/model   model description (JSON)
//   GET /api/model.glb  glTF binary: root node "twin", one child node per body
//   WS  /ws          pushes the twin's state as text JSON, --rate per second
// The "twin" here is a Panda-like 7-joint chain moving along fixed sine
// trajectories (some of them run into joint limits), with a fake operator
// wrench; the last body is marked in contact while that wrench pushes down. Meshes are read from ../../meshes/panda/*.stl when present (binary
// STL), else each body gets a box.
//
// Usage: node dev/fake-server.mjs [--port 8080] [--host 127.0.0.1]
//        [--rate 50] [--dist DIR] [--stl-dir DIR] [--drop-every SECONDS] [--still]
// --port 0 picks a free port; the URL is printed on stdout as
//   "fake-server listening on http://HOST:PORT/".
// --drop-every N closes every WebSocket N seconds after it opened (to see the
// page's reconnect logic). --still keeps sending the same state (twin time
// stands still), e.g. to see tests/view-test.mjs fail its "follows" check.

import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import crypto from 'node:crypto';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));

// ---------------------------------------------------------------- options
function parseArgs(argv) {
  const o = {
    port: 8080,
    host: '127.0.0.1',
    rate: 50,
    dist: path.resolve(here, '..', 'dist'),
    stlDir: path.resolve(here, '..', '..', 'meshes', 'panda'),
    dropEvery: 0,
    still: false,
  };
  for (let i = 2; i < argv.length; i++) {
    const a = argv[i];
    const v = () => {
      if (i + 1 >= argv.length) throw new Error(`missing value for ${a}`);
      return argv[++i];
    };
    if (a === '--port') o.port = Number(v());
    else if (a === '--host') o.host = v();
    else if (a === '--rate') o.rate = Number(v());
    else if (a === '--dist') o.dist = path.resolve(v());
    else if (a === '--stl-dir') o.stlDir = path.resolve(v());
    else if (a === '--drop-every') o.dropEvery = Number(v());
    else if (a === '--still') o.still = true;
    else if (a === '-h' || a === '--help') {
      console.log('usage: node dev/fake-server.mjs [--port N] [--host H] [--rate HZ] ' +
        '[--dist DIR] [--stl-dir DIR] [--drop-every S] [--still]');
      process.exit(0);
    } else throw new Error(`unknown option ${a}`);
  }
  return o;
}
const opt = parseArgs(process.argv);

// ---------------------------------------------------------------- small math
// quaternions as [w, x, y, z]; transforms as { p: [x,y,z], q: [w,x,y,z] }
const qmul = (a, b) => [
  a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
  a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
  a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
  a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
];
const qrot = (q, v) => {
  const r = qmul(qmul(q, [0, v[0], v[1], v[2]]), [q[0], -q[1], -q[2], -q[3]]);
  return [r[1], r[2], r[3]];
};
const qaxis = (axis, ang) => {
  const s = Math.sin(ang / 2);
  return [Math.cos(ang / 2), axis[0] * s, axis[1] * s, axis[2] * s];
};
const qrpy = (r, p, y) => qmul(qaxis([0, 0, 1], y), qmul(qaxis([0, 1, 0], p), qaxis([1, 0, 0], r)));
const tmul = (a, b) => {
  const r = qrot(a.q, b.p);
  return { p: [a.p[0] + r[0], a.p[1] + r[1], a.p[2] + r[2]], q: qmul(a.q, b.q) };
};
const T = (xyz, rpy = [0, 0, 0]) => ({ p: xyz, q: qrpy(...rpy) });
const I = T([0, 0, 0]);

// ---------------------------------------------------------------- the fake robot
const H = Math.PI / 2;
// joint origins (parent link -> joint frame), rotation about local z; limits
const JOINTS = [
  { name: 'panda_joint1', origin: T([0, 0, 0.333]), lower: -2.8973, upper: 2.8973 },
  { name: 'panda_joint2', origin: T([0, 0, 0], [-H, 0, 0]), lower: -1.7628, upper: 1.7628 },
  { name: 'panda_joint3', origin: T([0, -0.316, 0], [H, 0, 0]), lower: -2.8973, upper: 2.8973 },
  { name: 'panda_joint4', origin: T([0.0825, 0, 0], [H, 0, 0]), lower: -3.0718, upper: -0.0698 },
  { name: 'panda_joint5', origin: T([-0.0825, 0.384, 0], [-H, 0, 0]), lower: -2.8973, upper: 2.8973 },
  { name: 'panda_joint6', origin: T([0, 0, 0], [H, 0, 0]), lower: -0.0175, upper: 3.7525 },
  { name: 'panda_joint7', origin: T([0.088, 0, 0], [H, 0, 0]), lower: -2.8973, upper: 2.8973 },
];
// trajectory per joint: centre, amplitude, angular frequency, phase.
// joint 4 and joint 6 overshoot their limits, so they sit at a limit for a while.
const TRAJ = [
  { c: 0.0, a: 1.2, w: 0.35, ph: 0 },
  { c: 0.1, a: 0.6, w: 0.5, ph: 1 },
  { c: 0.0, a: 0.8, w: 0.3, ph: 2 },
  { c: -1.9, a: 1.5, w: 0.45, ph: 0.5 },
  { c: 0.0, a: 1.0, w: 0.6, ph: 1.5 },
  { c: 1.4, a: 1.8, w: 0.4, ph: 0.2 },
  { c: 0.5, a: 1.5, w: 0.8, ph: 0 },
];
const T_7_8 = T([0, 0, 0.107]);
const T_8_hand = T([0, 0, 0], [0, 0, -Math.PI / 4]);
const T_hand_handle = T([0, 0, 0.1034]);
const COLORS = { grey: [0.25, 0.25, 0.27, 1], white: [0.92, 0.92, 0.92, 1], orange: [0.95, 0.55, 0.1, 1] };
// visuals per body: STL file, pose in the body frame, colour, fallback box
const VISUALS = [
  [{ stl: 'panda_link0.stl', at: I, color: 'grey', box: [[-0.1, -0.1, 0], [0.1, 0.1, 0.15]] }],
  [{ stl: 'panda_link1.stl', at: I, color: 'white', box: [[-0.06, -0.06, -0.2], [0.06, 0.06, 0]] }],
  [{ stl: 'panda_link2.stl', at: I, color: 'white', box: [[-0.06, -0.2, -0.06], [0.06, 0, 0.06]] }],
  [{ stl: 'panda_link3.stl', at: I, color: 'white', box: [[-0.05, -0.05, -0.15], [0.09, 0.05, 0]] }],
  [{ stl: 'panda_link4.stl', at: I, color: 'white', box: [[-0.09, -0.02, -0.05], [0.02, 0.12, 0.05]] }],
  [{ stl: 'panda_link5.stl', at: I, color: 'white', box: [[-0.05, -0.05, -0.25], [0.05, 0.08, 0]] }],
  [{ stl: 'panda_link6.stl', at: I, color: 'white', box: [[-0.03, -0.05, -0.05], [0.1, 0.05, 0.03]] }],
  [
    { stl: 'panda_link7.stl', at: I, color: 'white', box: [[-0.05, -0.05, 0], [0.05, 0.05, 0.08]] },
    { stl: 'panda_link8.stl', at: T_7_8, color: 'grey', box: [[-0.04, -0.04, 0], [0.04, 0.04, 0.02]] },
    { stl: 'panda_hand.stl', at: tmul(T_7_8, T_8_hand), color: 'grey', box: [[-0.02, -0.1, 0], [0.02, 0.1, 0.06]] },
    { stl: 'panda_handle.stl', at: tmul(tmul(T_7_8, T_8_hand), T_hand_handle), color: 'orange', box: [[-0.015, -0.015, -0.04], [0.015, 0.015, 0]] },
  ],
];

const MODEL = {
  name: 'panda',
  frame: 'R',
  joints: JOINTS.map((j) => ({ name: j.name, type: 'revolute', lower: j.lower, upper: j.upper, unit: 'rad' })),
  bodies: ['body_base', ...JOINTS.map((_, i) => `body_${i}`)],
  mesh_url: '/api/model.glb',
  warnings: ['fake-server: this is a development stand-in, not the C++ twin'],
};

function stateAt(t) {
  const q = [], qd = [], limit = [];
  JOINTS.forEach((j, i) => {
    const tr = TRAJ[i];
    let v = tr.c + tr.a * Math.sin(tr.w * t + tr.ph);
    let vd = tr.a * tr.w * Math.cos(tr.w * t + tr.ph);
    let lim = 0;
    if (v <= j.lower) { v = j.lower; vd = 0; lim = -1; }
    if (v >= j.upper) { v = j.upper; vd = 0; lim = 1; }
    q.push(v); qd.push(vd); limit.push(lim);
  });
  let X = I;
  const poses = [I];
  JOINTS.forEach((j, i) => {
    X = tmul(tmul(X, j.origin), { p: [0, 0, 0], q: qaxis([0, 0, 1], q[i]) });
    poses.push(X);
  });
  const XE = tmul(tmul(tmul(X, T_7_8), T_8_hand), T_hand_handle);
  const pose7 = (P) => [...P.p, ...P.q];
  // operator wrench: a push that comes and goes (zero for part of the cycle)
  const env = Math.max(0, Math.sin(0.4 * t));
  const f = [12 * Math.sin(0.7 * t), 8 * Math.cos(0.5 * t), -10 + 4 * Math.sin(0.3 * t)].map((x) => x * env);
  const m = [0.8 * Math.sin(0.9 * t), 0.5 * Math.cos(0.6 * t), 0.3].map((x) => x * env);
  const phase = t % 60;
  const state = phase < 50 ? 'rendering' : phase < 55 ? 'frozen' : 'ramping';
  return {
    t: Math.round(t * 1e6) / 1e6,
    state,
    q, qd, limit,
    bodies: poses.map(pose7),
    X_RE: pose7(XE),
    wrench_E_R: [...f, ...m],
    // the last body "touches" while the fake operator pushes down harder than 8 N (no scene:
    // only the page's contact tint is shown)
    bodies_in_contact: f[2] < -8 ? 2 ** JOINTS.length : 0,
  };
}

// ---------------------------------------------------------------- GLB writer
function readStl(file) {
  const buf = fs.readFileSync(file);
  const n = buf.readUInt32LE(80);
  if (buf.length < 84 + 50 * n) throw new Error(`${file}: not a binary STL`);
  const pos = new Float32Array(n * 9), nor = new Float32Array(n * 9);
  for (let i = 0; i < n; i++) {
    const o = 84 + 50 * i;
    let nx = buf.readFloatLE(o), ny = buf.readFloatLE(o + 4), nz = buf.readFloatLE(o + 8);
    const v = [];
    for (let k = 0; k < 9; k++) v.push(buf.readFloatLE(o + 12 + 4 * k));
    // recompute the facet normal from the vertices (STL normals are often zero)
    const e1 = [v[3] - v[0], v[4] - v[1], v[5] - v[2]], e2 = [v[6] - v[0], v[7] - v[1], v[8] - v[2]];
    const c = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
    const l = Math.hypot(...c);
    if (l > 0) { nx = c[0] / l; ny = c[1] / l; nz = c[2] / l; }
    for (let k = 0; k < 9; k++) pos[9 * i + k] = v[k];
    for (let k = 0; k < 3; k++) { nor[9 * i + 3 * k] = nx; nor[9 * i + 3 * k + 1] = ny; nor[9 * i + 3 * k + 2] = nz; }
  }
  return { pos, nor };
}

function boxMesh([lo, hi]) {
  const faces = [ // normal axis, sign
    [0, 1], [0, -1], [1, 1], [1, -1], [2, 1], [2, -1],
  ];
  const pos = [], nor = [];
  for (const [ax, s] of faces) {
    const u = (ax + 1) % 3, w = (ax + 2) % 3;
    const corner = (a, b) => {
      const p = [0, 0, 0];
      p[ax] = s > 0 ? hi[ax] : lo[ax];
      p[u] = a ? hi[u] : lo[u];
      p[w] = b ? hi[w] : lo[w];
      return p;
    };
    const quad = s > 0 ? [[0, 0], [1, 0], [1, 1], [0, 0], [1, 1], [0, 1]] : [[0, 0], [1, 1], [1, 0], [0, 0], [0, 1], [1, 1]];
    for (const [a, b] of quad) {
      pos.push(...corner(a, b));
      const n = [0, 0, 0]; n[ax] = s; nor.push(...n);
    }
  }
  return { pos: new Float32Array(pos), nor: new Float32Array(nor) };
}

function buildGlb() {
  const chunks = [];
  let byteLength = 0;
  const gltf = {
    asset: { version: '2.0', generator: 'HapticTwin web/dev/fake-server.mjs' },
    scene: 0, scenes: [{ name: 'twin', nodes: [0] }],
    nodes: [{ name: 'twin', children: [] }],
    meshes: [], materials: [], accessors: [], bufferViews: [], buffers: [],
  };
  const matIndex = {};
  for (const [name, rgba] of Object.entries(COLORS)) {
    matIndex[name] = gltf.materials.length;
    gltf.materials.push({ name, pbrMetallicRoughness: { baseColorFactor: rgba, metallicFactor: 0.1, roughnessFactor: 0.6 } });
  }
  const addVec3 = (arr, withMinMax) => {
    const view = gltf.bufferViews.length;
    gltf.bufferViews.push({ buffer: 0, byteOffset: byteLength, byteLength: arr.byteLength, target: 34962 });
    chunks.push(Buffer.from(arr.buffer, arr.byteOffset, arr.byteLength));
    byteLength += arr.byteLength; // multiple of 4 (floats)
    const acc = { bufferView: view, componentType: 5126, count: arr.length / 3, type: 'VEC3' };
    if (withMinMax) {
      const mn = [Infinity, Infinity, Infinity], mx = [-Infinity, -Infinity, -Infinity];
      for (let i = 0; i < arr.length; i++) { mn[i % 3] = Math.min(mn[i % 3], arr[i]); mx[i % 3] = Math.max(mx[i % 3], arr[i]); }
      acc.min = mn; acc.max = mx;
    }
    gltf.accessors.push(acc);
    return gltf.accessors.length - 1;
  };
  let fromStl = 0, boxes = 0;
  MODEL.bodies.forEach((bodyName, b) => {
    const bodyNode = gltf.nodes.length;
    gltf.nodes.push({ name: bodyName, children: [] });
    gltf.nodes[0].children.push(bodyNode);
    for (const vis of VISUALS[b]) {
      let geo;
      const file = path.join(opt.stlDir, vis.stl);
      try { geo = readStl(file); fromStl++; } catch { geo = boxMesh(vis.box); boxes++; }
      const mesh = gltf.meshes.length;
      gltf.meshes.push({
        name: path.basename(vis.stl, '.stl'),
        primitives: [{ attributes: { POSITION: addVec3(geo.pos, true), NORMAL: addVec3(geo.nor, false) }, material: matIndex[vis.color] }],
      });
      const node = { name: `${bodyName}_${path.basename(vis.stl, '.stl')}`, mesh };
      if (vis.at !== I) {
        node.translation = vis.at.p;
        const [w, x, y, z] = vis.at.q;
        node.rotation = [x, y, z, w]; // glTF order
      }
      gltf.nodes[bodyNode].children.push(gltf.nodes.length);
      gltf.nodes.push(node);
    }
  });
  gltf.buffers.push({ byteLength });
  let json = Buffer.from(JSON.stringify(gltf));
  json = Buffer.concat([json, Buffer.alloc((4 - (json.length % 4)) % 4, 0x20)]);
  const bin = Buffer.concat(chunks);
  const header = Buffer.alloc(12);
  header.writeUInt32LE(0x46546c67, 0); // 'glTF'
  header.writeUInt32LE(2, 4);
  header.writeUInt32LE(12 + 8 + json.length + 8 + bin.length, 8);
  const chunkHead = (len, type) => { const h = Buffer.alloc(8); h.writeUInt32LE(len, 0); h.writeUInt32LE(type, 4); return h; };
  return {
    glb: Buffer.concat([header, chunkHead(json.length, 0x4e4f534a), json, chunkHead(bin.length, 0x004e4942), bin]),
    fromStl, boxes,
  };
}

const { glb: GLB, fromStl, boxes } = buildGlb();

// ---------------------------------------------------------------- HTTP
const TYPES = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8', '.json': 'application/json', '.svg': 'image/svg+xml', '.png': 'image/png',
  '.ico': 'image/x-icon', '.glb': 'model/gltf-binary', '.wasm': 'application/wasm', '.map': 'application/json',
};

function send(res, code, type, body) {
  res.writeHead(code, { 'Content-Type': type, 'Content-Length': Buffer.byteLength(body), 'Cache-Control': 'no-cache' });
  res.end(body);
}

const server = http.createServer((req, res) => {
  const url = new URL(req.url, 'http://x');
  if (req.method !== 'GET' && req.method !== 'HEAD') return send(res, 405, 'text/plain', 'method not allowed\n');
  if (url.pathname === '/api/model') return send(res, 200, 'application/json', JSON.stringify(MODEL));
  if (url.pathname === '/api/model.glb') return send(res, 200, 'model/gltf-binary', GLB);
  let rel = decodeURIComponent(url.pathname);
  if (rel.endsWith('/')) rel += 'index.html';
  const file = path.resolve(opt.dist, '.' + rel);
  if (!file.startsWith(opt.dist + path.sep)) return send(res, 403, 'text/plain', 'forbidden\n');
  fs.readFile(file, (err, data) => {
    if (err) return send(res, 404, 'text/plain', `not found: ${rel}\n` + (rel === '/index.html' ? `(build the page first: npm run build; looked in ${opt.dist})\n` : ''));
    send(res, 200, TYPES[path.extname(file)] || 'application/octet-stream', data);
  });
});

// ---------------------------------------------------------------- WebSocket (RFC 6455, server->client text only)
const clients = new Set();

function wsFrame(opcode, payload) {
  const n = payload.length;
  let head;
  if (n < 126) { head = Buffer.from([0x80 | opcode, n]); }
  else if (n < 65536) { head = Buffer.alloc(4); head[0] = 0x80 | opcode; head[1] = 126; head.writeUInt16BE(n, 2); }
  else { head = Buffer.alloc(10); head[0] = 0x80 | opcode; head[1] = 127; head.writeBigUInt64BE(BigInt(n), 2); }
  return Buffer.concat([head, payload]);
}

function wsClose(sock, code = 1000) {
  if (sock.destroyed) return;
  const p = Buffer.alloc(2); p.writeUInt16BE(code, 0);
  sock.end(wsFrame(0x8, p));
  clients.delete(sock);
}

server.on('upgrade', (req, sock) => {
  const url = new URL(req.url, 'http://x');
  const key = req.headers['sec-websocket-key'];
  if (url.pathname !== '/ws' || !key || (req.headers.upgrade || '').toLowerCase() !== 'websocket') {
    sock.end('HTTP/1.1 400 Bad Request\r\nConnection: close\r\n\r\n');
    return;
  }
  const accept = crypto.createHash('sha1').update(key + '258EAFA5-E914-47DA-95CA-C5AB0DC85B11').digest('base64');
  sock.write('HTTP/1.1 101 Switching Protocols\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n' +
    `Sec-WebSocket-Accept: ${accept}\r\n\r\n`);
  sock.setNoDelay(true);
  clients.add(sock);
  // read client frames: answer ping, honour close, ignore the rest
  let buf = Buffer.alloc(0);
  sock.on('data', (d) => {
    buf = Buffer.concat([buf, d]);
    while (buf.length >= 2) {
      const op = buf[0] & 0x0f, masked = buf[1] & 0x80;
      let len = buf[1] & 0x7f, off = 2;
      if (len === 126) { if (buf.length < 4) return; len = buf.readUInt16BE(2); off = 4; }
      else if (len === 127) { if (buf.length < 10) return; len = Number(buf.readBigUInt64BE(2)); off = 10; }
      const total = off + (masked ? 4 : 0) + len;
      if (buf.length < total) return;
      const mask = masked ? buf.subarray(off, off + 4) : null;
      const payload = Buffer.from(buf.subarray(total - len, total));
      if (mask) for (let i = 0; i < payload.length; i++) payload[i] ^= mask[i % 4];
      buf = buf.subarray(total);
      if (op === 0x8) wsClose(sock);
      else if (op === 0x9) sock.write(wsFrame(0xA, payload));
    }
  });
  sock.on('close', () => clients.delete(sock));
  sock.on('error', () => clients.delete(sock));
  if (opt.dropEvery > 0) setTimeout(() => wsClose(sock, 1001), opt.dropEvery * 1000);
});

const t0 = process.hrtime.bigint();
setInterval(() => {
  if (clients.size === 0) return;
  const t = opt.still ? 2.5 : Number(process.hrtime.bigint() - t0) / 1e9;
  const frame = wsFrame(0x1, Buffer.from(JSON.stringify(stateAt(t))));
  for (const c of clients) if (!c.destroyed && c.writable) c.write(frame);
}, 1000 / opt.rate);

server.listen(opt.port, opt.host, () => {
  const { port } = server.address();
  const host = opt.host.includes(':') ? `[${opt.host}]` : opt.host;
  console.log(`fake-server listening on http://${host}:${port}/ ` +
    `(dist ${opt.dist}; ${fromStl} STL meshes, ${boxes} boxes; ${opt.rate} states/s)`);
});

const stop = () => { for (const c of clients) wsClose(c, 1001); server.close(); process.exit(0); };
process.on('SIGINT', stop);
process.on('SIGTERM', stop);

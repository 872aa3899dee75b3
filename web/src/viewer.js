// three.js scene of the twin: the glTF (z-up frame R) under a root rotated
// so that R's z is three's y, ground grid, lights, orbit controls, the
// operator's wrench arrows, limit and contact tinting, the work cell's scene
// (the glTF's node "scene", fixed in R) and WebXR.

import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { VRButton } from 'three/examples/jsm/webxr/VRButton.js';
import { ARButton } from 'three/examples/jsm/webxr/ARButton.js';

export const BACKGROUND = 0x1d2127;
const FORCE_COLOR = 0xffd000;   // yellow
const MOMENT_COLOR = 0x00c8ff;  // cyan
const LOWER_TINT = new THREE.Color(0xff8c00); // orange: at lower limit
const UPPER_TINT = new THREE.Color(0xff1a00); // red: at upper limit
// magenta: in contact (ViewState::bodies_in_contact); wins over a limit tint.
// The desktop view's kContactColour (0.85, 0.1, 0.85).
export const CONTACT_TINT = new THREE.Color(0xd91ad9);
const TINTS = { '-1': LOWER_TINT, 1: UPPER_TINT, contact: CONTACT_TINT };
const FORCE_SCALE = 0.01;       // m per N
const FORCE_MAX_LEN = 0.5;      // m
const FORCE_MIN = 0.5;          // N: hidden below
const MOMENT_SCALE = 0.1;       // m per N m
const MOMENT_MAX_LEN = 0.3;     // m
const MOMENT_MIN = 0.05;        // N m: hidden below
// where the robot base goes in an XR session (local-floor space: y up from
// the floor, user looking along -z): 1 m ahead, on table height
const XR_BASE = new THREE.Vector3(0, 0.7, -1.0);

function makeArrow(color) {
  const a = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.1, color);
  // draw on top of the meshes: the arrow starts inside the end effector
  for (const m of [a.line.material, a.cone.material]) {
    m.depthTest = false;
    m.transparent = true;
  }
  a.renderOrder = 10;
  a.visible = false;
  return a;
}

function setArrow(arrow, origin, vec, scale, maxLen, minMag) {
  const mag = vec.length();
  if (!(mag >= minMag)) {
    arrow.visible = false;
    return;
  }
  const len = Math.min(mag * scale, maxLen);
  arrow.position.copy(origin);
  arrow.setDirection(vec.clone().divideScalar(mag));
  const head = Math.min(0.05, 0.35 * len);
  arrow.setLength(len, head, 0.6 * head);
  arrow.visible = true;
}

export class Viewer {
  constructor(container) {
    this.container = container;
    const renderer = new THREE.WebGLRenderer({ antialias: true });
    renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    renderer.setSize(container.clientWidth, container.clientHeight);
    renderer.xr.enabled = true;
    container.append(renderer.domElement);
    this.renderer = renderer;

    const scene = new THREE.Scene();
    this.background = new THREE.Color(BACKGROUND);
    scene.background = this.background;
    this.scene = scene;

    this.camera = new THREE.PerspectiveCamera(45, container.clientWidth / container.clientHeight, 0.01, 50);
    this.camera.position.set(1.6, 1.2, 1.6);

    scene.add(new THREE.HemisphereLight(0xdde6ff, 0x3a3228, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 2.2);
    sun.position.set(2, 4, 3);
    scene.add(sun);
    const fill = new THREE.DirectionalLight(0xffffff, 0.6);
    fill.position.set(-3, 1.5, -2);
    scene.add(fill);

    // stage: what moves as a whole when an XR session places the robot
    this.stage = new THREE.Group();
    this.stage.name = 'stage';
    scene.add(this.stage);
    this.grid = new THREE.GridHelper(2, 20, 0x667080, 0x3a404a);
    this.stage.add(this.grid);
    // twinRoot is frame R: three is y-up, R is z-up
    this.twinRoot = new THREE.Group();
    this.twinRoot.name = 'R';
    this.twinRoot.rotation.x = -Math.PI / 2;
    this.stage.add(this.twinRoot);
    this.axes = new THREE.AxesHelper(0.15); // R's axes at the base: x red, y green, z blue
    this.twinRoot.add(this.axes);

    this.forceArrow = makeArrow(FORCE_COLOR);
    this.momentArrow = makeArrow(MOMENT_COLOR);
    this.twinRoot.add(this.forceArrow, this.momentArrow);

    this.controls = new OrbitControls(this.camera, renderer.domElement);
    this.controls.enableDamping = true;
    this.controls.target.set(0, 0.4, 0);

    this.bodyNodes = [];   // per model body: the glTF node, or null
    this.bodyMats = [];    // per model body: [{ mat, emissive, intensity, color }]
    this.bodyTint = [];    // per model body: current tint (0, -1, 1 or 'contact')
    this.sceneNode = null; // the glTF's "scene" node (the work cell), or null
    this.meshCount = 0;
    this.framesRendered = 0;
    this.robot = null;

    window.addEventListener('resize', () => this.resize());
    this._setupXR();
  }

  resize() {
    const w = this.container.clientWidth, h = this.container.clientHeight;
    this.camera.aspect = w / h;
    // an overlay covering the left side (the joint panel): move the picture's
    // centre (the orbit target) to the middle of the free part on the right
    const inset = this.insetLeft();
    if (inset > 0 && inset < 0.6 * w) this.camera.setViewOffset(w, h, -inset / 2, 0, w, h);
    else this.camera.clearViewOffset();
    this.camera.updateProjectionMatrix();
    this.renderer.setSize(w, h);
  }

  /** Width in px of what covers the canvas on the left; set by the page. */
  insetLeft() {
    return 0;
  }

  _setupXR() {
    const box = document.getElementById('xr-buttons');
    box.append(
      VRButton.createButton(this.renderer),
      ARButton.createButton(this.renderer, { optionalFeatures: ['local-floor'] }),
    );
    const xr = this.renderer.xr;
    xr.addEventListener('sessionstart', () => {
      const session = xr.getSession();
      const ar = session && session.environmentBlendMode && session.environmentBlendMode !== 'opaque';
      this.stage.position.copy(XR_BASE);
      this.stage.rotation.y = -Math.PI / 2; // R's x axis (robot front) towards the user
      this.grid.visible = !ar;
      this.scene.background = ar ? null : this.background;
    });
    xr.addEventListener('sessionend', () => {
      this.stage.position.set(0, 0, 0);
      this.stage.rotation.y = 0;
      this.grid.visible = true;
      this.scene.background = this.background;
    });
  }

  /** Loads the glTF and finds the body nodes named in model.bodies. Returns warnings. */
  async loadModel(url, bodies) {
    const gltf = await new GLTFLoader().loadAsync(url);
    const root = gltf.scene;
    const warnings = [];
    root.traverse((o) => {
      if (!o.isMesh) return;
      this.meshCount++;
      if (!o.geometry.attributes.normal) o.geometry.computeVertexNormals();
      // own material per mesh, so tinting one body leaves the others alone
      const clone = (m) => {
        const c = m.clone();
        c.side = THREE.DoubleSide;
        return c;
      };
      o.material = Array.isArray(o.material) ? o.material.map(clone) : clone(o.material);
    });
    const sanitize = THREE.PropertyBinding.sanitizeNodeName;
    this.bodyNodes = bodies.map((name) => {
      const node = root.getObjectByName(name) ?? root.getObjectByName(sanitize(name)) ?? null;
      if (!node) warnings.push(`glTF has no node "${name}"`);
      return node;
    });
    this.bodyMats = this.bodyNodes.map((node) => {
      const mats = [];
      node?.traverse((o) => {
        if (!o.isMesh) return;
        for (const m of Array.isArray(o.material) ? o.material : [o.material]) {
          mats.push({
            mat: m,
            emissive: m.emissive ? m.emissive.clone() : null,
            intensity: m.emissiveIntensity ?? 1,
            color: m.color ? m.color.clone() : null,
          });
        }
      });
      return mats;
    });
    this.bodyTint = this.bodyNodes.map(() => 0);
    // the scene node is a child of "twin" (the name alone could match the glTF's own scene)
    const twin = root.getObjectByName('twin');
    this.sceneNode = twin?.children.find((c) => c.name === 'scene') ?? null;
    this.twinRoot.add(root);
    this.robot = root;
    if (this.meshCount === 0) warnings.push('glTF has no meshes');
    return warnings;
  }

  /** Tints body b: 0 (its own colours), -1 / 1 (at a lower / upper limit) or 'contact'. */
  _tintBody(b, side) {
    if (this.bodyTint[b] === side) return;
    this.bodyTint[b] = side;
    const tint = TINTS[side];
    for (const e of this.bodyMats[b] ?? []) {
      if (e.emissive) {
        if (side) {
          e.mat.emissive.copy(tint);
          e.mat.emissiveIntensity = 0.8;
        } else {
          e.mat.emissive.copy(e.emissive);
          e.mat.emissiveIntensity = e.intensity;
        }
        // a glow alone turns a white body pale pink: a contact also colours the surface
        if (e.color) {
          if (side === 'contact') e.mat.color.copy(e.color).lerp(tint, 0.8);
          else e.mat.color.copy(e.color);
        }
      } else if (e.color) {
        // unlit/basic material: tint the colour itself
        if (side) e.mat.color.copy(e.color).lerp(tint, 0.6);
        else e.mat.color.copy(e.color);
      }
    }
  }

  /** Applies one state: body poses, wrench arrows, limit and contact tints. */
  applyState(s) {
    const bodies = Array.isArray(s.bodies) ? s.bodies : [];
    for (let i = 0; i < this.bodyNodes.length && i < bodies.length; i++) {
      const node = this.bodyNodes[i], p = bodies[i];
      if (!node || !Array.isArray(p) || p.length < 7) continue;
      node.position.set(p[0], p[1], p[2]);
      node.quaternion.set(p[4], p[5], p[6], p[3]).normalize(); // [qw,qx,qy,qz] -> three's (x,y,z,w)
    }
    // the body just after joint i is model body i + 1 (body_base is first); bit k of
    // bodies_in_contact is model body k (the base's bit 0 tints the base, never the scene)
    const limit = Array.isArray(s.limit) ? s.limit : [];
    const contact = Number.isInteger(s.bodies_in_contact) ? s.bodies_in_contact : 0;
    for (let k = 0; k < this.bodyNodes.length; k++) {
      const inContact = k < 32 && ((contact >>> k) & 1) === 1;
      const side = k > 0 ? Math.sign(limit[k - 1] || 0) : 0;
      this._tintBody(k, inContact ? 'contact' : side);
    }

    const X = s.X_RE, w = s.wrench_E_R;
    if (Array.isArray(X) && X.length >= 3 && Array.isArray(w) && w.length >= 6) {
      const o = new THREE.Vector3(X[0], X[1], X[2]);
      setArrow(this.forceArrow, o, new THREE.Vector3(w[0], w[1], w[2]), FORCE_SCALE, FORCE_MAX_LEN, FORCE_MIN);
      setArrow(this.momentArrow, o, new THREE.Vector3(w[3], w[4], w[5]), MOMENT_SCALE, MOMENT_MAX_LEN, MOMENT_MIN);
    } else {
      this.forceArrow.visible = this.momentArrow.visible = false;
    }
  }

  /** Points the orbit controls at the robot's bounding box centre. */
  frameRobot() {
    if (!this.robot) return;
    this.stage.updateMatrixWorld(true);
    const box = new THREE.Box3().setFromObject(this.robot);
    if (box.isEmpty()) return;
    const c = box.getCenter(new THREE.Vector3());
    const r = Math.max(box.getSize(new THREE.Vector3()).length() / 2, 0.2);
    const fov = THREE.MathUtils.degToRad(this.camera.fov);
    const dist = (r / Math.sin(fov / 2)) * 1.05;
    // look from the front-right, somewhat above (R: +x front, +z up)
    const dir = new THREE.Vector3(1.0, 0.55, 0.75).normalize();
    this.controls.target.copy(c);
    this.camera.position.copy(c).addScaledVector(dir, dist);
    this.camera.near = dist / 100;
    this.camera.far = dist * 20;
    this.camera.updateProjectionMatrix();
    this.controls.update();
  }

  /** Shows or hides the robot's bodies (the scene stays as it is). */
  setRobotVisible(v) {
    if (!this.robot) return;
    for (const node of this.bodyNodes) if (node) node.visible = v;
  }

  /** Meshes of the work cell (the glTF's "scene" node); 0 without one. */
  sceneMeshCount() {
    let n = 0;
    this.sceneNode?.traverse((o) => {
      if (o.isMesh) n++;
    });
    return n;
  }

  setSceneVisible(v) {
    if (this.sceneNode) this.sceneNode.visible = v;
  }

  /** Starts the render loop; beforeRender() runs once per frame (also in XR). */
  start(beforeRender) {
    this.renderer.setAnimationLoop(() => {
      beforeRender?.();
      if (!this.renderer.xr.isPresenting) this.controls.update();
      this.renderer.render(this.scene, this.camera);
      this.framesRendered++;
    });
  }
}

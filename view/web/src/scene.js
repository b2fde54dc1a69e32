// The 3D view: the boundary surface and the crinkle clip's faces as quads
// with element edges, orbit/pan/zoom, picking, the selection marker and the
// region box. Coordinates are relative to the mesh's origin (the server
// sends float32 offsets from it, so large coordinates keep their digits).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { colourAt, HIGHLIGHT } from './colour.js';

// One set of quads (boundary or cut): 4 own vertices per face, so that each
// face has one flat colour.
class QuadLayer {
  constructor(blob, parent) {
    const { arrays, meta } = blob;
    this.nodeIds = arrays.node_ids;
    this.pos = arrays.positions;
    this.quads = arrays.quads;
    this.faceRow = arrays.face_row;
    this.faceCellMin = arrays.face_cell_min || null;
    this.values = arrays.face_values || null;  // cut faces carry their metric
    this.faces = meta.faces;
    const nf = this.faces;
    const p = new Float32Array(nf * 12);
    for (let f = 0; f < nf; f++) {
      for (let k = 0; k < 4; k++) {
        const v = this.quads[4 * f + k];
        p.set(this.pos.subarray(3 * v, 3 * v + 3), 12 * f + 3 * k);
      }
    }
    this.geometry = new THREE.BufferGeometry();
    this.geometry.setAttribute('position', new THREE.BufferAttribute(p, 3));
    this.colour = new THREE.BufferAttribute(new Uint8Array(nf * 12), 3, true);
    this.geometry.setAttribute('color', this.colour);
    this.lineGeometry = new THREE.BufferGeometry();
    this.lineGeometry.setAttribute('position', this.geometry.getAttribute('position'));
    this.setVisible(null);
    this.geometry.computeBoundingSphere();
    this.lineGeometry.boundingSphere = this.geometry.boundingSphere;
    this.mesh = new THREE.Mesh(this.geometry, new THREE.MeshLambertMaterial({
      vertexColors: true, flatShading: true, side: THREE.DoubleSide,
      polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1,
    }));
    this.lines = new THREE.LineSegments(this.lineGeometry, new THREE.LineBasicMaterial({
      color: 0x161a1f, transparent: true, opacity: 0.6,
    }));
    parent.add(this.mesh, this.lines);
    this.parent = parent;
  }

  // Faces drawn: all, or those for which keep(f) is true.
  setVisible(keep) {
    const nf = this.faces;
    let n = 0;
    const tri = new Uint32Array(nf * 6), seg = new Uint32Array(nf * 8);
    for (let f = 0; f < nf; f++) {
      if (keep && !keep(f)) continue;
      const b = 4 * f;
      tri.set([b, b + 1, b + 2, b, b + 2, b + 3], 6 * n);
      seg.set([b, b + 1, b + 1, b + 2, b + 2, b + 3, b + 3, b], 8 * n);
      n++;
    }
    this.visible = n;
    this.geometry.setIndex(new THREE.BufferAttribute(tri.subarray(0, 6 * n), 1));
    this.lineGeometry.setIndex(new THREE.BufferAttribute(seg.subarray(0, 8 * n), 1));
  }

  // Colours each face by this.values (the metric of its cell, per face).
  colourBy(lo, hi, threshold) {
    const c = this.colour.array, rgb = [0, 0, 0], span = hi - lo || 1, values = this.values;
    if (!values) return;
    for (let f = 0; f < this.faces; f++) {
      const v = values[f];
      if (v < threshold) rgb.splice(0, 3, ...HIGHLIGHT);
      else colourAt((v - lo) / span, rgb);
      for (let k = 0; k < 3; k++) {
        // the renderer takes vertex colours as linear; the map is sRGB
        const b = Math.round(255 * Math.pow(rgb[k], 2.2));
        c[12 * f + k] = c[12 * f + 3 + k] = c[12 * f + 6 + k] = c[12 * f + 9 + k] = b;
      }
    }
    this.colour.needsUpdate = true;
  }

  // Node id and position of the corner of face f nearest to point p.
  nearestNode(f, p) {
    let best = -1, bd = Infinity;
    for (let k = 0; k < 4; k++) {
      const v = this.quads[4 * f + k];
      const d = (this.pos[3 * v] - p.x) ** 2 + (this.pos[3 * v + 1] - p.y) ** 2 + (this.pos[3 * v + 2] - p.z) ** 2;
      if (d < bd) { bd = d; best = v; }
    }
    return { id: this.nodeIds[best], local: new THREE.Vector3().fromArray(this.pos, 3 * best) };
  }

  dispose() {
    this.parent.remove(this.mesh, this.lines);
    this.geometry.dispose();
    this.lineGeometry.dispose();
    this.mesh.material.dispose();
    this.lines.material.dispose();
  }
}

export class View {
  constructor(canvas) {
    this.canvas = canvas;
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setClearColor(0x2b3138);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(35, 1, 0.01, 1000);
    this.camera.up.set(0, 0, 1);
    this.scene.add(this.camera);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x445566, 1.6));
    const head = new THREE.DirectionalLight(0xffffff, 1.9);
    head.position.set(0.3, 0.6, 1);
    this.camera.add(head);
    this.world = new THREE.Group();
    this.scene.add(this.world);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.screenSpacePanning = true;
    this.controls.addEventListener('change', () => this.render());
    this.surface = null;
    this.cut = null;
    this.marker = null;
    this.box = null;
    this.raycaster = new THREE.Raycaster();
    new ResizeObserver(() => this.resize()).observe(canvas.parentElement);
    this.resize();
  }

  resize() {
    const w = this.canvas.clientWidth, h = this.canvas.clientHeight;
    if (!w || !h) return;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.render();
  }

  render() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      this.renderer.render(this.scene, this.camera);
      this.frames = (this.frames || 0) + 1;
    });
  }

  // Renders now (for tests and timings that wait for the frame).
  renderNow() {
    this.renderer.render(this.scene, this.camera);
    this.frames = (this.frames || 0) + 1;
  }

  setSurface(blob) {
    if (this.surface) this.surface.dispose();
    this.surface = new QuadLayer(blob, this.world);
    this.render();
  }

  setCut(blob) {
    if (this.cut) this.cut.dispose();
    this.cut = blob ? new QuadLayer(blob, this.world) : null;
    this.render();
  }

  // Crinkle clip: boundary faces of removed cells go (cellMin >= offset).
  setClip(axis, offset) {
    if (!this.surface) return;
    const m = this.surface.faceCellMin;
    if (axis === null) this.surface.setVisible(null);
    else this.surface.setVisible((f) => m[3 * f + axis] < offset);
    this.render();
  }

  colourBy(lo, hi, threshold) {
    for (const l of [this.surface, this.cut]) if (l) l.colourBy(lo, hi, threshold);
    this.render();
  }

  setEdges(on) {
    for (const l of [this.surface, this.cut]) if (l) l.lines.visible = on;
    this.edges = on;
    this.render();
  }

  fit() {
    if (!this.surface) return;
    const s = this.surface.geometry.boundingSphere;
    const dir = new THREE.Vector3(1.1, -1.7, 1.0).normalize();
    const dist = (s.radius / Math.sin(THREE.MathUtils.degToRad(this.camera.fov / 2))) * 1.08;
    this.camera.position.copy(s.center).addScaledVector(dir, dist);
    this.camera.near = dist / 200;
    this.camera.far = dist * 20;
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(s.center);
    this.controls.update();
    this.radius = s.radius;
    this.render();
  }

  // The node under the pointer: {id, local} or null.
  pick(clientX, clientY) {
    const r = this.canvas.getBoundingClientRect();
    const ndc = new THREE.Vector2(((clientX - r.left) / r.width) * 2 - 1, -((clientY - r.top) / r.height) * 2 + 1);
    this.raycaster.setFromCamera(ndc, this.camera);
    const layers = [this.surface, this.cut].filter((l) => l && l.visible);
    const hits = this.raycaster.intersectObjects(layers.map((l) => l.mesh), false);
    if (!hits.length) return null;
    const h = hits[0];
    const layer = layers.find((l) => l.mesh === h.object);
    return layer.nearestNode(Math.floor(h.face.a / 4), h.point);
  }

  // Screen position (CSS px in the canvas) of a local point.
  toScreen(local) {
    const v = local.clone().project(this.camera);
    return { x: ((v.x + 1) / 2) * this.canvas.clientWidth, y: ((1 - v.y) / 2) * this.canvas.clientHeight, z: v.z };
  }

  showMarker(local) {
    if (this.marker) this.world.remove(this.marker);
    this.marker = null;
    if (local) {
      const r = (this.radius || 1) * 0.018;
      this.marker = new THREE.Mesh(new THREE.SphereGeometry(r, 20, 14),
        new THREE.MeshBasicMaterial({ color: 0x33b5ff, depthTest: false }));
      this.marker.renderOrder = 10;
      this.marker.position.copy(local);
      this.world.add(this.marker);
    }
    this.render();
  }

  showBox(lo, hi) {
    if (this.box) this.world.remove(this.box);
    this.box = null;
    if (lo) {
      this.box = new THREE.Box3Helper(new THREE.Box3(lo, hi), 0x4aa3ff);
      this.world.add(this.box);
    }
    this.render();
  }

  // Bounds (local) of the front-facing visible surface nodes inside a
  // screen rectangle {x0, y0, x1, y1} (CSS px), or null.
  boundsInRect(rect) {
    const box = new THREE.Box3();
    const cam = this.camera.position;
    const p = [0, 1, 2, 3].map(() => new THREE.Vector3());
    const e1 = new THREE.Vector3(), e2 = new THREE.Vector3(), n = new THREE.Vector3();
    for (const l of [this.surface, this.cut]) {
      if (!l) continue;
      const idx = l.geometry.getIndex().array, pos = l.geometry.getAttribute('position').array;
      for (let t = 0; t < idx.length; t += 6) {
        const b = idx[t];
        for (let k = 0; k < 4; k++) p[k].fromArray(pos, 3 * (b + k));
        n.crossVectors(e1.subVectors(p[2], p[0]), e2.subVectors(p[3], p[1]));
        if (n.dot(e1.subVectors(cam, p[0])) <= 0) continue;
        for (let k = 0; k < 4; k++) {
          const s = this.toScreen(p[k]);
          if (s.z < 1 && s.x >= rect.x0 && s.x <= rect.x1 && s.y >= rect.y0 && s.y <= rect.y1) box.expandByPoint(p[k]);
        }
      }
    }
    return box.isEmpty() ? null : box;
  }
}

// The 3-D view (three.js): the reference helix evaluated by core, the flown trajectory of each
// law, and the wind at the shown law's airship as an arrow from it (its length grows with the
// speed). NED coordinates (x north, y east, z down) are shown with "up" as up: (x, y, z) -> (x, -z, y).
import * as THREE from 'three';
import { OrbitControls } from './vendor/three/OrbitControls.js';

const COLORS = { bnftsmc: 0x1f6feb, bsmc: 0xe07b00 };
// The wind arrow's length per m/s, as a share of the view's span (10 m/s: a quarter of the span).
const ARROW_PER_MPS = 0.025;

/** True when a WebGL context can be had (headless runs without a GPU may have none). */
function webglAvailable() {
  try {
    const c = document.createElement('canvas');
    return !!(c.getContext('webgl2') || c.getContext('webgl'));
  } catch {
    return false;
  }
}

export class TrajectoryView {
  constructor(container) {
    this.container = container;
    this.lines = {};
    this.drawn = {};
    this.wind = { visible: false, speed: 0, length: 0, direction: [0, 0, 0] };
    this.enabled = webglAvailable();
    if (!this.enabled) {
      container.textContent =
        'WebGL is not available in this browser: the 3-D view is off (plots and metrics still run).';
      return;
    }
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setSize(container.clientWidth || 900, container.clientHeight || 380);
    this.renderer.setClearColor(0xf6f7fb);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(
      45,
      (container.clientWidth || 900) / (container.clientHeight || 380),
      1,
      1e5,
    );
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.scene.add(new THREE.AmbientLight(0xffffff, 1));
    // The canvas follows its container (the page's grid sizes it), on the next frame: resizing
    // inside the observer's callback would be a ResizeObserver loop.
    new ResizeObserver(() => requestAnimationFrame(() => this.resize())).observe(container);
  }

  resize() {
    const w = this.container.clientWidth,
      h = this.container.clientHeight;
    if (w === 0 || h === 0) return;
    const size = this.renderer.getSize(new THREE.Vector2());
    if (size.x === w && size.y === h) return;
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.render();
  }

  /** Starts a new run: reference path (Float64Array x,y,z,...), capacity points per law. */
  reset(referencePath, start, capacity, laws) {
    if (!this.enabled) return;
    this.scene.clear();
    this.scene.add(new THREE.AmbientLight(0xffffff, 1));
    const pts = [];
    for (let i = 0; i < referencePath.length; i += 3)
      pts.push([referencePath[i], referencePath[i + 1], referencePath[i + 2]]);
    pts.push(start);
    // Centre on the reference so that kilometres of altitude do not lose float precision.
    const lo = [0, 1, 2].map((k) => Math.min(...pts.map((p) => p[k])));
    const hi = [0, 1, 2].map((k) => Math.max(...pts.map((p) => p[k])));
    this.centre = lo.map((l, k) => (l + hi[k]) / 2);
    const refGeom = new THREE.BufferGeometry().setFromPoints(pts.slice(0, -1).map((p) => this.toScene(p)));
    const ref = new THREE.Line(refGeom, new THREE.LineDashedMaterial({ color: 0x888888, dashSize: 8, gapSize: 6 }));
    ref.computeLineDistances();
    this.scene.add(ref);
    this.markers = {};
    for (const law of laws) {
      const geom = new THREE.BufferGeometry();
      geom.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * capacity), 3));
      geom.setDrawRange(0, 0);
      this.lines[law] = geom;
      this.drawn[law] = 0;
      this.scene.add(new THREE.Line(geom, new THREE.LineBasicMaterial({ color: COLORS[law] })));
      const marker = new THREE.Mesh(
        new THREE.SphereGeometry(4, 12, 8),
        new THREE.MeshBasicMaterial({ color: COLORS[law] }),
      );
      this.markers[law] = marker;
      this.scene.add(marker);
    }
    const span = Math.max(...hi.map((h, k) => h - lo[k]), 50);
    this.span = span;
    this.arrow = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 1, 0x2da44e);
    this.arrow.visible = false;
    this.wind = { visible: false, speed: 0, length: 0, direction: [0, 0, 0] };
    this.scene.add(this.arrow);
    // A horizontal grid under the path for depth, and the camera looking at the path from above-side.
    const grid = new THREE.GridHelper(span * 1.4, 14, 0xc8ccd8, 0xdde0ea);
    grid.position.y = -(hi[2] - lo[2]) / 2 - span * 0.05;
    this.scene.add(grid);
    this.camera.position.set(span * 0.35, span * 0.45, span * 0.75);
    this.controls.target.set(0, 0, 0);
    this.controls.update();
  }

  toScene(p) {
    const c = this.centre;
    return new THREE.Vector3(p[0] - c[0], -(p[2] - c[2]), p[1] - c[1]);
  }

  /** Appends the new points of a law's Trace (columns x, y, z). */
  update(law, trace) {
    if (!this.enabled || !this.lines[law]) return;
    const geom = this.lines[law];
    const pos = geom.attributes.position;
    const [x, y, z] = [trace.view('x'), trace.view('y'), trace.view('z')];
    const c = this.centre;
    const n = Math.min(x.length, pos.count);
    for (let i = this.drawn[law]; i < n; i++) pos.setXYZ(i, x[i] - c[0], -(z[i] - c[2]), y[i] - c[1]);
    if (n > this.drawn[law]) {
      pos.needsUpdate = true;
      geom.setDrawRange(0, n);
      this.markers[law].position.set(x[n - 1] - c[0], -(z[n - 1] - c[2]), y[n - 1] - c[1]);
      this.drawn[law] = n;
    }
  }

  /** The wind w (NED, m/s) at the airship's position p (NED), or none (null). */
  showWind(w, p) {
    if (!this.enabled || !this.arrow) return;
    const speed = w ? Math.hypot(...w) : 0;
    if (!(speed > 0)) {
      this.arrow.visible = false;
      this.wind = { visible: false, speed: 0, length: 0, direction: [0, 0, 0] };
      return;
    }
    const length = ARROW_PER_MPS * this.span * speed;
    const dir = new THREE.Vector3(w[0], -w[2], w[1]).normalize();
    this.arrow.position.copy(this.toScene(p));
    this.arrow.setDirection(dir);
    this.arrow.setLength(length, Math.min(length * 0.3, this.span * 0.05), Math.min(length * 0.15, this.span * 0.025));
    this.arrow.visible = true;
    this.wind = { visible: true, speed, length, direction: w.map((x) => x / speed) };
  }

  /** The arrow as drawn (the test checks it follows the wind). */
  windArrow() {
    return { ...this.wind, span: this.span ?? 0 };
  }

  render() {
    if (this.enabled) this.renderer.render(this.scene, this.camera);
  }

  /** Points drawn per law (the test checks the trajectories grew). */
  pointCounts() {
    return { ...this.drawn };
  }
}

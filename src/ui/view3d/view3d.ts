import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { compose, type Pose2 } from '../../core/pose.js';
import type { Scene } from '../../scene/types.js';
import { gridToRgba } from '../layers/occupancy-grid.js';
import type { RunState } from '../run/run-state.js';
import { webglProblem } from './webgl-support.js';

export interface View3D {
  update(scene: Scene, run: RunState, mapToWorld: Pose2): void;
  setActive(on: boolean): void;
  setFollow(on: boolean): void;
}

/** Wall height and thickness [m]: a room's walls, thick enough to read from above. */
const WALL_HEIGHT = 0.5;
const WALL_THICKNESS = 0.05;
/** LDS height above the floor [m] (the scan points float at the sensor's height). */
const LDS_HEIGHT = 0.12;
/** Trajectory heights [m]: the estimate just above the truth, both above the grid, so all three show. */
const EST_LINE_Z = 0.03;
const TRUE_LINE_Z = 0.02;
/** The follow camera sits this far behind the robot and this high [m]: the robot and what is ahead in view. */
const FOLLOW_BACK_M = 2.2;
const FOLLOW_HEIGHT_M = 1.6;

/** Shown instead of the 3D view when WebGL is missing; the 2D view is unaffected. */
class NoWebGl implements View3D {
  constructor(host: HTMLElement, why: string) {
    host.replaceChildren();
    const p = document.createElement('p');
    p.className = 'no-webgl';
    p.setAttribute('role', 'alert');
    p.textContent = `The 3D view needs WebGL: ${why}. The 2D view works as usual.`;
    host.appendChild(p);
  }
  update(): void {}
  setActive(): void {}
  setFollow(): void {}
}

/**
 * The three.js view: walls extruded, the robot, the latest scan, the occupancy grid on the
 * floor and the trajectories. World frame is z-up, so scene coordinates map straight across.
 */
class ThreeView implements View3D {
  private readonly renderer: THREE.WebGLRenderer;
  private readonly scene3 = new THREE.Scene();
  private readonly camera = new THREE.PerspectiveCamera(50, 1, 0.05, 500);
  private readonly controls: OrbitControls;
  private readonly walls = new THREE.Group();
  private readonly mapGroup = new THREE.Group();
  private readonly robot = new THREE.Group();
  private readonly points: THREE.Points;
  private readonly estLine: THREE.Line;
  private readonly trueLine: THREE.Line;
  private gridMesh: THREE.Mesh | null = null;
  private wallsKey: unknown = null;
  private gridVersion = -1;
  private runVersion = -1;
  private active = false;
  private follow = false;
  private dirty = true;
  private fitted = false;

  constructor(private readonly host: HTMLElement) {
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setClearColor(0xeef1f5);
    host.replaceChildren(this.renderer.domElement);
    this.renderer.domElement.setAttribute('aria-label', '3D scene');
    this.camera.up.set(0, 0, 1);
    this.camera.position.set(-4, -6, 7);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => (this.dirty = true));
    this.scene3.add(new THREE.HemisphereLight(0xffffff, 0x8899aa, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.4);
    sun.position.set(3, -5, 10);
    this.scene3.add(sun);
    this.scene3.add(this.walls, this.mapGroup, this.robot);

    // A unit-radius body with its nose (x, forward) and LDS turret, scaled in x and y to the
    // scene's bodyRadius each frame; heights [m] are the real robot's, roughly.
    const body = new THREE.Mesh(new THREE.CylinderGeometry(1, 1, 0.1, 32), new THREE.MeshStandardMaterial({ color: 0x2f9e44 }));
    body.rotation.x = Math.PI / 2;
    body.position.z = 0.05;
    body.name = 'body';
    const nose = new THREE.Mesh(new THREE.BoxGeometry(1.3, 0.12, 0.04), new THREE.MeshStandardMaterial({ color: 0xe03131 }));
    nose.position.set(0.65, 0, 0.12);
    const lds = new THREE.Mesh(new THREE.CylinderGeometry(0.3, 0.3, 0.1, 24), new THREE.MeshStandardMaterial({ color: 0x1f2a37 }));
    lds.rotation.x = Math.PI / 2;
    lds.position.z = 0.14;
    this.robot.add(body, nose, lds);

    const pg = new THREE.BufferGeometry();
    pg.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * 1024), 3));
    this.points = new THREE.Points(pg, new THREE.PointsMaterial({ color: 0xe03131, size: 0.05 }));
    this.scene3.add(this.points);
    const line = (color: number): THREE.Line => {
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * 4096), 3));
      g.setDrawRange(0, 0);
      return new THREE.Line(g, new THREE.LineBasicMaterial({ color }));
    };
    this.estLine = line(0x1971c2);
    this.trueLine = line(0x2f9e44);
    this.mapGroup.add(this.estLine);
    this.scene3.add(this.trueLine);
    new ResizeObserver(() => this.resize()).observe(host);
    this.resize();
  }

  private resize(): void {
    const w = Math.max(1, this.host.clientWidth);
    const h = Math.max(1, this.host.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.dirty = true;
  }

  setActive(on: boolean): void {
    this.active = on;
    if (on) {
      this.resize();
      this.dirty = true;
    }
  }

  setFollow(on: boolean): void {
    this.follow = on;
    this.controls.enabled = !on;
    // Place the camera now, not at the next frame from the worker (there may be none: paused).
    this.runVersion = -1;
    this.dirty = true;
  }

  private buildWalls(scene: Scene): void {
    for (const c of [...this.walls.children]) {
      this.walls.remove(c);
      (c as THREE.Mesh).geometry.dispose();
    }
    const mat = new THREE.MeshStandardMaterial({ color: 0x8d99ae });
    for (const [x1, y1, x2, y2] of scene.walls) {
      const len = Math.hypot(x2 - x1, y2 - y1);
      const m = new THREE.Mesh(new THREE.BoxGeometry(len + WALL_THICKNESS, WALL_THICKNESS, WALL_HEIGHT), mat);
      m.position.set((x1 + x2) / 2, (y1 + y2) / 2, WALL_HEIGHT / 2);
      m.rotation.z = Math.atan2(y2 - y1, x2 - x1);
      this.walls.add(m);
    }
    if (!this.fitted) this.fitCamera(scene);
  }

  private fitCamera(scene: Scene): void {
    const box = new THREE.Box3();
    for (const w of scene.walls) {
      box.expandByPoint(new THREE.Vector3(w[0], w[1], 0));
      box.expandByPoint(new THREE.Vector3(w[2], w[3], 0));
    }
    box.expandByPoint(new THREE.Vector3(scene.start.x, scene.start.y, 0));
    const c = box.getCenter(new THREE.Vector3());
    // From the south, a little west, looking down at about 45°; at least a 4 m view for tiny scenes.
    const size = Math.max(4, box.getSize(new THREE.Vector3()).length());
    this.controls.target.copy(c);
    this.camera.position.set(c.x - size * 0.15, c.y - size * 0.75, size * 0.7);
    this.controls.update();
    this.fitted = scene.walls.length > 0;
  }

  private buildGrid(run: RunState): void {
    const g = run.grid;
    if (this.gridMesh) {
      this.mapGroup.remove(this.gridMesh);
      this.gridMesh.geometry.dispose();
      const mat = this.gridMesh.material as THREE.MeshBasicMaterial;
      mat.map?.dispose();
      mat.dispose();
      this.gridMesh = null;
    }
    if (!g || g.width === 0 || g.height === 0) return;
    const rgba = gridToRgba(g);
    // The texture's first row is the bottom of the plane in three.js: flip back (gridToRgba puts the top row first).
    const tex = new THREE.DataTexture(rgba, g.width, g.height, THREE.RGBAFormat);
    tex.flipY = false;
    tex.magFilter = THREE.NearestFilter;
    tex.needsUpdate = true;
    const w = g.width * g.resolution;
    const h = g.height * g.resolution;
    const mesh = new THREE.Mesh(new THREE.PlaneGeometry(w, h), new THREE.MeshBasicMaterial({ map: tex, transparent: true }));
    // PlaneGeometry's UV v=1 is its top edge, and DataTexture row 0 is v=0: rotate the plane by
    // flipping y so the image's first (top) row lands at the largest y.
    mesh.scale.y = -1;
    mesh.position.set(g.originX + w / 2, g.originY + h / 2, 0.002);
    this.gridMesh = mesh;
    this.mapGroup.add(mesh);
  }

  update(scene: Scene, run: RunState, mapToWorld: Pose2): void {
    if (!this.active) return;
    if (scene.walls !== this.wallsKey) {
      this.wallsKey = scene.walls;
      this.buildWalls(scene);
      this.dirty = true;
    }
    if (run.gridVersion !== this.gridVersion) {
      this.gridVersion = run.gridVersion;
      this.buildGrid(run);
      this.dirty = true;
    }
    this.mapGroup.position.set(mapToWorld.x, mapToWorld.y, 0);
    this.mapGroup.rotation.z = mapToWorld.theta;
    if (run.version !== this.runVersion) {
      this.runVersion = run.version;
      this.dirty = true;
      const pose = run.truePose ?? (run.estPose ? compose(mapToWorld, run.estPose) : scene.start);
      const r = scene.robot.bodyRadius;
      this.robot.position.set(pose.x, pose.y, 0);
      this.robot.rotation.z = pose.theta;
      this.robot.scale.set(r, r, 1);
      this.updatePoints(run, pose);
      this.updateLine(this.estLine, run.est.view(), EST_LINE_Z);
      this.updateLine(this.trueLine, run.truth.view(), TRUE_LINE_Z);
      if (this.follow) {
        const back = FOLLOW_BACK_M;
        this.camera.position.set(pose.x - back * Math.cos(pose.theta), pose.y - back * Math.sin(pose.theta), FOLLOW_HEIGHT_M);
        this.controls.target.set(pose.x, pose.y, 0.1);
        this.camera.lookAt(this.controls.target);
      }
    }
    if (this.dirty) {
      this.dirty = false;
      this.renderer.render(this.scene3, this.camera);
    }
  }

  private updatePoints(run: RunState, pose: Pose2): void {
    const scan = run.scan;
    const g = this.points.geometry;
    let attr = g.getAttribute('position') as THREE.BufferAttribute;
    if (!scan) {
      g.setDrawRange(0, 0);
      return;
    }
    if (attr.count < scan.ranges.length) {
      attr = new THREE.BufferAttribute(new Float32Array(3 * scan.ranges.length), 3);
      g.setAttribute('position', attr);
    }
    const a = attr.array as Float32Array;
    const c = Math.cos(pose.theta);
    const s = Math.sin(pose.theta);
    let k = 0;
    for (let i = 0; i < scan.ranges.length; i++) {
      const rr = scan.ranges[i]!;
      if (!Number.isFinite(rr)) continue;
      const ang = scan.angleMin + i * scan.angleIncrement;
      const lx = rr * Math.cos(ang);
      const ly = rr * Math.sin(ang);
      a[3 * k] = pose.x + c * lx - s * ly;
      a[3 * k + 1] = pose.y + s * lx + c * ly;
      a[3 * k + 2] = LDS_HEIGHT;
      k++;
    }
    attr.needsUpdate = true;
    g.setDrawRange(0, k);
    g.computeBoundingSphere();
  }

  private updateLine(line: THREE.Line, xyTheta: Float64Array, z: number): void {
    const n = Math.floor(xyTheta.length / 3);
    const g = line.geometry;
    let attr = g.getAttribute('position') as THREE.BufferAttribute;
    if (attr.count < n) {
      attr = new THREE.BufferAttribute(new Float32Array(3 * Math.max(n, 2 * attr.count)), 3);
      g.setAttribute('position', attr);
    }
    const a = attr.array as Float32Array;
    for (let i = 0; i < n; i++) {
      a[3 * i] = xyTheta[3 * i]!;
      a[3 * i + 1] = xyTheta[3 * i + 1]!;
      a[3 * i + 2] = z;
    }
    attr.needsUpdate = true;
    g.setDrawRange(0, n);
    g.computeBoundingSphere();
  }
}

/** The 3D view, or a message saying why there is none (no WebGL). */
export function createView3D(host: HTMLElement): View3D {
  const why = webglProblem();
  if (why) return new NoWebGl(host, why);
  try {
    return new ThreeView(host);
  } catch (e) {
    return new NoWebGl(host, `WebGL failed to start (${(e as Error).message})`);
  }
}

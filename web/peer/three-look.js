// The three.js side of the materials comparison (web/tests/files.test.mjs): the same file through
// GLTFLoader and MeshStandardMaterial, lit the way physcam lights it — the same sky and ground as
// an environment (equirectangular, PMREM-filtered), the same sun — and seen from physcam's camera
// (`?scene=URL&eye=x,y,z&q=w,x,y,z&fov=rad`), so what differs is the shading alone.
// Keep SUN, SKY and the light direction equal to shaders/scene.wgsl and render.rs.
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';

const SUN = 2.5;
const SKY = 0.6;
const LIGHT = [0.45, 0.8, 0.35];

// shaders/common.wgsl `sky_color`, linear.
function sky(x, y, z) {
  const up = Math.max(-1, Math.min(1, y));
  const horizon = [0.74, 0.80, 0.86]; const zenith = [0.28, 0.45, 0.72]; const below = [0.42, 0.44, 0.44];
  const mix = (a, b, t) => a.map((v, i) => v + (b[i] - v) * t);
  return up >= 0 ? mix(horizon, zenith, Math.pow(Math.max(up, 0), 0.6)) : mix(horizon, below, Math.min(1, -up * 4));
}

const q = new URLSearchParams(location.search);
const canvas = document.getElementById('c');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true });
renderer.setPixelRatio(1);
renderer.setSize(window.innerWidth, window.innerHeight, false);
const scene = new THREE.Scene();
const [w, h] = [256, 128];
const data = new Float32Array(w * h * 4);
for (let j = 0; j < h; j++) {
  const theta = Math.PI * (1 - (j + 0.5) / h); // row 0 is v = 0: the nadir
  for (let i = 0; i < w; i++) {
    const phi = 2 * Math.PI * (i + 0.5) / w;
    const c = sky(Math.sin(theta) * Math.sin(phi), Math.cos(theta), Math.sin(theta) * Math.cos(phi));
    data.set([...c, 1], (j * w + i) * 4);
  }
}
const equirect = new THREE.DataTexture(data, w, h, THREE.RGBAFormat, THREE.FloatType);
equirect.mapping = THREE.EquirectangularReflectionMapping;
equirect.colorSpace = THREE.LinearSRGBColorSpace;
equirect.magFilter = THREE.LinearFilter;
equirect.needsUpdate = true;
const pmrem = new THREE.PMREMGenerator(renderer);
scene.environment = pmrem.fromEquirectangular(equirect).texture;
scene.environmentIntensity = SKY;
scene.background = equirect;
const sun = new THREE.DirectionalLight(0xffffff, SUN);
sun.position.set(...LIGHT);
scene.add(sun);
const [ex, ey, ez] = (q.get('eye') || '0,1.6,6.5').split(',').map(Number);
const [qw, qx, qy, qz] = (q.get('q') || '1,0,0,0').split(',').map(Number);
const camera = new THREE.PerspectiveCamera(Number(q.get('fov') || 1) * 180 / Math.PI, window.innerWidth / window.innerHeight, 0.01, 500);
camera.position.set(ex, ey, ez);
camera.quaternion.set(qx, qy, qz, qw);
window.peer = {};
new GLTFLoader().load(q.get('scene'), (gltf) => {
  scene.add(gltf.scene);
  renderer.render(scene, camera);
  requestAnimationFrame(() => { renderer.render(scene, camera); window.peer.ready = true; });
}, undefined, (e) => { window.peer.error = String(e && e.message || e); });

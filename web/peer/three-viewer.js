// The peer `cargo xtask measure` compares physcam with: the plain three.js way to show a glTF
// (GLTFLoader, OrbitControls, a hemisphere and a directional light), built with esbuild. It opens
// `?scene=URL` and sets `window.peer = {firstFrame, frameMs, triangles}`: navigation → the first
// frame showing the model, and the median CPU time of a frame (controls + render) over 300 frames.
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

const canvas = document.getElementById('c');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: false });
renderer.setPixelRatio(window.devicePixelRatio);
renderer.setSize(window.innerWidth, window.innerHeight, false);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xb8d0e8);
scene.add(new THREE.HemisphereLight(0xddeeff, 0x556644, 1.2));
const sun = new THREE.DirectionalLight(0xffffff, 2.0);
sun.position.set(3, 8, 4);
scene.add(sun);
const camera = new THREE.PerspectiveCamera(57, window.innerWidth / window.innerHeight, 0.01, 5000);
const controls = new OrbitControls(camera, canvas);
window.peer = {};

const url = new URLSearchParams(location.search).get('scene');
new GLTFLoader().load(url, (gltf) => {
  scene.add(gltf.scene);
  const box = new THREE.Box3().setFromObject(gltf.scene);
  const size = box.getSize(new THREE.Vector3()).length();
  const centre = box.getCenter(new THREE.Vector3());
  camera.position.copy(centre).add(new THREE.Vector3(0, 0.35, 1).normalize().multiplyScalar(size));
  camera.near = size / 1000;
  camera.far = size * 50;
  camera.updateProjectionMatrix();
  controls.target.copy(centre);
  let triangles = 0;
  gltf.scene.traverse((o) => { if (o.isMesh) triangles += (o.geometry.index ? o.geometry.index.count : o.geometry.attributes.position.count) / 3; });
  window.peer.triangles = triangles;
  const times = [];
  const frame = () => {
    const t0 = performance.now();
    controls.update();
    renderer.render(scene, camera);
    times.push(performance.now() - t0);
    if (window.peer.firstFrame === undefined) window.peer.firstFrame = performance.now();
    if (times.length === 320) {
      const sorted = times.slice(20).sort((a, b) => a - b);
      window.peer.frameMs = sorted[sorted.length >> 1];
    }
    requestAnimationFrame(frame);
  };
  requestAnimationFrame(frame);
}, undefined, (e) => { window.peer.error = String(e && e.message || e); });

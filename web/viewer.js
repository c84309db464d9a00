// The varteng viewer: plays /model.glb with three.js (GLTFLoader + AnimationMixer), with the list
// of animations and a timeline scrubber. Served by `varteng view FILE.glb` on 127.0.0.1.
import * as THREE from "three";
import { GLTFLoader } from "three/addons/loaders/GLTFLoader.js";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";

const view = document.getElementById("view");
const status = document.getElementById("status");
const select = document.getElementById("anims");
const slider = document.getElementById("time");
const clockText = document.getElementById("clock");
const playButton = document.getElementById("play");

const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
view.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xd0d5dd);
scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 2.0);
sun.position.set(2, 4, 3);
scene.add(sun);
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1000);
const controls = new OrbitControls(camera, renderer.domElement);

let mixer = null;
let action = null;
let clips = [];
let playing = true;
const clock = new THREE.Clock();

function resize() {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h, false);
  renderer.domElement.style.width = "100%";
  renderer.domElement.style.height = "100%";
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
}
window.addEventListener("resize", resize);

function frame(root) {
  const box = new THREE.Box3().setFromObject(root);
  const size = box.getSize(new THREE.Vector3()).length() || 1;
  const centre = box.getCenter(new THREE.Vector3());
  const grid = new THREE.GridHelper(size * 3, 20, 0x888888, 0xaaaaaa);
  grid.position.y = box.min.y;
  scene.add(grid);
  camera.position.copy(centre).add(new THREE.Vector3(size * 0.8, size * 0.45, size * 1.7));
  camera.near = size / 100; camera.far = size * 100; camera.updateProjectionMatrix();
  controls.target.copy(centre);
  controls.update();
}

function choose(i) {
  if (!mixer || !clips[i]) return;
  mixer.stopAllAction();
  action = mixer.clipAction(clips[i]);
  action.play();
  slider.max = String(clips[i].duration || 1);
  slider.value = "0";
  mixer.setTime(0);
}

select.addEventListener("change", () => choose(Number(select.value)));
playButton.addEventListener("click", () => { playing = !playing; playButton.textContent = playing ? "Pause" : "Play"; });
slider.addEventListener("input", () => {
  playing = false; playButton.textContent = "Play";
  if (mixer) mixer.setTime(Number(slider.value));
});

new GLTFLoader().load("/model.glb", (gltf) => {
  scene.add(gltf.scene);
  frame(gltf.scene);
  clips = gltf.animations;
  mixer = new THREE.AnimationMixer(gltf.scene);
  clips.forEach((c, i) => select.add(new Option(c.name || `animation ${i}`, String(i))));
  select.disabled = clips.length === 0;
  if (clips.length) choose(0);
  status.textContent = `${clips.length} animation${clips.length === 1 ? "" : "s"}`;
  document.body.dataset.loaded = "true";
}, undefined, (err) => { status.textContent = `cannot load: ${err.message || err}`; document.body.dataset.loaded = "error"; });

function tick() {
  requestAnimationFrame(tick);
  const dt = clock.getDelta();
  if (mixer && action && playing) {
    mixer.update(dt);
    const d = action.getClip().duration || 1;
    slider.value = String(action.time % d);
  }
  clockText.textContent = `${Number(slider.value).toFixed(2)} s`;
  renderer.render(scene, camera);
}
resize();
tick();

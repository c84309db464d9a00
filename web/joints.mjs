// Loads a .glb with three.js's GLTFLoader (in Node, no browser), plays one animation with an
// AnimationMixer and prints the world position of every named node at the given times as JSON:
// {"names": [...], "positions": [[[x, y, z], ...] per time]}.
// Usage: node joints.mjs FILE.glb ANIMATION_INDEX T1 T2 ...
import { readFile } from "node:fs/promises";
import * as THREE from "three";
import { GLTFLoader } from "three/examples/jsm/loaders/GLTFLoader.js";

const [file, animArg, ...timeArgs] = process.argv.slice(2);
const data = await readFile(file);
const buf = data.buffer.slice(data.byteOffset, data.byteOffset + data.byteLength);
const gltf = await new Promise((resolve, reject) => new GLTFLoader().parse(buf, "", resolve, reject));
const root = gltf.scene;
const clip = gltf.animations[Number(animArg)];
const mixer = new THREE.AnimationMixer(root);
const action = mixer.clipAction(clip);
action.play();
const nodes = [];
root.traverse((o) => { if (o.name && !o.isMesh && !o.isSkinnedMesh) nodes.push(o); });
const out = { names: nodes.map((o) => o.name), positions: [] };
for (const t of timeArgs.map(Number)) {
  mixer.setTime(t);
  root.updateMatrixWorld(true);
  const v = new THREE.Vector3();
  out.positions.push(nodes.map((o) => o.getWorldPosition(v).toArray()));
}
process.stdout.write(JSON.stringify(out));

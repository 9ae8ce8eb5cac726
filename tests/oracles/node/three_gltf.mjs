// The glTF oracle: three.js's GLTFLoader and AnimationMixer play an animation of a .glb/.gltf file
// and report every node's local translation, rotation (x, y, z, w), scale and morph weights at the
// given times.  Usage: node three_gltf.mjs FILE ANIMATION_INDEX < times.json > values.json
import { readFileSync } from "node:fs";
import { dirname, resolve } from "node:path";
import * as THREE from "three";
import { GLTFLoader } from "three/examples/jsm/loaders/GLTFLoader.js";

// Node has no ProgressEvent, which three.js's FileLoader sends while it reads data: URIs
globalThis.ProgressEvent ??= class ProgressEvent extends Event {
  constructor(type, init = {}) { super(type); Object.assign(this, init); }
};

const [file, index] = process.argv.slice(2);
const times = JSON.parse(readFileSync(0, "utf8"));
const data = readFileSync(file);
const buffer = data.buffer.slice(data.byteOffset, data.byteOffset + data.byteLength);
const loader = new GLTFLoader();
loader.parse(buffer, dirname(resolve(file)) + "/", (gltf) => {
  const clip = gltf.animations[Number(index)];
  const mixer = new THREE.AnimationMixer(gltf.scene);
  const action = mixer.clipAction(clip);
  action.setLoop(THREE.LoopOnce); // otherwise the clip's last time wraps to its first
  action.clampWhenFinished = true;
  action.play();
  const nodes = {};
  for (const [object, assoc] of gltf.parser.associations) {
    if (assoc && assoc.nodes !== undefined && object.isObject3D) {
      nodes[assoc.nodes] = { object, translation: [], rotation: [], scale: [], weights: [] };
    }
  }
  for (const t of times) {
    action.reset().play(); // a clamped, finished action stays paused: start it again for each time
    mixer.setTime(t);
    for (const n of Object.values(nodes)) {
      const o = n.object;
      n.translation.push(o.position.toArray());
      n.rotation.push(o.quaternion.toArray());
      n.scale.push(o.scale.toArray());
      const mesh = o.morphTargetInfluences ? o : o.children.find((c) => c.morphTargetInfluences);
      n.weights.push(mesh && mesh.morphTargetInfluences ? Array.from(mesh.morphTargetInfluences) : []);
    }
  }
  const out = {};
  for (const [k, n] of Object.entries(nodes)) {
    out[k] = { translation: n.translation, rotation: n.rotation, scale: n.scale, weights: n.weights };
  }
  process.stdout.write(JSON.stringify({ duration: clip.duration, nodes: out }));
}, (err) => {
  process.stderr.write(String(err && err.message || err) + "\n");
  process.exit(1);
});

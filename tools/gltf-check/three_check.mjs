// Loads a crowd .glb/.gltf written by `troupe crowd export --gltf` with
// three.js's GLTFLoader (Node, no browser) and checks it against the scene:
// every exported character's root joint at the middle of its life is at its
// path point (glTF x, z = ground x, y), and its root node is hidden
// (scale 0) one frame before its first frame and after its last.
//   node three_check.mjs CROWD.glb SCENE.json
import fs from 'node:fs';
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';

const [file, sceneFile] = process.argv.slice(2);
if (!file || !sceneFile) {
  console.error('usage: node three_check.mjs CROWD.glb SCENE.json');
  process.exit(2);
}
const bytes = fs.readFileSync(file);
const scene = JSON.parse(fs.readFileSync(sceneFile, 'utf8'));
new GLTFLoader().parse(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength), '', (gltf) => {
  const mixer = new THREE.AnimationMixer(gltf.scene);
  for (const clip of gltf.animations) mixer.clipAction(clip).play();
  const { first_frame: first, fps } = gltf.parser.json.extras;
  const at = (t) => { mixer.setTime(t); gltf.scene.updateMatrixWorld(true); };
  const p = new THREE.Vector3();
  // The node's world scale as the length of its world matrix's first
  // column (Matrix4.decompose reports 1 for a singular matrix).
  const scale = (node) => { const e = node.matrixWorld.elements; return Math.hypot(e[0], e[1], e[2]); };
  let characters = 0, worst = 0, visibility_errors = 0;
  for (const ch of scene.characters) {
    const node = gltf.scene.getObjectByName(`character_${ch.id}`);
    if (!node) continue;
    ++characters;
    let root = null;
    node.traverse((o) => { if (!root && o.isBone) root = o; });
    const k = Math.floor(ch.path.length / 2);
    at((ch.start_frame + k - first) / fps);
    root.getWorldPosition(p);
    worst = Math.max(worst, Math.hypot(p.x - ch.path[k][0], p.z - ch.path[k][1]));
    if (Math.abs(scale(node) - 1) > 1e-6) ++visibility_errors;
    // Half a frame before its first frame and after its last (a STEP key sits on the frame itself).
    const before = (ch.start_frame - 0.5 - first) / fps, after = (ch.start_frame + ch.path.length + 0.5 - first) / fps;
    const end = Math.max(...gltf.animations.map((c) => c.duration));
    for (const t of [before, after]) {
      if (t < 0 || t > end) continue;
      at(t);
      if (scale(node) > 1e-6) ++visibility_errors;
    }
  }
  console.log(`three.js r${THREE.REVISION}: ${file}: ${characters} characters, ${gltf.animations.length} animation(s); ` +
              `root joint vs path at mid-life: largest distance ${(100 * worst).toFixed(3)} cm; ` +
              `visibility errors: ${visibility_errors}`);
  process.exit(characters > 0 && worst < 1e-3 && visibility_errors === 0 ? 0 : 1);
}, (e) => { console.error(`three.js could not load ${file}: ${e}`); process.exit(1); });

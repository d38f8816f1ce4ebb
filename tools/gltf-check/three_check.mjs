// Loads a crowd .glb/.gltf written by `troupe crowd export --gltf` with
// three.js's GLTFLoader (Node, no browser) and checks it against the scene:
// every exported character has a skinned body; its root joint at the middle
// of its life is at its path point (glTF x, z = scene x, −y); its root node
// is hidden (scale 0) half a frame before its first frame and after its
// last; and the box a viewer frames (Box3.setFromObject of the loaded
// scene, which for a skinned mesh is the box of its posed vertices) equals
// the scene's extent within a body's size: as loaded (every character in
// its first pose on its first path point) against the first path points,
// and at the middle of the animation against the path points of the
// characters alive then and the first path points of the others (where a
// hidden body shrinks to).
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
  // The framed box against the extent of ground points [x, y] (scene
  // metres): each side of the box within `body` m outside the points'
  // extent (and not inside it), the height that of a person standing.
  const body = 1.0, eps = 1e-3;
  const framed = (what, points) => {
    gltf.scene.updateMatrixWorld(true);
    gltf.scene.traverse((o) => { if (o.isSkinnedMesh) o.computeBoundingBox(); });
    const box = new THREE.Box3().setFromObject(gltf.scene);
    const lo = [Math.min(...points.map((p) => p[0])), Math.min(...points.map((p) => -p[1]))];
    const hi = [Math.max(...points.map((p) => p[0])), Math.max(...points.map((p) => -p[1]))];
    const ok = !box.isEmpty() && lo[0] - body <= box.min.x && box.min.x <= lo[0] + eps && hi[0] - eps <= box.max.x &&
               box.max.x <= hi[0] + body && lo[1] - body <= box.min.z && box.min.z <= lo[1] + eps &&
               hi[1] - eps <= box.max.z && box.max.z <= hi[1] + body && Math.abs(box.min.y) <= 0.2 &&
               box.max.y >= 1.3 && box.max.y <= 2.2;
    const f = (v) => v.toFixed(2);
    console.log(`three.js framing ${what}: x ${f(box.min.x)}…${f(box.max.x)}, z ${f(box.min.z)}…${f(box.max.z)}, ` +
                `height ${f(box.min.y)}…${f(box.max.y)} m (scene x ${f(lo[0])}…${f(hi[0])}, −y ${f(lo[1])}…${f(hi[1])} m)` +
                (ok ? ': ok' : ': does not match the scene'));
    return ok;
  };
  const exported = scene.characters.filter((ch) => gltf.scene.getObjectByName(`character_${ch.id}`));
  let framing_ok = exported.length > 0 && framed('as loaded', exported.map((ch) => ch.path[0]));
  let bodies = 0;
  gltf.scene.traverse((o) => { if (o.isSkinnedMesh) ++bodies; });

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
    worst = Math.max(worst, Math.hypot(p.x - ch.path[k][0], p.z + ch.path[k][1]));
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
  if (exported.length > 0) {
    const start = Math.min(...exported.map((ch) => ch.start_frame));
    const mid = Math.floor((start + Math.max(...exported.map((ch) => ch.start_frame + ch.path.length))) / 2);
    at((mid - first) / fps);
    const points = exported.map((ch) => (mid >= ch.start_frame && mid < ch.start_frame + ch.path.length
                                         ? ch.path[mid - ch.start_frame] : ch.path[0]));
    framing_ok = framed(`at frame ${mid}`, points) && framing_ok;
  }
  console.log(`three.js r${THREE.REVISION}: ${file}: ${characters} characters, ${bodies} skinned bodies, ` +
              `${gltf.animations.length} animation(s); root joint vs path at mid-life: largest distance ` +
              `${(100 * worst).toFixed(3)} cm; visibility errors: ${visibility_errors}; framing ${framing_ok ? 'ok' : 'wrong'}`);
  process.exit(characters > 0 && bodies === characters && worst < 1e-3 && visibility_errors === 0 && framing_ok ? 0 : 1);
}, (e) => { console.error(`three.js could not load ${file}: ${e}`); process.exit(1); });

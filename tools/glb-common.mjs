// What tools/jolt-check.mjs and tools/jolt-ragdoll.mjs both need to read a cooked .glb independently of proxycook:
// the GLB container, float VEC3 POSITION accessors in the BIN chunk, 3x3 algebra (row-major arrays of rows), the
// polar decomposition L = U·P, and node world transforms at the rest pose (TRS or matrix up the parent chain, no
// animation). Every function reports a bad file through the caller's `fail(message)` (which exits).
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';

// { gltf, bin } of a GLB file whose second chunk is BIN.
export function readGlb(path, fail) {
  let bytes;
  try {
    bytes = readFileSync(resolve(path));
  } catch (e) {
    fail(`cannot read ${path}: ${e.message}`);
  }
  if (bytes.length < 20 || bytes.readUInt32LE(0) !== 0x46546c67) fail(`${path}: not a GLB file`);
  const jsonLength = bytes.readUInt32LE(12);
  const gltf = JSON.parse(bytes.subarray(20, 20 + jsonLength).toString('utf8'));
  const binStart = 20 + jsonLength;
  if (binStart + 8 > bytes.length || bytes.readUInt32LE(binStart + 4) !== 0x004e4942) fail('no BIN chunk');
  const bin = bytes.subarray(binStart + 8, binStart + 8 + bytes.readUInt32LE(binStart));
  return { gltf, bin };
}

// The first primitive's POSITION of mesh `meshIndex` as [x, y, z] arrays (float32, uncompressed, in BIN).
export function positions(gltf, bin, meshIndex, fail) {
  const primitive = gltf.meshes[meshIndex].primitives[0];
  if (primitive.extensions && primitive.extensions.KHR_draco_mesh_compression)
    fail(`mesh ${meshIndex}: Draco-compressed hulls are not supported here`);
  const accessor = gltf.accessors[primitive.attributes.POSITION];
  if (accessor.componentType !== 5126 || accessor.type !== 'VEC3') fail(`mesh ${meshIndex}: POSITION is not float VEC3`);
  const view = gltf.bufferViews[accessor.bufferView];
  if ((view.buffer ?? 0) !== 0) fail(`mesh ${meshIndex}: POSITION is not in the BIN chunk`);
  const stride = view.byteStride ?? 12;
  const base = (view.byteOffset ?? 0) + (accessor.byteOffset ?? 0);
  const out = [];
  for (let i = 0; i < accessor.count; ++i) {
    const o = base + i * stride;
    out.push([bin.readFloatLE(o), bin.readFloatLE(o + 4), bin.readFloatLE(o + 8)]);
  }
  return out;
}

// --- small 3x3 algebra (row-major arrays of rows) ------------------------------------------------------------
export const mul = (a, b) => a.map((row) => [0, 1, 2].map((c) => row[0] * b[0][c] + row[1] * b[1][c] + row[2] * b[2][c]));
export const transpose = (a) => [0, 1, 2].map((r) => [0, 1, 2].map((c) => a[c][r]));
export const apply = (a, v) => a.map((row) => row[0] * v[0] + row[1] * v[1] + row[2] * v[2]);
export const add = (a, b) => a.map((v, k) => v + b[k]);
export const sub = (a, b) => a.map((v, k) => v - b[k]);
export const norm = (a) => Math.hypot(a[0], a[1], a[2]);
export function det(a) {
  return (
    a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
    a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
    a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
  );
}
export function inverse(a) {
  const d = det(a);
  const c = (r0, r1, c0, c1) => a[r0][c0] * a[r1][c1] - a[r0][c1] * a[r1][c0];
  return [
    [c(1, 2, 1, 2) / d, -c(0, 2, 1, 2) / d, c(0, 1, 1, 2) / d],
    [-c(1, 2, 0, 2) / d, c(0, 2, 0, 2) / d, -c(0, 1, 0, 2) / d],
    [c(1, 2, 0, 1) / d, -c(0, 2, 0, 1) / d, c(0, 1, 0, 1) / d],
  ];
}
// L = U·P: Newton's iteration for the orthogonal factor U, then P = U^T L, symmetrised.
export function polar(l) {
  let u = l;
  for (let k = 0; k < 100; ++k) {
    const inv = transpose(inverse(u));
    const next = u.map((row, r) => row.map((v, c) => 0.5 * (v + inv[r][c])));
    const change = Math.max(...next.flat().map((v, i) => Math.abs(v - u.flat()[i])));
    u = next;
    if (change < 1e-15) break;
  }
  const p = mul(transpose(u), l);
  return { u, p: p.map((row, r) => row.map((v, c) => 0.5 * (v + p[c][r]))) };
}
export function quatToMatrix([x, y, z, w]) {
  return [
    [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
    [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
    [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
  ];
}

// --- node world transforms (rest pose): { linear (rows), translation } ------------------------------------------
export function localTransform(node) {
  if (node.matrix) {  // column-major 4x4
    const m = node.matrix;
    return { linear: [[m[0], m[4], m[8]], [m[1], m[5], m[9]], [m[2], m[6], m[10]]], translation: [m[12], m[13], m[14]] };
  }
  const s = node.scale ?? [1, 1, 1];
  const r = quatToMatrix(node.rotation ?? [0, 0, 0, 1]);
  return { linear: r.map((row) => row.map((v, c) => v * s[c])), translation: node.translation ?? [0, 0, 0] };
}
// { nodes, parent, world(index) } of a glTF document.
export function nodeGraph(gltf) {
  const nodes = gltf.nodes ?? [];
  const parent = new Array(nodes.length).fill(-1);
  nodes.forEach((n, i) => (n.children ?? []).forEach((c) => (parent[c] = i)));
  function world(index) {
    let t = localTransform(nodes[index]);
    for (let p = parent[index]; p >= 0; p = parent[p]) {
      const up = localTransform(nodes[p]);
      t = { linear: mul(up.linear, t.linear), translation: add(apply(up.linear, t.translation), up.translation) };
    }
    return t;
  }
  return { nodes, parent, world };
}

// jolt-physics (WebAssembly) from the repository's node_modules.
export async function loadJolt(toolsDir, fail) {
  const require = createRequire(join(toolsDir, '..', 'node_modules', 'placeholder.js'));
  try {
    const entry = require.resolve('jolt-physics/wasm-compat');
    return await (await import(pathToFileURL(entry).href)).default();
  } catch (e) {
    fail(`cannot load jolt-physics from node_modules (run tools/setup): ${e.message}`);
  }
}

#!/usr/bin/env node
// Jolt's own vertex reduction on cooked full hulls, for bench_simplified_corpus: every body of every given
// collision-proxy JSON (proxycook cook --hull full) whose full hull has more than Jolt's limit of 256 vertices is
// built as a Jolt ConvexHullShape (npm jolt-physics, JoltPhysics compiled to WebAssembly, float32), which keeps at
// most 256 of them (ConvexHullShape's cMaxPointsInHull, chosen by its ConvexHullBuilder). The kept vertices are read
// back through ShapeGetTriangles (Jolt's JS API has no accessor for a hull's points) and each is matched to the
// nearest vertex of the input, so the benchmark measures Jolt's choice of vertices with our exact double
// coordinates, as it measures ours and Bullet's.
//   node bench/jolt_simplified_volume.mjs [--hull-tolerance REL] FILE.json...
// REL (default 1e-6) is Jolt's mHullTolerance as a fraction of the body's bounding-box diagonal: Jolt's default
// (1e-3 m) is absolute, so a fraction keeps centimetre and metre rigs alike; points within it of the hull are
// dropped by Jolt before the budget is reached, so REL is kept small. Convex radius 0 (Jolt would otherwise shrink
// the hull). Prints JSON:
//   { joltVersion, hullTolerance, limit: 256, files: [ { file, bodies: [ { index, name, vertices, kept: [input
//     vertex indices], snap (largest distance from a Jolt vertex to its input vertex, / diagonal), error? } ] } ] }
// Exit: 0; 2 on a usage, I/O or load error.
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, join } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
function fail(message) {
  process.stderr.write(`jolt_simplified_volume: ${message}\n`);
  process.exit(2);
}

const args = process.argv.slice(2);
let relativeTolerance = 1e-6;
const files = [];
for (let i = 0; i < args.length; ++i) {
  if (args[i] === '--hull-tolerance') relativeTolerance = Number(args[++i]);
  else if (args[i].startsWith('-')) fail(`unknown option ${args[i]}`);
  else files.push(args[i]);
}
if (files.length === 0 || !(relativeTolerance > 0))
  fail('usage: node bench/jolt_simplified_volume.mjs [--hull-tolerance REL] FILE.json...');

const require = createRequire(join(here, '..', 'node_modules', 'placeholder.js'));
let Jolt;
let joltVersion = 'unknown';
try {
  const entry = require.resolve('jolt-physics/wasm-compat');
  Jolt = await (await import(pathToFileURL(entry).href)).default();
  joltVersion = JSON.parse(readFileSync(require.resolve('jolt-physics/package.json'), 'utf8')).version;
} catch (e) {
  fail(`cannot load jolt-physics from node_modules (run tools/setup): ${e.message}`);
}

const kLimit = 256;  // ConvexHullShape.cpp: cMaxPointsInHull

// The vertices Jolt kept, in the input's frame: ShapeGetTriangles places the shape at its centre of mass with no
// rotation, so passing that centre gives back the original coordinates (rounded to float32).
function keptVertices(shape) {
  const com = shape.GetCenterOfMass();
  const lo = new Jolt.Vec3(-1e30, -1e30, -1e30);
  const hi = new Jolt.Vec3(1e30, 1e30, 1e30);
  const box = new Jolt.AABox(lo, hi);
  const rotation = new Jolt.Quat(0, 0, 0, 1);
  const scale = new Jolt.Vec3(1, 1, 1);
  const position = new Jolt.Vec3(com.GetX(), com.GetY(), com.GetZ());
  const triangles = new Jolt.ShapeGetTriangles(shape, box, position, rotation, scale);
  const floats = new Float32Array(Jolt.HEAPF32.buffer, triangles.GetVerticesData(), triangles.GetVerticesSize() / 4);
  const unique = new Map();
  for (let k = 0; k + 2 < floats.length; k += 3) {
    const key = `${floats[k]},${floats[k + 1]},${floats[k + 2]}`;
    if (!unique.has(key)) unique.set(key, [floats[k], floats[k + 1], floats[k + 2]]);
  }
  for (const object of [triangles, position, scale, rotation, box, hi, lo]) Jolt.destroy(object);
  return [...unique.values()];
}

const report = { joltVersion, hullTolerance: relativeTolerance, limit: kLimit, files: [] };
for (const file of files) {
  let proxy;
  try {
    proxy = JSON.parse(readFileSync(file, 'utf8'));
  } catch (e) {
    fail(`cannot read ${file}: ${e.message}`);
  }
  const entry = { file, bodies: [] };
  (proxy.bodies ?? []).forEach((body, index) => {
    const shape0 = body.shapes && body.shapes[0];
    const vertices = (shape0 && shape0.vertices) || [];
    if (vertices.length <= kLimit) return;
    const lo = [0, 1, 2].map((k) => Math.min(...vertices.map((v) => v[k])));
    const hi = [0, 1, 2].map((k) => Math.max(...vertices.map((v) => v[k])));
    const diagonal = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
    const result = { index, name: body.name, vertices: vertices.length, kept: [], snap: 0 };
    const settings = new Jolt.ConvexHullShapeSettings();
    for (const q of vertices) {
      const v = new Jolt.Vec3(q[0], q[1], q[2]);
      settings.mPoints.push_back(v);
      Jolt.destroy(v);
    }
    settings.mMaxConvexRadius = 0;
    settings.mHullTolerance = relativeTolerance * diagonal;
    const created = settings.Create();
    if (!created.IsValid()) {
      result.error = created.HasError() ? created.GetError().c_str() : 'invalid';
    } else {
      // Nearest input vertex of each kept one (ties: the lower index), so the kept set is exact input points.
      for (const p of keptVertices(created.Get())) {
        let best = -1;
        let bestDistance = Infinity;
        vertices.forEach((v, i) => {
          const d = Math.hypot(v[0] - p[0], v[1] - p[1], v[2] - p[2]);
          if (d < bestDistance) {
            bestDistance = d;
            best = i;
          }
        });
        result.kept.push(best);
        result.snap = Math.max(result.snap, bestDistance / diagonal);
      }
      result.kept = [...new Set(result.kept)].sort((a, b) => a - b);
    }
    Jolt.destroy(settings);
    entry.bodies.push(result);
  });
  report.files.push(entry);
}
process.stdout.write(JSON.stringify(report) + '\n');

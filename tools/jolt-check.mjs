#!/usr/bin/env node
// Checks a cooked .glb against a real engine: every KHR_physics_rigid_bodies collider is built as a Jolt
// ConvexHullShape (jolt-physics, JoltPhysics compiled to WebAssembly; convex radius 0, hull tolerance 1e-6 m) from
// its hull mesh mapped to metres, and Jolt's mass, centre of mass and inertia are compared with the node's `motion`.
//   node tools/jolt-check.mjs FILE.glb [--density KG_PER_M3] [--tolerance REL] [--hull-tolerance METRES]
// density defaults to 1000 (proxycook's default), tolerance to 1e-5 (Jolt computes in float32), the Jolt hull
// tolerance to 1e-6 m (other values only for diagnosis).
//
// The metric scale is worked out here from the file alone, independently of proxycook: the collider node's world
// transform at the rest pose (parent chain of TRS / matrix), its linear part L split by polar decomposition
// L = U·P (Newton's iteration U <- (U + U^-T)/2), and the hull's vertices p (float32, joint-local units) mapped to
// P·p, metres along the joint's axes. Compared, per body:
//   mass     |m_jolt - motion.mass| / motion.mass
//   centre   |c_jolt - P·motion.centerOfMass| / (diagonal of the mapped hull's bounding box)
//   inertia  max |I_jolt - R diag(inertiaDiagonal) R^T| / max |I| (R from inertiaOrientation), about the centre.
// Prints JSON { file, bodies, rejected, worst: { mass, centerOfMass, inertia }, failures: [...], perBody: [...] }.
// Exit: 0 every hull accepted and every body within tolerance; 1 otherwise; 2 usage, I/O or format error.
import { dirname } from 'node:path';
import { fileURLToPath } from 'node:url';

import { apply, det, loadJolt, mul, nodeGraph, polar, positions as meshPositions, readGlb, transpose } from './glb-common.mjs';

const here = dirname(fileURLToPath(import.meta.url));
function fail(message) {
  process.stderr.write(`jolt-check: ${message}\n`);
  process.exit(2);
}

const args = process.argv.slice(2);
let density = 1000;
let tolerance = 1e-5;
let hullTolerance = 1e-6;
const positional = [];
for (let i = 0; i < args.length; ++i) {
  if (args[i] === '--density') density = Number(args[++i]);
  else if (args[i] === '--tolerance') tolerance = Number(args[++i]);
  else if (args[i] === '--hull-tolerance') hullTolerance = Number(args[++i]);
  else if (args[i].startsWith('-')) fail(`unknown option ${args[i]}`);
  else positional.push(args[i]);
}
if (positional.length !== 1 || !(density > 0) || !(tolerance > 0) || !(hullTolerance > 0))
  fail('usage: node tools/jolt-check.mjs FILE.glb [--density KG_PER_M3] [--tolerance REL] [--hull-tolerance METRES]');

// --- the file, its nodes, Jolt (tools/glb-common.mjs, shared with jolt-ragdoll.mjs) ----------------------------
const { gltf, bin } = readGlb(positional[0], fail);
const positions = (meshIndex) => meshPositions(gltf, bin, meshIndex, fail);
const { nodes, world } = nodeGraph(gltf);
const worldLinear = (index) => world(index).linear;
const stretchOf = (l) => polar(l).p;
const Jolt = await loadJolt(here, fail);

const report = { file: positional[0], bodies: 0, rejected: 0, worst: { mass: 0, centerOfMass: 0, inertia: 0 }, failures: [], perBody: [] };

// A KHR_implicit_shapes collider (proxycook --shape): the matching Jolt shape (SphereShape, BoxShape with convex
// radius 0, CapsuleShape, TaperedCapsuleShape) built in metres. Only a uniform metric scale keeps the primitive
// (proxycook falls back to a hull otherwise), so the sizes are multiplied by it. The collider node sits at the
// shape's frame, so Jolt's local centre and inertia compare with motion directly. Jolt's TaperedCapsuleShape
// approximates its mass properties by a box (TaperedCapsuleShape::GetMassProperties; its GetVolume too: 1.68× our
// exact mass on CesiumMan's pelvis), so a tapered capsule is only built (Jolt must accept it) and its numbers
// reported, not judged.
function checkPrimitive(node, index, khr) {
  const shapes = (gltf.extensions && gltf.extensions.KHR_implicit_shapes && gltf.extensions.KHR_implicit_shapes.shapes) || [];
  const spec = shapes[khr.collider.geometry.shape];
  if (!spec) {
    report.failures.push({ node: index, name: node.name, why: 'geometry.shape names no KHR_implicit_shapes shape' });
    return;
  }
  ++report.bodies;
  const p = stretchOf(worldLinear(index));
  const scale = Math.cbrt(det(p));
  const offDiagonal = Math.max(Math.abs(p[0][1]), Math.abs(p[0][2]), Math.abs(p[1][2]), ...[0, 1, 2].map((k) => Math.abs(p[k][k] - scale)));
  if (offDiagonal > 1e-6 * scale) {  // float32 rig rotations: P = m·I within ~1e-7, far below the 1e-5 judged
    report.failures.push({ node: index, name: node.name, why: `a primitive under a non-uniform scale (${offDiagonal / scale} relative)` });
    return;
  }
  let settings;
  let tapered = false;
  const par = spec[spec.type] ?? {};
  if (spec.type === 'sphere') {
    settings = new Jolt.SphereShapeSettings(par.radius * scale);
  } else if (spec.type === 'box') {
    const half = new Jolt.Vec3(par.size[0] * 0.5 * scale, par.size[1] * 0.5 * scale, par.size[2] * 0.5 * scale);
    settings = new Jolt.BoxShapeSettings(half, 0);
    Jolt.destroy(half);
  } else if (spec.type === 'capsule' && par.radiusTop === par.radiusBottom) {
    settings = new Jolt.CapsuleShapeSettings(par.height * 0.5 * scale, par.radiusTop * scale);
  } else if (spec.type === 'capsule') {
    tapered = true;
    settings = new Jolt.TaperedCapsuleShapeSettings(par.height * 0.5 * scale, par.radiusTop * scale, par.radiusBottom * scale);
  } else {
    report.failures.push({ node: index, name: node.name, why: `shape type ${spec.type} is not checked` });
    return;
  }
  settings.mDensity = density;
  const result = settings.Create();
  if (!result.IsValid()) {
    ++report.rejected;
    report.failures.push({ node: index, name: node.name, why: `Jolt refused the ${spec.type}: ${result.HasError() ? result.GetError().c_str() : 'invalid'}` });
    Jolt.destroy(settings);
    return;
  }
  const shape = result.Get();
  const props = shape.GetMassProperties();
  const com = shape.GetCenterOfMass();
  const joltCom = [com.GetX(), com.GetY(), com.GetZ()];
  const axes = [props.mInertia.GetAxisX(), props.mInertia.GetAxisY(), props.mInertia.GetAxisZ()];
  const joltInertia = [0, 1, 2].map((r) => axes.map((a) => [a.GetX(), a.GetY(), a.GetZ()][r]));
  const m = khr.motion;
  const [qx, qy, qz, qw] = m.inertiaOrientation ?? [0, 0, 0, 1];
  const rot = [
    [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
    [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
    [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)],
  ];
  const d = m.inertiaDiagonal;
  const fileInertia = mul(mul(rot, [[d[0], 0, 0], [0, d[1], 0], [0, 0, d[2]]]), transpose(rot));
  const fileCom = apply(p, m.centerOfMass ?? [0, 0, 0]);
  const bounds = shape.GetLocalBounds();
  const size = Math.hypot(bounds.mMax.GetX() - bounds.mMin.GetX(), bounds.mMax.GetY() - bounds.mMin.GetY(), bounds.mMax.GetZ() - bounds.mMin.GetZ());
  const inertiaScale = Math.max(...fileInertia.flat().map(Math.abs));
  const joltMass = props.mMass;
  const errors = {
    mass: Math.abs(joltMass - m.mass) / m.mass,
    centerOfMass: Math.hypot(...joltCom.map((v, k) => v - fileCom[k])) / size,
    inertia: Math.max(...joltInertia.flat().map((v, i) => Math.abs(v - fileInertia.flat()[i]))) / inertiaScale,
  };
  for (const key of Object.keys(errors)) {
    if (tapered) continue;  // Jolt's box approximation (mass too, and GetVolume): not comparable
    report.worst[key] = Math.max(report.worst[key], errors[key]);
    if (!(errors[key] <= tolerance))
      report.failures.push({ node: index, name: node.name, why: `${spec.type} ${key} differs by ${errors[key]} relative (tolerance ${tolerance})` });
  }
  report.perBody.push({ node: index, name: node.name, shape: tapered ? 'tapered-capsule' : spec.type, mass: m.mass, joltMass, errors, judged: tapered ? [] : ['mass', 'centerOfMass', 'inertia'] });
  Jolt.destroy(settings);
}
nodes.forEach((node, index) => {
  const khr = node.extensions && node.extensions.KHR_physics_rigid_bodies;
  if (!khr || !khr.collider || !khr.motion || khr.motion.mass === undefined) return;
  const geometry = khr.collider.geometry;
  if (geometry.shape !== undefined) return checkPrimitive(node, index, khr);
  const meshIndex = geometry.mesh ?? (geometry.node !== undefined ? nodes[geometry.node].mesh : undefined);
  if (meshIndex === undefined || !geometry.convexHull) return;
  ++report.bodies;
  const p = stretchOf(worldLinear(index));
  const points = positions(meshIndex).map((v) => apply(p, v));

  const settings = new Jolt.ConvexHullShapeSettings();
  for (const q of points) {
    const v = new Jolt.Vec3(q[0], q[1], q[2]);
    settings.mPoints.push_back(v);
    Jolt.destroy(v);
  }
  settings.mMaxConvexRadius = 0;
  settings.mHullTolerance = hullTolerance;
  settings.mDensity = density;
  const result = settings.Create();
  if (!result.IsValid()) {
    ++report.rejected;
    report.failures.push({ node: index, name: node.name, why: `Jolt refused the hull: ${result.HasError() ? result.GetError().c_str() : 'invalid'}` });
    Jolt.destroy(settings);
    return;
  }
  const shape = result.Get();
  const props = shape.GetMassProperties();
  const com = shape.GetCenterOfMass();
  const joltCom = [com.GetX(), com.GetY(), com.GetZ()];
  const axes = [props.mInertia.GetAxisX(), props.mInertia.GetAxisY(), props.mInertia.GetAxisZ()];
  const joltInertia = [0, 1, 2].map((r) => axes.map((a) => [a.GetX(), a.GetY(), a.GetZ()][r]));

  const m = khr.motion;
  const [qx, qy, qz, qw] = m.inertiaOrientation ?? [0, 0, 0, 1];
  const rot = [
    [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
    [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
    [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)],
  ];
  const d = m.inertiaDiagonal;
  const fileInertia = mul(mul(rot, [[d[0], 0, 0], [0, d[1], 0], [0, 0, d[2]]]), transpose(rot));
  const fileCom = apply(p, m.centerOfMass ?? [0, 0, 0]);

  const lo = [0, 1, 2].map((k) => Math.min(...points.map((q) => q[k])));
  const hi = [0, 1, 2].map((k) => Math.max(...points.map((q) => q[k])));
  const size = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  const scale = Math.max(...fileInertia.flat().map(Math.abs));
  const errors = {
    mass: Math.abs(props.mMass - m.mass) / m.mass,
    centerOfMass: Math.hypot(...joltCom.map((v, k) => v - fileCom[k])) / size,
    inertia: Math.max(...joltInertia.flat().map((v, i) => Math.abs(v - fileInertia.flat()[i]))) / scale,
  };
  for (const key of Object.keys(errors)) {
    report.worst[key] = Math.max(report.worst[key], errors[key]);
    if (!(errors[key] <= tolerance))
      report.failures.push({ node: index, name: node.name, why: `${key} differs by ${errors[key]} relative (tolerance ${tolerance})` });
  }
  report.perBody.push({ node: index, name: node.name, points: points.length, mass: m.mass, joltMass: props.mMass, errors });
  Jolt.destroy(settings);
});
if (report.bodies === 0) report.failures.push({ why: 'no KHR_physics_rigid_bodies collider with a motion and a convex hull' });
process.stdout.write(JSON.stringify(report, null, 1) + '\n');
process.exit(report.failures.length === 0 && report.rejected === 0 ? 0 : 1);

#!/usr/bin/env node
// Drops a ragdoll cooked with `proxycook cook --bodies ragdoll` into a real engine (jolt-physics, JoltPhysics in
// WebAssembly) and checks that it holds together (issue 15).
//   node tools/jolt-ragdoll.mjs FILE.glb [--seconds S] [--hz HZ] [--drop M] [--max-separation-run R]
//        [--max-separation-end R] [--max-energy-ratio R] [--max-sink-end M] [--max-rest-mismatch R]
//        [--substeps N] [--velocity-steps N] [--position-steps N] [--no-body-collisions]
// Everything comes from the .glb alone, as a loader would read it (the loading code is jolt-check.mjs's):
//   - every node with KHR_physics_rigid_bodies motion + convex collider becomes a dynamic Jolt body: position and
//     rotation from the node's world transform at the rest pose (polar decomposition L = U·P of its linear part;
//     U the rotation), ConvexHullShape from the hull mesh mapped by P (metres), mass and inertia as written
//     (motion.mass, inertiaDiagonal, inertiaOrientation: EOverrideMassProperties MassAndInertiaProvided);
//   - every node with a KHR joint becomes a constraint between its motion ancestor (body 1) and the
//     connectedNode's motion ancestor (body 2), WorldSpace at the rest pose: positions = the two nodes' world
//     origins, twist (x) axes = their frames' x columns, plane (y) axes = their y columns, twist range the 1D
//     angular limit on [0]. With 1D angular limits on axis [1] and/or [2] (per-axis swing) a SixDOFConstraint:
//     translations fixed, RotationX the twist range, RotationY / RotationZ those limits' [min, max] (an axis
//     without one free), Jolt's pyramid swing; otherwise a SwingTwistConstraint with a circular cone of half-angle
//     the 2D angular limit's max (angularAxes [1, 2]). With body 1 = the joint node's body Jolt's relative rotation
//     is the spec's q_a* q_b, so the limits carry over (the pyramid's swing angles are the spec's 1D metrics when
//     the twist is zero; see the constraint code);
//   - collisions: jointed pairs never collide (the spec's default), and the collision filters'
//     notCollideWithSystems pairs do not either (a GroupFilterTable);
//   - a static floor whose top lies --drop metres (0.5) below the lowest hull vertex; gravity -9.81 m/s² along -y.
// Simulated --seconds (4) at --hz (60), --substeps (1) collision steps per frame, Jolt's solver with
// --velocity-steps (10) and --position-steps (2) iterations (Jolt's defaults; the issue fixes only the frame rate).
// Checked (relative thresholds are fractions of the character's height = the vertical extent of its hulls at the
// rest pose; the file's units are metres, as glTF says, so a 79-unit fox is simulated 79 m tall):
//   - no NaN anywhere;
//   - in the rest pose every joint's two attachment frames coincide (--max-rest-mismatch, 1e-5 of the height and
//     1e-5 rad): a writer that misplaces a joint node fails here, before the engine hides it by pulling them together;
//   - every joint's two attachment points within --max-separation-run (0.02) during the run and
//     --max-separation-end (0.01) at the end;
//   - nothing through the floor: no body with every hull vertex deeper than --max-sink-end in it at any step, and at
//     the end no
//     hull vertex deeper than --max-sink-end metres (0.03: Jolt's 0.02 m penetration slop + 1 cm) in it; the deepest
//     penetration during the run (at impact) is reported as worstSink, not checked;
//   - kinetic energy at the end below --max-energy-ratio (0.01) of its peak.
// --no-body-collisions is a diagnostic: the bodies collide with the floor only.
// Prints JSON { file, bodies, joints, height, peakEnergy, finalEnergy, settleSeconds, restSeparation, restAngle,
// worstSeparation, finalSeparation, worstSink, finalSinkMetres, throughFloor, failures: [...], worstJoints,
// finalWorstJoints } (separations and worstSink relative to the height; settleSeconds = the last time the kinetic
// energy was above the ratio times its peak).
// Exit: 0 all checks pass; 1 a check failed; 2 usage, I/O or format error.
import { dirname } from 'node:path';
import { fileURLToPath } from 'node:url';

import {
  add, apply, inverse, loadJolt, mul, nodeGraph, norm, polar, positions as meshPositions, quatToMatrix, readGlb, sub, transpose,
} from './glb-common.mjs';

const here = dirname(fileURLToPath(import.meta.url));
function fail(message) {
  process.stderr.write(`jolt-ragdoll: ${message}\n`);
  process.exit(2);
}

const args = process.argv.slice(2);
// Defaults: the criteria (2% / 1% / 1%), Jolt's default solver (10 velocity, 2 position steps, 1 collision
// step per frame). maxSinkEnd: the deepest a hull vertex may rest in the floor at the end, in metres: Jolt's default
// penetration slop (PhysicsSettings::mPenetrationSlop, 0.02 m: contacts are left that deep on purpose) plus 1 cm for
// the speculative-contact distance (0.02 m) only partly closed at rest. maxRestMismatch: the two attachment frames
// must coincide in the rest pose to 1e-5 of the height / 1e-5 rad (100x above the float32 rounding of the hulls'
// and inverse bind matrices' numbers, far below any misplaced joint node).
const opt = { seconds: 4, hz: 60, drop: 0.5, maxSeparationRun: 0.02, maxSeparationEnd: 0.01, maxEnergyRatio: 0.01, maxSinkEnd: 0.03, maxRestMismatch: 1e-5, gravity: 9.81, velocitySteps: 10, positionSteps: 2, substeps: 1, noBodyCollisions: 0 };
const names = {
  '--seconds': 'seconds', '--hz': 'hz', '--drop': 'drop', '--max-separation-run': 'maxSeparationRun',
  '--max-separation-end': 'maxSeparationEnd', '--max-energy-ratio': 'maxEnergyRatio', '--max-sink-end': 'maxSinkEnd', '--max-rest-mismatch': 'maxRestMismatch', '--gravity': 'gravity', '--velocity-steps': 'velocitySteps', '--position-steps': 'positionSteps', '--substeps': 'substeps',
};
const flags = { '--no-body-collisions': 'noBodyCollisions' };
const positional = [];
for (let i = 0; i < args.length; ++i) {
  if (names[args[i]]) opt[names[args[i]]] = Number(args[++i]);
  else if (flags[args[i]]) opt[flags[args[i]]] = 1;
  else if (args[i].startsWith('-')) fail(`unknown option ${args[i]}`);
  else positional.push(args[i]);
}
if (positional.length !== 1 || !Object.values(opt).every((v) => v >= 0 && Number.isFinite(v)) || !(opt.hz > 0))
  fail('usage: node tools/jolt-ragdoll.mjs FILE.glb [--seconds S] [--hz HZ] [--drop M] [--max-separation-run R] [--max-separation-end R] [--max-energy-ratio R] [--max-sink-end M] [--max-rest-mismatch R] [--substeps N] [--velocity-steps N] [--position-steps N] [--no-body-collisions]');

// --- the file, its nodes, Jolt (tools/glb-common.mjs, shared with jolt-check.mjs) ------------------------------
const { gltf, bin } = readGlb(positional[0], fail);
const positions = (meshIndex) => meshPositions(gltf, bin, meshIndex, fail);
const { nodes, parent, world } = nodeGraph(gltf);
const Jolt = await loadJolt(here, fail);

function matrixToQuat(m) {
  const t = m[0][0] + m[1][1] + m[2][2];
  let q;
  if (t > 0) {
    const s = Math.sqrt(t + 1) * 2;
    q = [(m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s, 0.25 * s];
  } else if (m[0][0] > m[1][1] && m[0][0] > m[2][2]) {
    const s = Math.sqrt(1 + m[0][0] - m[1][1] - m[2][2]) * 2;
    q = [0.25 * s, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s, (m[2][1] - m[1][2]) / s];
  } else if (m[1][1] > m[2][2]) {
    const s = Math.sqrt(1 + m[1][1] - m[0][0] - m[2][2]) * 2;
    q = [(m[0][1] + m[1][0]) / s, 0.25 * s, (m[1][2] + m[2][1]) / s, (m[0][2] - m[2][0]) / s];
  } else {
    const s = Math.sqrt(1 + m[2][2] - m[0][0] - m[1][1]) * 2;
    q = [(m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, 0.25 * s, (m[1][0] - m[0][1]) / s];
  }
  const n = Math.hypot(...q);
  return q.map((v) => v / n);
}

const khrOf = (n) => n.extensions && n.extensions.KHR_physics_rigid_bodies;
function motionAncestor(index) {
  for (let n = index; n >= 0; n = parent[n]) if (khrOf(nodes[n]) && khrOf(nodes[n]).motion) return n;
  return -1;
}

// Bodies.
const bodies = [];
const bodyOfNode = new Map();
nodes.forEach((node, index) => {
  const khr = khrOf(node);
  if (!khr || !khr.collider || !khr.motion || khr.motion.mass === undefined) return;
  const geometry = khr.collider.geometry;
  const meshIndex = geometry.mesh ?? (geometry.node !== undefined ? nodes[geometry.node].mesh : undefined);
  if (meshIndex === undefined || !geometry.convexHull) return;
  const w = world(index);
  const { u, p } = polar(w.linear);
  const local = positions(meshIndex).map((v) => apply(p, v));
  const worldPoints = local.map((v) => add(apply(u, v), w.translation));
  bodyOfNode.set(index, bodies.length);
  bodies.push({ node: index, name: node.name, u, t: w.translation, local, worldPoints, motion: khr.motion, filter: khr.collider.collisionFilter });
});
if (bodies.length === 0) fail('no KHR_physics_rigid_bodies body with a motion and a convex hull');
const allY = bodies.flatMap((b) => b.worldPoints.map((q) => q[1]));
const minY = Math.min(...allY);
const height = Math.max(...allY) - minY;
const floorTop = minY - opt.drop;

// Joints.
const joints = [];
nodes.forEach((node, index) => {
  const khr = khrOf(node);
  if (!khr || !khr.joint) return;
  const b1 = bodyOfNode.get(motionAncestor(index));
  const b2 = bodyOfNode.get(motionAncestor(khr.joint.connectedNode));
  if (b1 === undefined || b2 === undefined) fail(`joint node ${index}: a side has no body`);
  const description = gltf.extensions.KHR_physics_rigid_bodies.physicsJoints[khr.joint.joint];
  let swing = Math.PI, twistMin = -Math.PI, twistMax = Math.PI, axes1 = null, axes2 = null;
  for (const limit of description.limits ?? []) {
    const axes = (limit.angularAxes ?? []).join(',');
    const range = [Math.max(-Math.PI, limit.min ?? -Math.PI), Math.min(Math.PI, limit.max ?? Math.PI)];
    if (axes === '0') [twistMin, twistMax] = range;
    else if (axes === '1,2') swing = limit.max ?? Math.PI;
    else if (axes === '1') axes1 = range;
    else if (axes === '2') axes2 = range;
  }
  // Per-axis swing (1D limits on axes 1 and/or 2): a SixDOFConstraint with Jolt's pyramid swing, each axis its own
  // [min, max] (an axis without a 1D limit is free, i.e. [-pi, pi]). A cone alone: a SwingTwistConstraint.
  const perAxis = axes1 !== null || axes2 !== null;
  const f1 = world(index), f2 = world(khr.joint.connectedNode);
  const r1 = polar(f1.linear).u, r2 = polar(f2.linear).u;
  joints.push({ node: index, name: node.name, b1, b2, p1: f1.translation, p2: f2.translation, r1, r2, swing, twistMin, twistMax, perAxis, axes1: axes1 ?? [-Math.PI, Math.PI], axes2: axes2 ?? [-Math.PI, Math.PI] });
});

// Collision groups: jointed pairs and the filters' notCollideWithSystems pairs are disabled.
const groupFilter = new Jolt.GroupFilterTable(bodies.length);
for (const j of joints) groupFilter.DisableCollision(j.b1, j.b2);
// --no-body-collisions (a diagnostic): bodies collide with the floor only, so what is left of a joint's separation
// comes from the joints and their limits, not from contacts between the character's own bodies.
if (opt.noBodyCollisions)
  for (let a = 0; a < bodies.length; ++a) for (let b = a + 1; b < bodies.length; ++b) groupFilter.DisableCollision(a, b);
const filters = (gltf.extensions && gltf.extensions.KHR_physics_rigid_bodies && gltf.extensions.KHR_physics_rigid_bodies.collisionFilters) ?? [];
const bodiesOfSystem = new Map();
bodies.forEach((b, i) => {
  const f = filters[b.filter];
  for (const s of (f && f.collisionSystems) ?? []) bodiesOfSystem.set(s, [...(bodiesOfSystem.get(s) ?? []), i]);
});
bodies.forEach((b, i) => {
  const f = filters[b.filter];
  for (const s of (f && f.notCollideWithSystems) ?? []) for (const k of bodiesOfSystem.get(s) ?? []) if (k !== i) groupFilter.DisableCollision(Math.min(i, k), Math.max(i, k));
});

const LAYER_STATIC = 0, LAYER_MOVING = 1;
const settings = new Jolt.JoltSettings();
const pairs = new Jolt.ObjectLayerPairFilterTable(2);
pairs.EnableCollision(LAYER_STATIC, LAYER_MOVING);
pairs.EnableCollision(LAYER_MOVING, LAYER_MOVING);
const bpInterface = new Jolt.BroadPhaseLayerInterfaceTable(2, 2);
bpInterface.MapObjectToBroadPhaseLayer(LAYER_STATIC, new Jolt.BroadPhaseLayer(0));
bpInterface.MapObjectToBroadPhaseLayer(LAYER_MOVING, new Jolt.BroadPhaseLayer(1));
settings.mObjectLayerPairFilter = pairs;
settings.mBroadPhaseLayerInterface = bpInterface;
settings.mObjectVsBroadPhaseLayerFilter = new Jolt.ObjectVsBroadPhaseLayerFilterTable(bpInterface, 2, pairs, 2);
settings.mMaxWorkerThreads = 1;
const jolt = new Jolt.JoltInterface(settings);
const system = jolt.GetPhysicsSystem();
const bi = system.GetBodyInterface();
system.SetGravity(new Jolt.Vec3(0, -opt.gravity, 0));
{
  const ps = system.GetPhysicsSettings();
  ps.mNumVelocitySteps = opt.velocitySteps;
  ps.mNumPositionSteps = opt.positionSteps;
  system.SetPhysicsSettings(ps);
}
const v3 = (a) => new Jolt.Vec3(a[0], a[1], a[2]);
const rv3 = (a) => new Jolt.RVec3(a[0], a[1], a[2]);

const report = { file: positional[0], bodies: bodies.length, joints: joints.length, height, peakEnergy: 0, finalEnergy: 0, settleSeconds: 0, restSeparation: 0, restAngle: 0, worstSeparation: 0, finalSeparation: 0, worstSink: 0, finalSinkMetres: 0, throughFloor: 0, failures: [] };
// The rest pose: both attachment frames of every joint must coincide (what the writer promises, before Jolt moves
// anything): the distance of their origins relative to the height, and the angle between their rotations.
for (const j of joints) {
  report.restSeparation = Math.max(report.restSeparation, norm(sub(j.p1, j.p2)) / height);
  const rel = mul(transpose(j.r1), j.r2);
  const cos = Math.min(1, Math.max(-1, (rel[0][0] + rel[1][1] + rel[2][2] - 1) / 2));
  report.restAngle = Math.max(report.restAngle, Math.acos(cos));
}

// Floor.
const extent = Math.max(100, 20 * height);
const floorShape = new Jolt.BoxShape(new Jolt.Vec3(extent, 1, extent), 0.05, null);
bi.CreateAndAddBody(new Jolt.BodyCreationSettings(floorShape, new Jolt.RVec3(0, floorTop - 1, 0), new Jolt.Quat(0, 0, 0, 1), Jolt.EMotionType_Static, LAYER_STATIC), Jolt.EActivation_DontActivate);

bodies.forEach((b, i) => {
  const hull = new Jolt.ConvexHullShapeSettings();
  for (const q of b.local) hull.mPoints.push_back(v3(q));
  hull.mMaxConvexRadius = 0;
  hull.mHullTolerance = 1e-6;
  const result = hull.Create();
  if (!result.IsValid()) fail(`body ${b.name}: Jolt refused the hull`);
  const [qx, qy, qz, qw] = matrixToQuat(b.u);
  const creation = new Jolt.BodyCreationSettings(result.Get(), rv3(b.t), new Jolt.Quat(qx, qy, qz, qw), Jolt.EMotionType_Dynamic, LAYER_MOVING);
  const m = b.motion;
  if (m.inertiaDiagonal) {
    creation.mOverrideMassProperties = Jolt.EOverrideMassProperties_MassAndInertiaProvided;
    const rot = quatToMatrix(m.inertiaOrientation ?? [0, 0, 0, 1]);
    const d = m.inertiaDiagonal;
    const inertia = mul(mul(rot, [[d[0], 0, 0], [0, d[1], 0], [0, 0, d[2]]]), transpose(rot));
    const mp = creation.mMassPropertiesOverride;
    mp.mMass = m.mass;
    const tensor = mp.mInertia;
    tensor.SetColumn3(0, v3([inertia[0][0], inertia[1][0], inertia[2][0]]));
    tensor.SetColumn3(1, v3([inertia[0][1], inertia[1][1], inertia[2][1]]));
    tensor.SetColumn3(2, v3([inertia[0][2], inertia[1][2], inertia[2][2]]));
    tensor.SetColumn4(3, new Jolt.Vec4(0, 0, 0, 1));
  }
  creation.mCollisionGroup = new Jolt.CollisionGroup(groupFilter, 0, i);
  b.body = bi.CreateBody(creation);
  b.id = b.body.GetID();
  bi.AddBody(b.id, Jolt.EActivation_Activate);
});

const col = (r, k) => [r[0][k], r[1][k], r[2][k]];
for (const j of joints) {
  let c;
  if (j.perAxis) {
    // Jolt's SixDOF rotation is q_1^* q_2 in the constraint frames, split as swing * twist about x: RotationX is the
    // twist, RotationY / RotationZ the pyramid's swing angles (2 atan2(swing_y, swing_w), 2 atan2(swing_z,
    // swing_w)). The spec's 1D metric on axis 1 / 2 is the twist of the whole rotation about that axis; the two agree
    // when the twist about x is zero and differ by the twist's coupling otherwise (measured in the README).
    c = new Jolt.SixDOFConstraintSettings();
    c.mAxisX1 = v3(col(j.r1, 0));
    c.mAxisY1 = v3(col(j.r1, 1));
    c.mAxisX2 = v3(col(j.r2, 0));
    c.mAxisY2 = v3(col(j.r2, 1));
    c.mSwingType = Jolt.ESwingType_Pyramid;
    for (const axis of [Jolt.SixDOFConstraintSettings_EAxis_TranslationX, Jolt.SixDOFConstraintSettings_EAxis_TranslationY, Jolt.SixDOFConstraintSettings_EAxis_TranslationZ])
      c.MakeFixedAxis(axis);
    c.SetLimitedAxis(Jolt.SixDOFConstraintSettings_EAxis_RotationX, j.twistMin, j.twistMax);
    c.SetLimitedAxis(Jolt.SixDOFConstraintSettings_EAxis_RotationY, j.axes1[0], j.axes1[1]);
    c.SetLimitedAxis(Jolt.SixDOFConstraintSettings_EAxis_RotationZ, j.axes2[0], j.axes2[1]);
  } else {
    c = new Jolt.SwingTwistConstraintSettings();
    c.mTwistAxis1 = v3(col(j.r1, 0));
    c.mPlaneAxis1 = v3(col(j.r1, 1));
    c.mTwistAxis2 = v3(col(j.r2, 0));
    c.mPlaneAxis2 = v3(col(j.r2, 1));
    c.mSwingType = Jolt.ESwingType_Cone;
    c.mNormalHalfConeAngle = j.swing;
    c.mPlaneHalfConeAngle = j.swing;
    c.mTwistMinAngle = j.twistMin;
    c.mTwistMaxAngle = j.twistMax;
  }
  c.mSpace = Jolt.EConstraintSpace_WorldSpace;
  c.mPosition1 = rv3(j.p1);
  c.mPosition2 = rv3(j.p2);
  system.AddConstraint(c.Create(bodies[j.b1].body, bodies[j.b2].body));
  // Attachment points in each body's frame (body position + rotation), for the separation.
  for (const [side, p] of [['a1', j.p1], ['a2', j.p2]]) {
    const b = bodies[side === 'a1' ? j.b1 : j.b2];
    j[side] = apply(transpose(b.u), sub(p, b.t));
  }
}

const state = (b) => {
  const p = b.body.GetPosition(), q = b.body.GetRotation();
  return { t: [p.GetX(), p.GetY(), p.GetZ()], r: quatToMatrix([q.GetX(), q.GetY(), q.GetZ(), q.GetW()]) };
};
function kinetic() {
  let e = 0;
  for (const b of bodies) {
    const v = b.body.GetLinearVelocity(), w = b.body.GetAngularVelocity();
    const lin = [v.GetX(), v.GetY(), v.GetZ()], ang = [w.GetX(), w.GetY(), w.GetZ()];
    const s = state(b);
    // I_world = R I_body R^T with I_body from the motion properties' inverse inertia (diagonal in its own frame):
    // here from what was written, to stay independent of Jolt's internals.
    const m = b.motion;
    const rot = mul(s.r, quatToMatrix(m.inertiaOrientation ?? [0, 0, 0, 1]));
    const local = apply(transpose(rot), ang);
    const d = m.inertiaDiagonal ?? [0, 0, 0];
    e += 0.5 * m.mass * (lin[0] ** 2 + lin[1] ** 2 + lin[2] ** 2) + 0.5 * (d[0] * local[0] ** 2 + d[1] * local[1] ** 2 + d[2] * local[2] ** 2);
  }
  return e;
}
function separation() {
  let worst = 0;
  const states = bodies.map(state);
  for (const j of joints) {
    const s1 = states[j.b1], s2 = states[j.b2];
    const w1 = add(apply(s1.r, j.a1), s1.t), w2 = add(apply(s2.r, j.a2), s2.t);
    const d = norm(sub(w1, w2));
    if (d / height > (j.worst ?? 0)) j.worstStep = currentStep;
    j.worst = Math.max(j.worst ?? 0, d / height);
    j.final = d / height;
    worst = Math.max(worst, d);
  }
  return { worst, states };
}

const steps = Math.round(opt.seconds * opt.hz);
const energies = [];
let nan = false;
let currentStep = 0;
for (let step = 1; step <= steps; ++step) {
  currentStep = step;
  jolt.Step(1 / opt.hz, opt.substeps);
  const e = kinetic();
  const { worst, states } = separation();
  if (!Number.isFinite(e) || !Number.isFinite(worst) || states.some((s) => !s.t.every(Number.isFinite))) {
    nan = true;
    break;
  }
  energies.push(e);
  report.worstSeparation = Math.max(report.worstSeparation, worst / height);
  if (step === steps) report.finalSeparation = worst / height;
  // Sinking: the deepest hull vertex below the floor's top (contact penetration), and bodies that went through
  // it (every vertex deeper in the floor than --max-sink-end: more than contacts leave; a finger lying flat may rest
  // just below the top).
  let lowest = Infinity;
  bodies.forEach((b, i) => {
    let low = Infinity, high = -Infinity;
    for (const q of b.local) {
      const y = apply(states[i].r, q)[1] + states[i].t[1];
      low = Math.min(low, y);
      high = Math.max(high, y);
    }
    lowest = Math.min(lowest, low);
    if (high < floorTop - opt.maxSinkEnd && !b.through) {
      b.through = true;
      ++report.throughFloor;
    }
  });
  report.worstSink = Math.max(report.worstSink, (floorTop - lowest) / height);
  if (step === steps) report.finalSinkMetres = Math.max(0, floorTop - lowest);
}
if (nan) report.failures.push({ why: 'NaN or infinity in the simulation' });
if (!(report.restSeparation <= opt.maxRestMismatch && report.restAngle <= opt.maxRestMismatch))
  report.failures.push({ why: `a joint's attachment frames differ in the rest pose by ${report.restSeparation} of the height and ${report.restAngle} rad (limit ${opt.maxRestMismatch})` });
report.peakEnergy = Math.max(0, ...energies);
report.finalEnergy = energies.length ? energies[energies.length - 1] : NaN;
let last = -1;
energies.forEach((e, k) => {
  if (e > opt.maxEnergyRatio * report.peakEnergy) last = k;
});
report.settleSeconds = (last + 1) / opt.hz;
if (!nan) {
  if (!(report.worstSeparation <= opt.maxSeparationRun))
    report.failures.push({ why: `a joint's attachment points separated by ${report.worstSeparation} of the height during the run (limit ${opt.maxSeparationRun})` });
  if (!(report.finalSeparation <= opt.maxSeparationEnd))
    report.failures.push({ why: `a joint's attachment points are ${report.finalSeparation} of the height apart at the end (limit ${opt.maxSeparationEnd})` });
  if (report.throughFloor > 0) report.failures.push({ why: `${report.throughFloor} bodies went through the floor` });
  if (!(report.finalSinkMetres <= opt.maxSinkEnd))
    report.failures.push({ why: `a hull vertex rests ${report.finalSinkMetres} m deep in the floor at the end (limit ${opt.maxSinkEnd} m)` });
  if (!(report.finalEnergy <= opt.maxEnergyRatio * report.peakEnergy))
    report.failures.push({ why: `kinetic energy at the end ${report.finalEnergy} J is above ${opt.maxEnergyRatio} of its peak ${report.peakEnergy} J` });
}
// The three joints that separated most, for diagnosis.
report.worstJoints = [...joints]
  .sort((a, b) => (b.worst ?? 0) - (a.worst ?? 0))
  .slice(0, 3)
  .map((j) => ({ name: j.name, bodies: [bodies[j.b1].name, bodies[j.b2].name], atSeconds: (j.worstStep ?? 0) / opt.hz, worst: j.worst ?? 0, final: j.final ?? 0, ...(j.perAxis ? { swing1: j.axes1, swing2: j.axes2 } : { swing: j.swing }), twist: [j.twistMin, j.twistMax] }));
// The three joints furthest apart at the end.
report.finalWorstJoints = [...joints]
  .sort((a, b) => (b.final ?? 0) - (a.final ?? 0))
  .slice(0, 3)
  .map((j) => ({ name: j.name, bodies: [bodies[j.b1].name, bodies[j.b2].name], final: j.final ?? 0 }));
process.stdout.write(JSON.stringify(report, null, 1) + '\n');
process.exit(report.failures.length === 0 ? 0 : 1);

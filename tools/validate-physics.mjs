#!/usr/bin/env node
// Validates every glTF physics extension object in a .gltf/.glb file against the stored JSON Schemas (ajv,
// draft 2020-12, the core glTF schemas registered), and checks the indices those objects hold.
//   node tools/validate-physics.mjs FILE.gltf|FILE.glb [--specs DIR]
// DIR defaults to ../../shared/specs relative to this script (gltf-physics/schema + gltf-core-schema).
// Checked objects:
//   /extensions/KHR_physics_rigid_bodies            glTF.KHR_physics_rigid_bodies.schema.json
//   /extensions/KHR_implicit_shapes                 glTF.KHR_implicit_shapes.schema.json
//   /nodes/N/extensions/KHR_physics_rigid_bodies    node.KHR_physics_rigid_bodies.schema.json
//   OMI_physics_body / OMI_physics_shape            structure of the 2024 OMI revision (no stored schema):
//                                                   shape { type, <type>: {...} }, convex/trimesh mesh index,
//                                                   body { motion: { type }, collider: { shape }, trigger }
// The stored geometry schema takes exactly one of "shape" or "node"; the later draft revision (Blender exporter,
// Babylon loader) writes "mesh" instead. The schema is patched here to accept exactly one of shape/node/mesh, with
// "mesh" a glTFid; every index (mesh, node, shape, collisionFilter, physicsMaterial, joint) is range-checked.
// Prints JSON { file, numErrors, numChecked, errors: [{ pointer, message }] }.
// Exit: 0 no errors; 1 errors; 2 usage or I/O error.
// Also a module: judge(args) returns { status, out, err }, what the command prints and its exit code, for
// tools/judge-server.mjs. Relative paths (the file, --specs) resolve against process.cwd().
import { readFileSync, readdirSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { Fail, makeJudge, runAsCommand } from './judge-command.mjs';

const here = dirname(fileURLToPath(import.meta.url));
function fail(message) {
  throw new Fail(message);
}

const require = createRequire(join(here, '..', 'node_modules', 'placeholder.js'));
let Ajv2020;  // once loaded; a failed load is retried by the next call
function loadAjv() {
  if (Ajv2020) return;
  try {
    Ajv2020 = require('ajv/dist/2020').default;
  } catch (e) {
    fail(`cannot load ajv from node_modules (run tools/setup): ${e.message}`);
  }
}

// --- schemas -------------------------------------------------------------------------------------------------
const ajvOptions = { strict: true, allErrors: true, allowUnionTypes: true, strictTypes: false, strictRequired: false };
const schemaIds = ['glTF.KHR_physics_rigid_bodies.schema.json', 'glTF.KHR_implicit_shapes.schema.json', 'node.KHR_physics_rigid_bodies.schema.json'];
// Compiled validators by the exact names and texts of every *.schema.json in both schema folders (and the options):
// a hit is the same compilation of the same bytes. Registering and compiling the core + physics schemas is most of
// a call's time. Failed compilations are not stored. Oldest entries go first beyond kMaxCompiled.
const compiled = new Map();
const kMaxCompiled = 8;

// { names, texts } of the folder's *.schema.json, sorted by name; throws when the folder or a file cannot be read.
function readFolder(folder) {
  const names = readdirSync(folder).filter((n) => n.endsWith('.schema.json')).sort();
  return { names, texts: names.map((n) => readFileSync(join(folder, n), 'utf8')) };
}

function compileSchemas(specs) {
  const folders = [join(specs, 'gltf-core-schema'), join(specs, 'gltf-physics', 'schema')];
  // Read both folders first for the key; when one cannot be read, take the uncached path below (the command's own
  // sequence), which fails at the same place with the same message as it always did.
  let read;
  try {
    read = folders.map(readFolder);
  } catch {
    read = undefined;
  }
  const key = read && JSON.stringify([ajvOptions, read]);
  if (key !== undefined && compiled.has(key)) return compiled.get(key);

  const ajv = new Ajv2020(ajvOptions);
  // Annotation keywords of the glTF schemas (ajv itself still understands joint.drive's draft-04 "dependencies").
  for (const keyword of ['gltf_detailedDescription', 'gltf_sectionDescription', 'gltf_uriType', 'gltf_webgl'])
    ajv.addKeyword({ keyword, schemaType: ['string', 'object', 'array', 'boolean'] });
  function loadFolder(k) {
    if (read) return read[k].texts.map((text) => JSON.parse(text));
    let names;
    try {
      names = readdirSync(folders[k]).filter((n) => n.endsWith('.schema.json')).sort();
    } catch (e) {
      fail(`cannot list ${folders[k]}: ${e.message}`);
    }
    return names.map((n) => JSON.parse(readFileSync(join(folders[k], n), 'utf8')));
  }
  try {
    for (const schema of loadFolder(0)) ajv.addSchema(schema);
    for (const schema of loadFolder(1)) {
      if (schema.$id === 'geometry.schema.json') {
        schema.properties.mesh = { allOf: [{ $ref: 'glTFid.schema.json' }], description: 'The index of a mesh (later draft revision).' };
        schema.oneOf = [{ required: ['shape'] }, { required: ['node'] }, { required: ['mesh'] }];
      }
      ajv.addSchema(schema);
    }
  } catch (e) {
    if (e instanceof Fail) throw e;
    fail(`schemas rejected: ${e.message}`);
  }
  const validators = {};
  for (const id of schemaIds) {
    try {
      validators[id] = ajv.getSchema(id);
      if (!validators[id]) throw new Error('not found');
    } catch (e) {
      fail(`schema ${id}: ${e.message}`);
    }
  }
  if (key !== undefined) {
    if (compiled.size >= kMaxCompiled) compiled.delete(compiled.keys().next().value);
    compiled.set(key, validators);
  }
  return validators;
}

// --- checks --------------------------------------------------------------------------------------------------
// { errors, checked } of the document.
function checkDocument(gltf, validators) {
  const errors = [];
  let checked = 0;
  const err = (pointer, message) => errors.push({ pointer, message });
  function schemaCheck(id, value, pointer) {
    ++checked;
    const validate = validators[id];
    if (!validate(value)) for (const e of validate.errors) err(pointer + e.instancePath, `${e.message} ${JSON.stringify(e.params)}`);
  }
  const count = (key) => (Array.isArray(gltf[key]) ? gltf[key].length : 0);
  function index(value, limit, pointer, what) {
    if (value === undefined) return;
    if (!Number.isInteger(value) || value < 0 || value >= limit) err(pointer, `${what} index ${value} out of range [0, ${limit})`);
  }
  const rootKhr = gltf.extensions?.KHR_physics_rigid_bodies;
  const shapesKhr = gltf.extensions?.KHR_implicit_shapes;
  if (rootKhr !== undefined) schemaCheck('glTF.KHR_physics_rigid_bodies.schema.json', rootKhr, '/extensions/KHR_physics_rigid_bodies');
  if (shapesKhr !== undefined) schemaCheck('glTF.KHR_implicit_shapes.schema.json', shapesKhr, '/extensions/KHR_implicit_shapes');
  const filters = rootKhr?.collisionFilters?.length ?? 0;
  const materials = rootKhr?.physicsMaterials?.length ?? 0;
  const joints = rootKhr?.physicsJoints?.length ?? 0;
  const implicitShapes = shapesKhr?.shapes?.length ?? 0;
  const omiShapes = gltf.extensions?.OMI_physics_shape?.shapes;
  const used = new Set(gltf.extensionsUsed ?? []);
  const required = new Set(gltf.extensionsRequired ?? []);

  function geometryIndices(geometry, pointer) {
    if (!geometry) return;
    index(geometry.mesh, count('meshes'), `${pointer}/mesh`, 'mesh');
    index(geometry.node, count('nodes'), `${pointer}/node`, 'node');
    index(geometry.shape, implicitShapes, `${pointer}/shape`, 'KHR_implicit_shapes shape');
  }

  (gltf.nodes ?? []).forEach((node, n) => {
    const khr = node.extensions?.KHR_physics_rigid_bodies;
    const pointer = `/nodes/${n}/extensions/KHR_physics_rigid_bodies`;
    if (khr !== undefined) {
      schemaCheck('node.KHR_physics_rigid_bodies.schema.json', khr, pointer);
      geometryIndices(khr.collider?.geometry, `${pointer}/collider/geometry`);
      geometryIndices(khr.trigger?.geometry, `${pointer}/trigger/geometry`);
      index(khr.collider?.collisionFilter, filters, `${pointer}/collider/collisionFilter`, 'collisionFilter');
      index(khr.trigger?.collisionFilter, filters, `${pointer}/trigger/collisionFilter`, 'collisionFilter');
      index(khr.collider?.physicsMaterial, materials, `${pointer}/collider/physicsMaterial`, 'physicsMaterial');
      index(khr.joint?.joint, joints, `${pointer}/joint/joint`, 'physicsJoint');
      index(khr.joint?.connectedNode, count('nodes'), `${pointer}/joint/connectedNode`, 'node');
    }
    const omi = node.extensions?.OMI_physics_body;
    const op = `/nodes/${n}/extensions/OMI_physics_body`;
    if (omi !== undefined) {
      ++checked;
      if (typeof omi !== 'object' || omi === null || Array.isArray(omi)) err(op, 'must be an object');
      else {
        if (omi.motion !== undefined && !['static', 'kinematic', 'dynamic'].includes(omi.motion?.type))
          err(`${op}/motion/type`, `must be static, kinematic or dynamic, not ${JSON.stringify(omi.motion?.type)}`);
        for (const part of ['collider', 'trigger'])
          if (omi[part] !== undefined) index(omi[part].shape, omiShapes?.length ?? 0, `${op}/${part}/shape`, 'OMI shape');
        if (omi.motion?.mass !== undefined && !(omi.motion.mass >= 0)) err(`${op}/motion/mass`, 'must be >= 0');
        for (const [key, n2] of [['centerOfMass', 3], ['inertiaDiagonal', 3], ['inertiaOrientation', 4], ['linearVelocity', 3], ['angularVelocity', 3]]) {
          const v = omi.motion?.[key];
          if (v !== undefined && (!Array.isArray(v) || v.length !== n2 || !v.every((x) => typeof x === 'number')))
            err(`${op}/motion/${key}`, `must be ${n2} numbers`);
        }
      }
    }
  });
  if (omiShapes !== undefined) {
    ++checked;
    if (!Array.isArray(omiShapes) || omiShapes.length === 0) err('/extensions/OMI_physics_shape/shapes', 'must be a non-empty array');
    else omiShapes.forEach((shape, s) => {
      const p = `/extensions/OMI_physics_shape/shapes/${s}`;
      const types = ['box', 'sphere', 'capsule', 'cylinder', 'convex', 'trimesh'];
      if (!types.includes(shape.type)) err(`${p}/type`, `must be one of ${types.join(', ')}`);
      else if (typeof shape[shape.type] !== 'object') err(`${p}/${shape.type}`, 'missing the object named by type');
      else if (shape.type === 'convex' || shape.type === 'trimesh') index(shape[shape.type].mesh, count('meshes'), `${p}/${shape.type}/mesh`, 'mesh');
    });
  }
  // Extension lists: every physics extension present must be declared, and none required.
  const present = new Set();
  if (rootKhr !== undefined || (gltf.nodes ?? []).some((n) => n.extensions?.KHR_physics_rigid_bodies)) present.add('KHR_physics_rigid_bodies');
  if (shapesKhr !== undefined) present.add('KHR_implicit_shapes');
  if ((gltf.nodes ?? []).some((n) => n.extensions?.OMI_physics_body)) present.add('OMI_physics_body');
  if (omiShapes !== undefined) present.add('OMI_physics_shape');
  for (const name of present) {
    if (!used.has(name)) err('/extensionsUsed', `${name} is used but not listed`);
    if (required.has(name)) err('/extensionsRequired', `${name} must not be required (Blender refuses the file)`);
  }
  for (const key of ['extensionsUsed', 'extensionsRequired'])
    if (Array.isArray(gltf[key]) && gltf[key].length === 0) err(`/${key}`, 'empty array');
  return { errors, checked };
}

function run(args, write) {
  let specs = join(here, '..', '..', 'shared', 'specs');
  const positional = [];
  for (let i = 0; i < args.length; ++i) {
    if (args[i] === '--specs') specs = args[++i];
    else if (args[i].startsWith('-')) fail(`unknown option ${args[i]}`);
    else positional.push(args[i]);
  }
  if (positional.length !== 1 || !specs) fail('usage: node tools/validate-physics.mjs FILE.gltf|FILE.glb [--specs DIR]');
  const file = resolve(positional[0]);
  loadAjv();

  // --- the document ----------------------------------------------------------------------------------------------
  let bytes;
  try {
    bytes = readFileSync(file);
  } catch (e) {
    fail(`cannot read ${positional[0]}: ${e.message}`);
  }
  let gltf;
  try {
    if (bytes.length >= 12 && bytes.readUInt32LE(0) === 0x46546c67) {
      const length = bytes.readUInt32LE(12);
      if (bytes.readUInt32LE(16) !== 0x4e4f534a) throw new Error('first GLB chunk is not JSON');
      gltf = JSON.parse(bytes.subarray(20, 20 + length).toString('utf8'));
    } else {
      gltf = JSON.parse(bytes.toString('utf8'));
    }
  } catch (e) {
    fail(`${positional[0]}: not a glTF: ${e.message}`);
  }

  const { errors, checked } = checkDocument(gltf, compileSchemas(specs));
  write(`${JSON.stringify({ file: positional[0], numErrors: errors.length, numChecked: checked, errors }, null, 2)}\n`);
  return errors.length ? 1 : 0;
}

// judge(args, stdinText) -> { status, out, err }: what the command prints and its exit code (tools/judge-command.mjs).
export const judge = makeJudge('validate-physics', run);

await runAsCommand(import.meta.url, judge);

#!/usr/bin/env node
// Validates JSON files against a JSON Schema (draft 2020-12) with ajv in strict mode, reporting every error.
//   node tools/validate-json.mjs SCHEMA.json FILE.json [FILE.json ...] [--ref OTHER.schema.json ...]
// --ref adds schemas that SCHEMA.json refers to by $id. ajv and ajv-formats are loaded from ../node_modules
// (relative to this script), installed by tools/setup.
// Exit: 0 all valid; 1 some file invalid (one line per error: "FILE: instancePath: message {details}", and
// "FILE: valid" for the others); 2 usage or I/O error (unreadable
// file, malformed JSON, a schema ajv rejects, missing node_modules).
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const usage = 'usage: node tools/validate-json.mjs SCHEMA.json FILE.json [FILE.json ...] [--ref OTHER.schema.json ...]';

function fail(message) {
  process.stderr.write(`validate-json: ${message}\n`);
  process.exit(2);
}

const positional = [];
const refs = [];
const args = process.argv.slice(2);
for (let i = 0; i < args.length; ++i) {
  if (args[i] === '--ref') {
    if (i + 1 >= args.length) fail(`--ref needs a file\n${usage}`);
    refs.push(args[++i]);
  } else if (args[i] === '--help' || args[i] === '-h') {
    process.stdout.write(`${usage}\n`);
    process.exit(0);
  } else if (args[i].startsWith('--')) {
    fail(`unknown option ${args[i]}\n${usage}`);
  } else {
    positional.push(args[i]);
  }
}
if (positional.length < 2) fail(usage);
const [schemaPath, ...dataPaths] = positional;

function readJson(path) {
  let text;
  try {
    text = readFileSync(path, 'utf8');
  } catch (e) {
    fail(`cannot read ${path}: ${e.message}`);
  }
  try {
    return JSON.parse(text);
  } catch (e) {
    fail(`${path}: not valid JSON: ${e.message}`);
  }
}

const require = createRequire(join(dirname(fileURLToPath(import.meta.url)), '..', 'node_modules', 'placeholder.js'));
let Ajv2020, addFormats;
try {
  Ajv2020 = require('ajv/dist/2020').default;
  addFormats = require('ajv-formats').default ?? require('ajv-formats');
} catch (e) {
  fail(`cannot load ajv / ajv-formats from node_modules (run tools/setup): ${e.message}`);
}

// strict: unknown keywords, ignored types and the like in a schema are errors, so a typo cannot weaken it.
// allowUnionTypes: "type": [..] lists are standard 2020-12 and used for open scalar maps.
const ajv = new Ajv2020({ strict: true, allErrors: true, allowUnionTypes: true });
addFormats(ajv);

let validate;
try {
  for (const ref of refs) ajv.addSchema(readJson(ref));
  validate = ajv.compile(readJson(schemaPath));
} catch (e) {
  fail(`${schemaPath}: schema rejected: ${e.message}`);
}

// Read every file first, so an unreadable one is exit 2 even when an earlier one is invalid.
const documents = dataPaths.map((path) => [path, readJson(path)]);
let invalid = 0;
for (const [path, data] of documents) {
  if (validate(data)) {
    process.stdout.write(`${path}: valid\n`);
    continue;
  }
  ++invalid;
  for (const error of validate.errors) {
    const where = error.instancePath === '' ? '/' : error.instancePath;
    process.stdout.write(`${path}: ${where}: ${error.message} ${JSON.stringify(error.params)}\n`);
  }
}
process.exit(invalid ? 1 : 0);

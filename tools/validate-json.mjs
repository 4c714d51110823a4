#!/usr/bin/env node
// Validates JSON files against a JSON Schema (draft 2020-12) with ajv in strict mode, reporting every error.
//   node tools/validate-json.mjs SCHEMA.json FILE.json [FILE.json ...] [--ref OTHER.schema.json ...]
// --ref adds schemas that SCHEMA.json refers to by $id. ajv and ajv-formats are loaded from ../node_modules
// (relative to this script), installed by tools/setup.
// Exit: 0 all valid; 1 some file invalid (one line per error: "FILE: instancePath: message {details}", and
// "FILE: valid" for the others); 2 usage or I/O error (unreadable
// file, malformed JSON, a schema ajv rejects, missing node_modules).
// Also a module: judge(args) returns { status, out, err }, what the command prints and its exit code, for
// tools/judge-server.mjs. Relative paths resolve against process.cwd().
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { Fail, makeJudge, runAsCommand } from './judge-command.mjs';

const usage = 'usage: node tools/validate-json.mjs SCHEMA.json FILE.json [FILE.json ...] [--ref OTHER.schema.json ...]';

function fail(message) {
  throw new Fail(message);
}

const require = createRequire(join(dirname(fileURLToPath(import.meta.url)), '..', 'node_modules', 'placeholder.js'));
let modules;  // { Ajv2020, addFormats } once loaded; a failed load is retried by the next call
function loadModules() {
  if (modules) return modules;
  try {
    const Ajv2020 = require('ajv/dist/2020').default;
    const addFormats = require('ajv-formats').default ?? require('ajv-formats');
    modules = { Ajv2020, addFormats };
  } catch (e) {
    fail(`cannot load ajv / ajv-formats from node_modules (run tools/setup): ${e.message}`);
  }
  return modules;
}

// strict: unknown keywords, ignored types and the like in a schema are errors, so a typo cannot weaken it.
// allowUnionTypes: "type": [..] lists are standard 2020-12 and used for open scalar maps.
const ajvOptions = { strict: true, allErrors: true, allowUnionTypes: true };

// Compiled validators by the exact texts of the --ref files and the schema (in that order) and the options: a hit
// is the same compilation of the same bytes. Compiling is most of a call's time (0.3-0.6 s for the proxy schema).
// Failed compilations are not stored. Oldest entries go first beyond kMaxCompiled.
const compiled = new Map();
const kMaxCompiled = 16;

// `text` when given (already read), else the file; fail() with the command's messages.
function readJson(path, text) {
  if (text === undefined) {
    try {
      text = readFileSync(path, 'utf8');
    } catch (e) {
      fail(`cannot read ${path}: ${e.message}`);
    }
  }
  try {
    return JSON.parse(text);
  } catch (e) {
    fail(`${path}: not valid JSON: ${e.message}`);
  }
}

function compileSchema(schemaPath, refs) {
  // Read every schema text first for the key; when one is unreadable, take the uncached path, which fails at the
  // same file with the same message as it always did.
  let texts = [];
  try {
    for (const path of [...refs, schemaPath]) texts.push(readFileSync(path, 'utf8'));
  } catch {
    texts = undefined;
  }
  const key = texts && JSON.stringify([ajvOptions, refs.length, texts]);
  if (key !== undefined && compiled.has(key)) return compiled.get(key);
  const { Ajv2020, addFormats } = loadModules();
  const ajv = new Ajv2020(ajvOptions);
  addFormats(ajv);
  let validate;
  try {
    refs.forEach((ref, i) => ajv.addSchema(readJson(ref, texts?.[i])));
    validate = ajv.compile(readJson(schemaPath, texts?.[refs.length]));
  } catch (e) {
    if (e instanceof Fail) throw e;
    fail(`${schemaPath}: schema rejected: ${e.message}`);
  }
  if (key !== undefined) {
    if (compiled.size >= kMaxCompiled) compiled.delete(compiled.keys().next().value);
    compiled.set(key, validate);
  }
  return validate;
}

function run(args, write) {
  const positional = [];
  const refs = [];
  for (let i = 0; i < args.length; ++i) {
    if (args[i] === '--ref') {
      if (i + 1 >= args.length) fail(`--ref needs a file\n${usage}`);
      refs.push(args[++i]);
    } else if (args[i] === '--help' || args[i] === '-h') {
      write(`${usage}\n`);
      return 0;
    } else if (args[i].startsWith('--')) {
      fail(`unknown option ${args[i]}\n${usage}`);
    } else {
      positional.push(args[i]);
    }
  }
  if (positional.length < 2) fail(usage);
  const [schemaPath, ...dataPaths] = positional;

  loadModules();  // before any file is read, as the command always did
  const validate = compileSchema(schemaPath, refs);

  // Read every file first, so an unreadable one is exit 2 even when an earlier one is invalid.
  const documents = dataPaths.map((path) => [path, readJson(path)]);
  let invalid = 0;
  for (const [path, data] of documents) {
    if (validate(data)) {
      write(`${path}: valid\n`);
      continue;
    }
    ++invalid;
    for (const error of validate.errors) {
      const where = error.instancePath === '' ? '/' : error.instancePath;
      write(`${path}: ${where}: ${error.message} ${JSON.stringify(error.params)}\n`);
    }
  }
  return invalid ? 1 : 0;
}

// judge(args, stdinText) -> { status, out, err }: what the command prints and its exit code (tools/judge-command.mjs).
export const judge = makeJudge('validate-json', run);

await runAsCommand(import.meta.url, judge);

#!/usr/bin/env node
// Runs the Khronos glTF validator (npm gltf-validator, from ../node_modules relative to this script) on a .gltf or
// .glb file, loading external buffers and images relative to the file's folder.
//   node tools/validate-gltf.mjs FILE.gltf|FILE.glb
// Prints a JSON summary to stdout: { file, numErrors, numWarnings, numInfos, numHints, truncated,
// errors: [{ code, message, pointer }], warnings: [...] }.
// Exit: 0 when numErrors == 0; 1 when the validator found errors; 2 usage or I/O error (or the validator refused
// the input outright, e.g. an unrecognisable format).
// Also a module: judge(args) returns { status, out, err }, what the command prints and its exit code, for
// tools/judge-server.mjs. Relative paths resolve against process.cwd().
import { readFile } from 'node:fs/promises';
import { createRequire } from 'node:module';
import { basename, dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { Fail, makeJudge, runAsCommand } from './judge-command.mjs';

function fail(message) {
  throw new Fail(message);
}

const require = createRequire(join(dirname(fileURLToPath(import.meta.url)), '..', 'node_modules', 'placeholder.js'));
let validator;  // the gltf-validator module once loaded (it keeps no state between validateBytes calls)

async function run(args, write) {
  if (args.length !== 1 || args[0].startsWith('-')) fail('usage: node tools/validate-gltf.mjs FILE.gltf|FILE.glb');
  const file = resolve(args[0]);
  const folder = dirname(file);

  if (!validator) {
    try {
      validator = require('gltf-validator');
    } catch (e) {
      fail(`cannot load gltf-validator from node_modules (run tools/setup): ${e.message}`);
    }
  }

  let bytes;
  try {
    bytes = new Uint8Array(await readFile(file));
  } catch (e) {
    fail(`cannot read ${args[0]}: ${e.message}`);
  }

  const lower = file.toLowerCase();
  const options = {
    uri: basename(file),
    maxIssues: 0,  // 0: no limit
    externalResourceFunction: async (uri) => new Uint8Array(await readFile(resolve(folder, decodeURIComponent(uri)))),
  };
  if (lower.endsWith('.glb')) options.format = 'glb';
  else if (lower.endsWith('.gltf')) options.format = 'gltf';

  let report;
  try {
    report = await validator.validateBytes(bytes, options);
  } catch (e) {
    fail(`${args[0]}: validator refused the input: ${e}`);
  }

  const issues = report.issues;
  const pick = (severity) =>
    issues.messages.filter((m) => m.severity === severity).map((m) => ({ code: m.code, message: m.message, pointer: m.pointer ?? null }));
  const summary = {
    file: args[0],
    numErrors: issues.numErrors,
    numWarnings: issues.numWarnings,
    numInfos: issues.numInfos,
    numHints: issues.numHints,
    truncated: issues.truncated,
    errors: pick(0),
    warnings: pick(1),
  };
  write(`${JSON.stringify(summary, null, 2)}\n`);
  return issues.numErrors === 0 ? 0 : 1;
}

// judge(args, stdinText) -> { status, out, err }: what the command prints and its exit code (tools/judge-command.mjs).
export const judge = makeJudge('validate-gltf', run);

await runAsCommand(import.meta.url, judge);

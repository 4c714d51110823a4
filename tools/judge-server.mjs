#!/usr/bin/env node
// Serves the outside judges tools/validate-gltf.mjs, validate-json.mjs and validate-physics.mjs from one long-lived
// node process, so a test pays neither node's start-up nor loading gltf-validator / ajv nor (through the scripts'
// own content-keyed caches) compiling the same schemas again: tests/support/test_env.cpp (runProcess) asks here
// first when PROXYCOOK_JUDGE_SERVER names the socket, and spawns node itself when this fails.
//   node tools/judge-server.mjs SOCKET_PATH
// Protocol, one request per connection on the Unix-domain socket: the client sends one JSON line
//   { "script": "validate-json.mjs", "args": [...], "stdin": "...", "cwd": "/abs", "dir": "/abs/tools" }
// ("dir", optional: the tools folder the client means; another checkout's is not served) and reads one JSON line
//   { "status": N, "out": "...", "err": "..." }
// until the server closes the connection. status is the command's exit code, out/err the exact text it would print.
// status -1: not served (an unknown script, another tools folder, a bad request, a cwd that does not exist); the
// client runs the command itself. "crashed": true: the judge threw (a bug, not a verdict; the command would have died
// with a stack trace and exit 1): status 2 and the message in err, and the client runs the command itself so that it
// sees exactly what the command does.
// Requests run one at a time, each in its cwd (process.chdir, restored after), so no two share global state.
// Exits on SIGTERM / SIGINT / SIGHUP and when its parent process dies (checked every second), removing the socket.
import { realpathSync, rmSync } from 'node:fs';
import { createServer } from 'node:net';
import { dirname } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const served = ['validate-gltf.mjs', 'validate-json.mjs', 'validate-physics.mjs'];

if (process.argv.length !== 3 || process.argv[2].startsWith('-')) {
  process.stderr.write('usage: node tools/judge-server.mjs SOCKET_PATH\n');
  process.exit(2);
}
const socketPath = process.argv[2];

// Importing runs none of the commands (each runs only as the main script); it loads their modules once.
const judges = new Map();
for (const name of served) judges.set(name, (await import(new URL(name, import.meta.url).href)).judge);
const realHere = realpathSync(here);
const homeCwd = process.cwd();

function sameFolder(dir) {
  try {
    return realpathSync(dir) === realHere;
  } catch {
    return false;
  }
}

async function answer(line) {
  let request;
  try {
    request = JSON.parse(line);
  } catch (e) {
    return { status: -1, out: '', err: `judge-server: bad request: ${e.message}\n` };
  }
  const { script, args, stdin, cwd, dir } = request ?? {};
  const judge = judges.get(script);
  if (!judge || !Array.isArray(args) || !args.every((a) => typeof a === 'string') || typeof cwd !== 'string' ||
      (stdin !== undefined && typeof stdin !== 'string') || (dir !== undefined && !sameFolder(dir)))
    return { status: -1, out: '', err: `judge-server: not served: ${JSON.stringify(script)}\n` };
  try {
    process.chdir(cwd);
  } catch (e) {
    return { status: -1, out: '', err: `judge-server: cannot enter ${cwd}: ${e.message}\n` };
  }
  try {
    const { status, out, err } = await judge(args, stdin ?? '');
    return { status, out, err };
  } catch (e) {
    return { status: 2, out: '', err: `${script.replace(/\.mjs$/, '')}: ${e?.stack ?? e}\n`, crashed: true };
  } finally {
    process.chdir(homeCwd);
  }
}

// One request at a time: each connection's request joins this chain.
let queue = Promise.resolve();
const server = createServer((socket) => {
  let buffer = '';
  let taken = false;
  socket.setEncoding('utf8');
  socket.on('error', () => socket.destroy());
  socket.on('data', (chunk) => {
    if (taken) return;
    buffer += chunk;
    const end = buffer.indexOf('\n');
    if (end < 0) return;
    taken = true;
    const line = buffer.slice(0, end);
    buffer = '';
    queue = queue.then(async () => {
      let response;
      try {
        response = JSON.stringify(await answer(line));
      } catch (e) {
        response = JSON.stringify({ status: -1, out: '', err: `judge-server: ${e?.stack ?? e}\n` });
      }
      if (!socket.destroyed) socket.end(`${response}\n`);
    });
  });
});

function shutdown() {
  server.close();
  rmSync(socketPath, { force: true });
  process.exit(0);
}
for (const signal of ['SIGTERM', 'SIGINT', 'SIGHUP']) process.on(signal, shutdown);
// A stray asynchronous failure (say a judge's leftover callback) must not take the server down with it.
process.on('uncaughtException', (e) => process.stderr.write(`judge-server: uncaught: ${e?.stack ?? e}\n`));
process.on('unhandledRejection', (e) => process.stderr.write(`judge-server: unhandled rejection: ${e?.stack ?? e}\n`));
const parent = process.ppid;
setInterval(() => {
  if (process.ppid !== parent) shutdown();
}, 1000);

rmSync(socketPath, { force: true });  // a stale socket of a server that was killed
server.on('error', (e) => {
  process.stderr.write(`judge-server: ${e.message}\n`);
  process.exit(1);
});
server.listen(socketPath);

// What the validators (tools/validate-gltf.mjs, validate-json.mjs, validate-physics.mjs) share: their judge()
// wrapper, which tools/judge-server.mjs calls, and running it as the command.
import { realpathSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

// A usage or I/O error: judge() turns it into exit 2 with "NAME: message" on stderr.
export class Fail extends Error {}

// judge(args, stdinText) -> { status, out, err } for a validator whose run(args, write) returns its exit status (or a
// promise of it), writes its report through write(), and throws Fail for usage and I/O errors; whatever it wrote
// before a Fail is kept. Other exceptions (a bug) propagate. The validators read no stdin.
export function makeJudge(name, run) {
  return async (args, stdinText = '') => {
    void stdinText;
    const out = [];
    try {
      const status = await run(args, (text) => out.push(text));
      return { status, out: out.join(''), err: '' };
    } catch (e) {
      if (!(e instanceof Fail)) throw e;
      return { status: 2, out: out.join(''), err: `${name}: ${e.message}\n` };
    }
  };
}

// Runs judge on the command line's arguments when the module at moduleUrl is the script node was started with (not
// when it is imported, as by the judge server).
export async function runAsCommand(moduleUrl, judge) {
  let isMain = false;
  try {
    isMain = realpathSync(process.argv[1]) === realpathSync(fileURLToPath(moduleUrl));
  } catch {
    isMain = false;
  }
  if (!isMain) return;
  const { status, out, err } = await judge(process.argv.slice(2));
  // exitCode, not process.exit(): exiting at once could cut a long report written to a pipe at 64 KiB.
  process.stdout.write(out);
  process.stderr.write(err);
  process.exitCode = status;
}

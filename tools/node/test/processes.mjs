// The child processes of one Node test file: each is started with its output collected and its
// exit awaited, and whatever still runs when the file's tests end is killed before the scratch
// folder is removed, so a failed assertion never leaves a vehicle or a bridge behind.
import { after } from "node:test";
import { spawn } from "node:child_process";
import { rmSync } from "node:fs";
import { setTimeout as sleep } from "node:timers/promises";

// `dir` is removed after the processes have exited; `beforeKill` (optional) runs first, e.g. to
// close a browser that holds a connection to one of them.
export function processGroup(dir, beforeKill) {
  const running = [];
  after(async () => {
    if (beforeKill) await beforeKill();
    for (const p of running) if (p.exitCode === null && p.signalCode === null) p.kill("SIGKILL");
    await Promise.all(running.map((p) => p.exited));
    rmSync(dir, { recursive: true, force: true });
  });
  const adopt = (p, label) => {
    p.label = label;
    p.exited = new Promise((resolve) => p.on("exit", (code, signal) => resolve({ code, signal })));
    running.push(p);
    return p;
  };
  return {
    // A process whose stdout and stderr are collected, interleaved, in `p.output`.
    start(label, command, args, options = {}) {
      const p = adopt(spawn(command, args, { stdio: ["ignore", "pipe", "pipe"], ...options }), label);
      p.output = "";
      p.stdout.on("data", (d) => (p.output += d));
      p.stderr.on("data", (d) => (p.output += d));
      return p;
    },
    // A process spawned by the caller with its own stdio.
    adopt,
  };
}

// Polls `check` until it returns a truthy value (returned), or fails naming `what`.
export async function until(what, check, timeoutMs = 30000, pollMs = 50) {
  const end = Date.now() + timeoutMs;
  for (;;) {
    const v = await check();
    if (v) return v;
    if (Date.now() > end) throw new Error(`timed out waiting for ${what}`);
    await sleep(pollMs);
  }
}

// What `hitch foxglove` costs, in one real-time HIL run (docs/foxglove.md, "Cost"):
//  phase A, PHASE_S seconds: the HIL, the vehicle graph, and `hitch monitor --json` as the one
//           observer (it stays for both phases);
//  phase B, PHASE_S seconds: plus `hitch foxglove`, a Foxglove client (@foxglove/ws-protocol)
//           subscribed to every channel and the bench page in headless Chromium.
// Prints, per phase, the median and max of the controllers' solve times (ControlCommand, each
// control sample once) and of each graph component's execution time (HealthReport), and for
// phase B the bridge's CPU use (utime + stime from /proc) and the DDS-to-client latency of
// VehicleState (its stamp, the graph's CLOCK_MONOTONIC, to the client's process.hrtime).
//
// usage: HITCH_BIN=build/bin/hitch HITCH_SOURCE_DIR=. [PHASE_S=30] node tools/node/bench/bridge_cost.mjs
import { spawn, execFileSync } from "node:child_process";
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { setTimeout as sleep } from "node:timers/promises";
import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";
import puppeteer from "puppeteer-core";

const { FoxgloveClient } = wsProtocol;
const hitch = process.env.HITCH_BIN;
const source = process.env.HITCH_SOURCE_DIR;
const phaseS = Number(process.env.PHASE_S ?? 30);
const dir = mkdtempSync(join(tmpdir(), "hitch-cost-"));
const out = join(dir, "out");
const scenario = join(dir, "drive.yaml");
writeFileSync(scenario, readFileSync(join(source, "hil/scenarios/paper-default.yaml"), "utf8").replace("settle_s: 5", `settle_s: 5\nduration_s: ${2 * phaseS + 20}`));
const processes = [];
function start(args) {
  const p = spawn(hitch, args, { cwd: source, stdio: ["ignore", "pipe", "pipe"] });
  p.output = "";
  p.stderr.on("data", (d) => (p.output += d));
  processes.push(p);
  return p;
}
const cleanup = () => { for (const p of processes) if (p.exitCode === null) p.kill("SIGKILL"); };
process.on("exit", () => { cleanup(); rmSync(dir, { recursive: true, force: true }); });

start(["hil", "run", "--realtime", "--vehicle", "external", "--scenario", scenario, "--out", out, "--no-plots"]);
while (!["can.sock", "gps-tractor", "gps-trailer"].every((f) => existsSync(join(out, f)))) await sleep(50);
start(["run", "--deployment", "deployments/hil-realtime.yaml", "--io-base", out]);
await sleep(8000);  // the graph engaged and tracking

let phase = "A";
const solves = { A: new Map(), B: new Map() };
const exec = { A: {}, B: {} };
const monitor = start(["monitor", "--json", "--period-s", "0.1"]);
let buffered = "";
monitor.stdout.on("data", (d) => {
  buffered += d;
  let nl;
  while ((nl = buffered.indexOf("\n")) >= 0) {
    const line = buffered.slice(0, nl);
    buffered = buffered.slice(nl + 1);
    let s;
    try { s = JSON.parse(line); } catch { continue; }
    if (s.command && s.solver) solves[phase].set(s.command.sample, [s.solver.tractor_solve_us, s.solver.trailer_solve_us]);
    for (const [name, h] of Object.entries(s.health ?? {})) {
      const e = (exec[phase][name] ??= new Map());
      e.set(h.heartbeat, [h.exec_mean_ns, h.exec_max_ns]);
    }
  }
});
await sleep(phaseS * 1000);

phase = "B";
const bridge = start(["foxglove", "--port", "0"]);
let port;
bridge.stdout.on("data", (d) => { const m = /ws:\/\/127\.0\.0\.1:(\d+)/.exec(String(d)); if (m) port = Number(m[1]); });
while (!port) await sleep(50);
const latencies = [];
const client = new FoxgloveClient({ ws: new WebSocket(`ws://127.0.0.1:${port}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const subs = new Map();
client.on("advertise", (channels) => { for (const c of channels) subs.set(client.subscribe(c.id), c.topic); });
client.on("message", ({ subscriptionId, data }) => {
  if (subs.get(subscriptionId) !== "/hitch/vehicle_state") return;
  const now = process.hrtime.bigint();
  const s = JSON.parse(new TextDecoder().decode(data));
  latencies.push(Number(now - BigInt(s.stamp_ns)) / 1e6);
});
const browser = await puppeteer.launch({ executablePath: "/usr/bin/chromium", headless: true, args: ["--no-sandbox", "--disable-gpu"] });
const page = await browser.newPage();
await page.goto(`http://127.0.0.1:${port}/`);
const cpu = () => { const f = readFileSync(`/proc/${bridge.pid}/stat`, "utf8").split(") ")[1].split(" "); return (Number(f[11]) + Number(f[12])) / 100; };
await sleep(2000);
const cpu0 = cpu(), t0 = Date.now();
await sleep(phaseS * 1000);
const cpuS = cpu() - cpu0, wallS = (Date.now() - t0) / 1000;
const drawn = await page.evaluate(() => window.hitchBench.drawn);
await browser.close();
client.close();

const q = (xs, p) => { const s = [...xs].sort((a, b) => a - b); return s[Math.min(s.length - 1, Math.floor(p * s.length))]; };
const med = (xs) => q(xs, 0.5);
console.log(`phases of ${phaseS} s; A: HIL + graph + hitch monitor; B: and hitch foxglove, a Foxglove client on every channel, the page in Chromium`);
for (const ph of ["A", "B"]) {
  const t = [...solves[ph].values()].map((v) => v[0] / 1000), r = [...solves[ph].values()].map((v) => v[1] / 1000);
  console.log(`${ph}: ${t.length} control samples; tractor solve median ${med(t).toFixed(2)} ms max ${Math.max(...t).toFixed(2)} ms; ` +
              `trailer solve median ${med(r).toFixed(2)} ms max ${Math.max(...r).toFixed(2)} ms`);
  for (const [name, e] of Object.entries(exec[ph])) {
    const means = [...e.values()].map((v) => v[0] / 1000), maxes = [...e.values()].map((v) => v[1] / 1000);
    console.log(`${ph}:   ${name.padEnd(12)} exec mean (median over reports) ${med(means).toFixed(1)} us, max ${Math.max(...maxes).toFixed(1)} us`);
  }
}
console.log(`B: bridge CPU ${(100 * cpuS / wallS).toFixed(1)} % of one core over ${wallS.toFixed(1)} s; ` +
            `VehicleState DDS-to-client latency p50 ${q(latencies, 0.5).toFixed(2)} ms p99 ${q(latencies, 0.99).toFixed(2)} ms ` +
            `max ${Math.max(...latencies).toFixed(2)} ms (${latencies.length} messages); the page drew ${drawn} frames`);
cleanup();
process.exit(0);

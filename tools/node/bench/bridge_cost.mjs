// What `hitch foxglove` costs, in one real-time HIL run (docs/foxglove.md, "Cost"):
//  phase A, PHASE_S seconds: the HIL, the vehicle graph, and `hitch monitor --json` as the one
//           observer (it stays for both phases);
//  phase B, PHASE_S seconds: plus `hitch foxglove`, a Foxglove client (@foxglove/ws-protocol)
//           subscribed to every channel and the bench page in headless Chromium.
// Prints, per phase, the median and max of the controllers' solve times (ControlCommand, each
// control sample once) and of each graph component's execution time (HealthReport), and for
// phase B the bridge's CPU use (utime + stime from /proc) and the latency of VehicleState:
//  - to the Foxglove client (Node): from its stamp (the graph's CLOCK_MONOTONIC when it made the
//    sample) to the client's process.hrtime (CLOCK_MONOTONIC too) when its message arrived;
//  - to the browser: the page cannot read CLOCK_MONOTONIC, only the wall clock (CLOCK_REALTIME).
//    On one machine every process sees the same CLOCK_REALTIME - CLOCK_MONOTONIC offset, which
//    this script reads (where Date.now(), whole milliseconds, ticks over, against
//    process.hrtime) as the page loads; the page anchors its own wall clock the same way at load
//    (performance.now() plus its origin's wall time at ticks of Date.now()). Page time - offset
//    - stamp is then monotonic time elapsed, whatever NTP does to the wall clock meanwhile. The
//    page's side is read in its own WebSocket message event, before the page's handler, and
//    split at the bridge's take (the message frame's timestamp, the bridge's CLOCK_REALTIME,
//    with the offset interpolated between the load and the end) into DDS (graph to bridge) and
//    the bridge, WebSocket and browser.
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
// CLOCK_REALTIME - CLOCK_MONOTONIC [ms] now, at 21 ticks of Date.now(): the median, and the
// monotonic time [ms] it was read at. The offset moves when NTP slews the wall clock, so it is
// read where it is used (at the page's load and at the end; the script prints how far it moved).
function wallOffset() {
  const offsets = [];
  for (let i = 0; i < 21; ++i) {
    const d0 = Date.now();
    let d;
    while ((d = Date.now()) === d0);
    offsets.push(d - Number(process.hrtime.bigint()) / 1e6);
  }
  offsets.sort((a, b) => a - b);
  return { ms: offsets[10], spreadUs: (offsets[20] - offsets[0]) * 1000, atMs: Number(process.hrtime.bigint()) / 1e6 };
}

const browser = await puppeteer.launch({ executablePath: "/usr/bin/chromium", headless: true, args: ["--no-sandbox", "--disable-gpu"] });
const page = await browser.newPage();
// Every VehicleState the page receives: (the page's wall time [ms], the bridge's take [ns], the
// graph's stamp [ns]), taken in a message listener added when the page opens its socket.
await page.evaluateOnNewDocument(() => {
  const Native = window.WebSocket;
  window.hitchLatency = [];
  // The wall time of performance.now()'s zero, at five ticks of Date.now(): the median.
  const edges = [];
  for (let i = 0; i < 5; ++i) {
    const d0 = Date.now();
    let d;
    while ((d = Date.now()) === d0);
    edges.push(d - performance.now());
  }
  const originMs = edges.sort((a, b) => a - b)[2];
  window.WebSocket = function (url, protocols) {
    const ws = new Native(url, protocols);
    ws.addEventListener("message", (ev) => {
      const nowMs = originMs + performance.now();
      if (!(ev.data instanceof ArrayBuffer)) return;
      const bytes = new Uint8Array(ev.data);
      if (bytes[0] !== 1) return;
      const text = new TextDecoder().decode(bytes.subarray(13));
      if (!text.includes('"tractor_gps"')) return;  // /hitch/vehicle_state only
      const takeNs = new DataView(ev.data).getBigUint64(5, true);
      window.hitchLatency.push([nowMs, Number(takeNs), JSON.parse(text).stamp_ns]);
    });
    return ws;
  };
  window.WebSocket.prototype = Native.prototype;
  Object.assign(window.WebSocket, { CONNECTING: 0, OPEN: 1, CLOSING: 2, CLOSED: 3 });
});
const atLoad = wallOffset();  // the page anchors its wall clock as it loads
await page.goto(`http://127.0.0.1:${port}/`);
const cpu = () => { const f = readFileSync(`/proc/${bridge.pid}/stat`, "utf8").split(") ")[1].split(" "); return (Number(f[11]) + Number(f[12])) / 100; };
await sleep(2000);
const cpu0 = cpu(), t0 = Date.now();
await sleep(phaseS * 1000);
const cpuS = cpu() - cpu0, wallS = (Date.now() - t0) / 1000;
const drawn = await page.evaluate(() => window.hitchBench.drawn);
const inPage = await page.evaluate(() => window.hitchLatency);
const atEnd = wallOffset();
// The page's clock is performance.now() (CLOCK_MONOTONIC) plus the wall offset at its load, so
// page time - stamp - that offset is monotonic time elapsed. The bridge's take is the wall
// clock at the take: the offset then, interpolated between the load and the end.
const offsetAt = (monoMs) => atLoad.ms + (atEnd.ms - atLoad.ms) * (monoMs - atLoad.atMs) / (atEnd.atMs - atLoad.atMs);
const browserMs = inPage.map(([now, , stamp]) => now - atLoad.ms - stamp / 1e6);
const ddsMs = inPage.map(([, take, stamp]) => take / 1e6 - offsetAt(stamp / 1e6) - stamp / 1e6);
const bridgeToPageMs = browserMs.map((total, i) => total - ddsMs[i]);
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
const fig = (xs) => `p50 ${q(xs, 0.5).toFixed(2)} ms p99 ${q(xs, 0.99).toFixed(2)} ms max ${Math.max(...xs).toFixed(2)} ms`;
console.log(`B: VehicleState graph-to-browser (CLOCK_REALTIME - CLOCK_MONOTONIC ${atLoad.ms.toFixed(3)} ms at the page's load, readings within ` +
            `${atLoad.spreadUs.toFixed(1)} us, ${(atEnd.ms - atLoad.ms).toFixed(3)} ms more ${((atEnd.atMs - atLoad.atMs) / 1000).toFixed(1)} s later) ` +
            `${fig(browserMs)} (${browserMs.length} messages); of it graph-to-bridge (DDS) ${fig(ddsMs)}, bridge-to-page ${fig(bridgeToPageMs)}`);
console.log(`load average during the run: ${readFileSync("/proc/loadavg", "utf8").split(" ").slice(0, 3).join(" ")}`);
cleanup();
process.exit(0);

// `hitch foxglove` during a real-time HIL run, with Foxglove's official client
// (@foxglove/ws-protocol over ws): the advertised channels and schemas, subscriptions, every
// message valid against its schema (and Foxglove's own for the well-known types), values
// against the run (positions on the run's path, the mode), the operator service refusing a
// call without the token, bad input answered on its own connection only, a client that never
// reads dropped at the bridge's 4 MiB limit without slowing the others or the vehicle, the page and 404s over HTTP, and SIGTERM.
//
// HITCH_BIN: the hitch executable; HITCH_SOURCE_DIR: the repository (deployments, scenario).
import { test } from "node:test";
import assert from "node:assert/strict";
import { spawn, execFileSync } from "node:child_process";
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import http from "node:http";
import { join } from "node:path";
import { createRequire } from "node:module";
import { setTimeout as sleep } from "node:timers/promises";

import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";
import Ajv from "ajv";

import { processGroup, until } from "./processes.mjs";

const { FoxgloveClient } = wsProtocol;
const foxgloveSchemas = createRequire(import.meta.url)("@foxglove/schemas/jsonschema");
const hitch = process.env.HITCH_BIN;
const source = process.env.HITCH_SOURCE_DIR;
assert.ok(hitch && source, "HITCH_BIN and HITCH_SOURCE_DIR must be set");

const dir = mkdtempSync(join(tmpdir(), "hitch-foxglove-"));
const out = join(dir, "out");
const scenarioFile = join(dir, "drive.yaml");
writeFileSync(scenarioFile, readFileSync(join(source, "tests/system/data/short-drive.yaml"), "utf8").replace("duration_s: 12", "duration_s: 120"));
const keyFile = join(dir, "operator.key");
execFileSync(hitch, ["command", "keygen", "--key", keyFile], { stdio: "ignore" });

const children = processGroup(dir);
const start = (name, args) => children.start(name, hitch, args, { cwd: source });

// The run: the HIL alone, the vehicle graph against it, then the bridge.
const hil = start("hil", ["hil", "run", "--realtime", "--vehicle", "external", "--scenario", scenarioFile, "--out", out, "--no-plots"]);
await until("the HIL's endpoints", () => ["can.sock", "gps-tractor", "gps-trailer"].every((f) => existsSync(join(out, f))));
start("vehicle", ["run", "--deployment", "deployments/hil-realtime.yaml", "--io-base", out]);
// A client queue of 256 KiB (default 4 MiB: foxglove_bridge_test's SlowClientTest), so that the
// vehicle's telemetry (about 70 kB/s per client) fills a stalled client's in seconds.
const bridge = start("bridge", ["foxglove", "--port", "0", "--scenario", scenarioFile, "--allow-commands", "--key", keyFile,
                                "--client-queue-kib", "256"]);
const banner = await until("the bridge's banner", () => /ws:\/\/127\.0\.0\.1:(\d+)[\s\S]*token ([0-9a-f]{32})/.exec(bridge.output));
const port = Number(banner[1]);
const token = banner[2];
const path = readFileSync(join(out, "path.csv"), "utf8").trim().split("\n").slice(1).map((l) => l.split(",").map(Number));

function connect() {
  const client = new FoxgloveClient({ ws: new WebSocket(`ws://127.0.0.1:${port}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  const c = { client, channels: null, services: null, serverInfo: null, received: {}, statuses: [], failures: [], responses: [] };
  c.subs = new Map();
  client.on("serverInfo", (s) => (c.serverInfo = s));
  client.on("advertise", (channels) => (c.channels = channels));
  client.on("advertiseServices", (services) => (c.services = services));
  client.on("status", (s) => c.statuses.push(s));
  client.on("serviceCallFailure", (f) => c.failures.push(f));
  client.on("serviceCallResponse", (r) => c.responses.push(r));
  client.on("message", ({ subscriptionId, timestamp, data }) => {
    const channel = c.subs.get(subscriptionId);
    const value = JSON.parse(new TextDecoder().decode(data));
    (c.received[channel.topic] ??= []).push({ t: timestamp, value, at: Date.now() });
  });
  c.subscribeAll = () => {
    for (const ch of c.channels) c.subs.set(client.subscribe(ch.id), ch);
  };
  c.closed = new Promise((resolve) => client.on("close", resolve));
  return c;
}

const good = connect();
await until("advertise", () => good.channels && good.services && good.serverInfo);
good.subscribeAll();

test("serverInfo, advertised channels with JSON Schemas, the operator service", () => {
  assert.equal(good.serverInfo.name, "hitch");
  assert.deepEqual(good.serverInfo.capabilities, ["services"]);
  assert.deepEqual(good.channels.map((c) => c.topic), [
    "/hitch/vehicle_state", "/hitch/control_command", "/hitch/supervisor_status", "/hitch/plan/tractor",
    "/hitch/plan/trailer", "/hitch/health", "/hitch/events", "/tf", "/scene", "/gps/tractor", "/gps/trailer", "/log",
  ]);
  for (const c of good.channels) {
    assert.equal(c.encoding, "json");
    assert.equal(c.schemaEncoding, "jsonschema");
    assert.equal(JSON.parse(c.schema).title, c.schemaName);
  }
  assert.deepEqual(good.services.map((s) => s.name), ["/hitch/operator_command"]);
});

test("every topic's messages validate against their schemas; values agree with the run", async () => {
  await until("messages on the vehicle's topics", () =>
    ["/hitch/vehicle_state", "/hitch/control_command", "/hitch/supervisor_status", "/hitch/plan/tractor", "/hitch/plan/trailer",
     "/hitch/health", "/tf", "/scene", "/gps/tractor", "/gps/trailer"].every((t) => (good.received[t]?.length ?? 0) >= 3), 40000);
  const ajv = new Ajv({ strict: false, allErrors: true });
  const official = { "foxglove.FrameTransforms": foxgloveSchemas.FrameTransforms, "foxglove.SceneUpdate": foxgloveSchemas.SceneUpdate,
                     "foxglove.LocationFix": foxgloveSchemas.LocationFix, "foxglove.Log": foxgloveSchemas.Log };
  let checked = 0;
  for (const c of good.channels) {
    const own = ajv.compile(JSON.parse(c.schema));
    const theirs = official[c.schemaName] ? ajv.compile(official[c.schemaName]) : null;
    for (const m of good.received[c.topic] ?? []) {
      assert.ok(own(m.value), `${c.topic}: ${ajv.errorsText(own.errors)} in ${JSON.stringify(m.value).slice(0, 300)}`);
      if (theirs) assert.ok(theirs(m.value), `${c.topic} vs ${c.schemaName}: ${ajv.errorsText(theirs.errors)}`);
      ++checked;
    }
  }
  assert.ok(checked > 50, `${checked} messages checked`);
  // The scenario's path (latched, first on /scene) is the run's path.csv.
  const scenePath = good.received["/scene"][0].value.entities.find((e) => e.id === "path").lines[0].points;
  for (const p of scenePath) {
    const d = Math.min(...path.map(([, x, y]) => Math.hypot(p.x - x, p.y - y)));
    assert.ok(d < 0.1, `scene path point ${p.x},${p.y} is ${d} m from path.csv`);
  }
  // Both bodies on the path (within the 1 m corridor), the transforms and fixes from the same state.
  for (const { value: s } of good.received["/hitch/vehicle_state"]) {
    for (const [x, y] of [[s.tractor_x_m, s.tractor_y_m], [s.trailer_x_m, s.trailer_y_m]]) {
      const d = Math.min(...path.map(([, px, py]) => Math.hypot(x - px, y - py)));
      assert.ok(d < 1.0, `(${x}, ${y}) is ${d} m off the path`);
    }
    assert.equal(s.tractor_gps.fix_quality, 4, "RTK fixed");
  }
  const states = good.received["/hitch/vehicle_state"].map((m) => m.value);
  const tf = good.received["/tf"].map((m) => m.value.transforms[0].translation.x);
  assert.ok(states.some((s) => tf.includes(s.tractor_x_m)), "a /tf transform carries a received state's position");
  // Both planned trajectories: from the bodies' positions ahead along the path (the first
  // straight), as the controllers' model predicts them from the newest plans.
  const withPlans = good.received["/scene"].map((m) => m.value.entities.find((e) => e.id === "plans")).filter((e) => e && e.lines.length === 2);
  assert.ok(withPlans.length >= 3, `${withPlans.length} scene updates with both plans`);
    for (const plans of withPlans) {
    for (const l of plans.lines) {
      assert.ok(l.points.length > 10, `${l.points.length} predicted points`);
      for (const p of l.points) {
        const d = Math.min(...path.map(([, x, y]) => Math.hypot(p.x - x, p.y - y)));
        assert.ok(d < 1.0, `predicted (${p.x}, ${p.y}) is ${d} m off the path`);
      }
    }
  }
  // Held at the state's speed (about 1 m/s once moving) over the horizon: metres ahead.
  await until("a moving vehicle's plans", () => good.received["/scene"].slice(-5).some((m) => {
    const plans = m.value.entities.find((e) => e.id === "plans");
    return plans && plans.lines.some((l) => Math.hypot(l.points.at(-1).x - l.points[0].x, l.points.at(-1).y - l.points[0].y) > 2.0);
  }), 20000);
  const status = good.received["/hitch/supervisor_status"].map((m) => m.value).filter((s) => s.source === "SUPERVISOR_GRAPH").at(-1);
  assert.ok(["COOPERATIVE", "SAFE_STOP"].includes(status.mode), status.mode);
  assert.ok(status.engaged);
  const speeds = good.received["/hitch/control_command"].map((m) => m.value.speed_mps);
  assert.ok(speeds.some((v) => v > 0.1), "the vehicle is commanded to drive");
  const fix = good.received["/gps/tractor"].at(-1).value;
  assert.ok(Math.abs(fix.latitude - 50.864) < 0.01 && Math.abs(fix.longitude - 4.679) < 0.01, JSON.stringify(fix));
});

test("the operator service refuses a call without the token and signs one with it", async () => {
  const service = good.services[0];
  const call = (callId, request) =>
    good.client.sendServiceCallRequest({ serviceId: service.id, callId, encoding: "json", data: new TextEncoder().encode(JSON.stringify(request)) });
  call(1, { command: "stop" });
  call(2, { token: "0".repeat(32), command: "stop" });
  await until("two refusals", () => good.failures.length >= 2, 5000);
  for (const f of good.failures) assert.match(f.message, /refused: the call carries no valid token/);
  assert.match(bridge.output, /operator command refused: no token/);
  assert.match(bridge.output, /operator command refused: wrong token/);
  // With the token it reaches DDS, signed with a key the vehicle does not hold: refused there.
  call(3, { token, command: "ack" });
  await until("a verdict", () => good.responses.length >= 1 || good.failures.length >= 3, 15000);
  assert.equal(good.responses.length, 1, JSON.stringify(good.failures));
  const r = JSON.parse(new TextDecoder().decode(good.responses[0].data));
  assert.equal(r.accepted, false);
  assert.notEqual(r.result, "error", r.text);
});

test("bad input is answered on its own connection and leaves the others alone", async () => {
  const raw = new WebSocket(`ws://127.0.0.1:${port}`, ["foxglove.websocket.v1"]);
  const statuses = [];
  raw.on("message", (d, binary) => { if (!binary) { const m = JSON.parse(d); if (m.op === "status") statuses.push(m.message); } });
  await new Promise((resolve) => raw.on("open", resolve));
  raw.send("{not json");
  raw.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1, channelId: 999 }] }));
  raw.send(JSON.stringify({ op: "unsubscribe", subscriptionIds: [77] }));
  raw.send(JSON.stringify({ op: "getParameters", parameterNames: [] }));
  raw.send(Buffer.from([0x07, 1, 2]));
  raw.send(Buffer.from([0x02, 1, 0]));
  await until("six errors", () => statuses.length >= 6, 5000);
  assert.match(statuses.join("\n"), /malformed message/);
  assert.match(statuses.join("\n"), /unknown channel id 999/);
  assert.match(statuses.join("\n"), /unknown subscription id 77/);
  assert.match(statuses.join("\n"), /unsupported operation "getParameters"/);
  assert.match(statuses.join("\n"), /unknown binary opcode 0x07/);
  assert.match(statuses.join("\n"), /shorter than its header/);
  // An oversized frame closes that connection with 1009.
  const closed = new Promise((resolve) => raw.on("close", (code) => resolve(code)));
  raw.send("x".repeat(200 * 1024));
  assert.equal(await closed, 1009);
  // A handshake without the subprotocol is refused.
  const plain = new WebSocket(`ws://127.0.0.1:${port}`);
  const refused = await new Promise((resolve) => { plain.on("unexpected-response", (req, res) => resolve(res.statusCode)); plain.on("error", () => resolve("error")); });
  assert.equal(refused, 400);
  // The good client still receives.
  const before = good.received["/hitch/vehicle_state"].length;
  await until("more states", () => good.received["/hitch/vehicle_state"].length > before + 5, 5000);
});

test("HTTP: the page at /, 404 elsewhere, 405 for other methods", async () => {
  const page = await fetch(`http://127.0.0.1:${port}/`);
  assert.equal(page.status, 200);
  const html = await page.text();
  assert.match(html, /<title>hitch bench<\/title>/);
  assert.doesNotMatch(html, /<script[^>]+src=|<link[^>]+href=|https?:\/\//, "self-contained: nothing from the network");
  // Sent as written (fetch would normalise the dots away).
  const status = (p) => new Promise((resolve, reject) =>
    http.get({ host: "127.0.0.1", port, path: p }, (res) => { res.resume(); resolve(res.statusCode); }).on("error", reject));
  for (const p of ["/etc/passwd", "/../../etc/passwd", "/index.js", "/%2e%2e/%2e%2e/etc/passwd", "/?x=" + "a".repeat(3000)]) {
    assert.equal(await status(p), p.startsWith("/?") ? 200 : 404, p);
  }
  assert.equal((await fetch(`http://127.0.0.1:${port}/`, { method: "POST", body: "x" })).status, 405);
});

// A WebSocket client that subscribes to every channel and then never reads (argv: port, the
// channel ids as JSON): raw sockets, so that its receive buffer can be small.
const stalledClient = `
import json, socket, sys, time
port, ids = int(sys.argv[1]), json.loads(sys.argv[2])
s = socket.socket()
s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
s.connect(("127.0.0.1", port))
s.sendall(b"GET / HTTP/1.1\\r\\nHost: 127.0.0.1\\r\\nUpgrade: websocket\\r\\nConnection: Upgrade\\r\\n"
          b"Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\\r\\nSec-WebSocket-Version: 13\\r\\n"
          b"Sec-WebSocket-Protocol: foxglove.websocket.v1\\r\\n\\r\\n")
head = b""
while b"\\r\\n\\r\\n" not in head:
    head += s.recv(1)
assert head.startswith(b"HTTP/1.1 101"), head
text = json.dumps({"op": "subscribe", "subscriptions": [{"id": i, "channelId": i} for i in ids]}).encode()
mask = b"\\x01\\x02\\x03\\x04"
frame = bytes([0x81, 0x80 | 126]) + len(text).to_bytes(2, "big") + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(text))
s.sendall(frame)
print("subscribed", flush=True)
while True:
    time.sleep(1)
`;

test("a client that never reads has its messages dropped at the queue limit; the others and the vehicle are not slowed", async () => {
  const count = (topic) => good.received[topic]?.length ?? 0;
  const rates = async (ms) => {
    const n0 = { state: count("/hitch/vehicle_state"), command: count("/hitch/control_command") };
    await sleep(ms);
    return { state: (count("/hitch/vehicle_state") - n0.state) / (ms / 1000), command: (count("/hitch/control_command") - n0.command) / (ms / 1000) };
  };
  // The vehicle's own figures from its health reports, per component.
  const health = () => {
    const by = {};
    for (const { value: h } of good.received["/hitch/health"] ?? []) by[h.component] = h;
    return by;
  };
  const alone = await rates(3000);
  const healthBefore = health();
  // Subscribes to everything and never reads, on a socket whose kernel receive buffer is 4 KiB
  // (Node cannot set SO_RCVBUF; the kernel's autotuned buffers would hold megabytes first).
  const stalled = children.adopt(spawn("python3", ["-c", stalledClient, String(port), JSON.stringify(good.channels.map((c) => c.id))],
                                       { stdio: ["ignore", "pipe", "inherit"] }), "stalled");
  await new Promise((resolve) => stalled.stdout.once("data", resolve));  // "subscribed"
  const stalledAt = Date.now();
  const n0 = { state: count("/hitch/vehicle_state"), command: count("/hitch/control_command") };
  // The kernel's buffers, then the bridge's queue for it fill; then the bridge drops.
  const dropping = await until("the bridge dropping the stalled client's messages",
                               () => /client (\d+) is not reading: (\d+) bytes wait for it/.exec(bridge.output), 60000);
  const stalledS = (Date.now() - stalledAt) / 1000;
  const during = { state: (count("/hitch/vehicle_state") - n0.state) / stalledS, command: (count("/hitch/control_command") - n0.command) / stalledS };
  const withStalled = await rates(3000);
  const healthAfter = health();
  const overruns = (by) => Object.fromEntries(Object.entries(by).map(([c, h]) => [c, [h.overruns + h.cycle_slips, h.watchdog_expiries]]));
  console.log(`# stalled client dropped after ${stalledS.toFixed(1)} s with ${dropping[2]} bytes queued; states/s alone ${alone.state.toFixed(1)}, ` +
              `while it filled ${during.state.toFixed(1)}, while dropped ${withStalled.state.toFixed(1)}; commands/s ${alone.command.toFixed(1)}, ` +
              `${during.command.toFixed(1)}, ${withStalled.command.toFixed(1)}; [overruns + cycle slips, watchdog expiries] ${JSON.stringify(overruns(healthBefore))} ` +
              `then ${JSON.stringify(overruns(healthAfter))}`);
  assert.ok(Number(dropping[2]) > 256 * 1024 - 64 * 1024 && Number(dropping[2]) <= 256 * 1024, dropping[0]);
  assert.ok(alone.state > 10, `${alone.state} states/s alone (the estimator publishes at 20 Hz)`);
  for (const [what, r] of [["while its queue filled", during], ["while its messages are dropped", withStalled]]) {
    assert.ok(r.state > 0.8 * alone.state, `${r.state} states/s ${what}, ${alone.state} alone`);
    assert.ok(r.command > 0.8 * alone.command, `${r.command} commands/s ${what}, ${alone.command} alone`);
  }
  // The vehicle: every component still stepping and none in persistent overrun, still driving
  // in COOPERATIVE at its command rate (above). Single overruns and watchdog expiries come and
  // go on a shared 2-core VM with other load, with or without the bridge; they are printed.
  assert.ok(Object.keys(healthBefore).length >= 3, JSON.stringify(healthBefore));
  for (const [component, h] of Object.entries(healthBefore)) {
    const a = healthAfter[component];
    assert.ok(a.heartbeat > h.heartbeat, `${component} steps`);
    assert.equal(a.persistent_overrun, false, `${component} persistent overrun`);
  }
  const status = good.received["/hitch/supervisor_status"].map((m) => m.value).filter((s) => s.source === "SUPERVISOR_GRAPH").at(-1);
  assert.equal(status.mode, "COOPERATIVE");
  stalled.kill("SIGKILL");
  await stalled.exited;
});

test("SIGTERM stops the bridge cleanly (exit 143) and closes its clients", async () => {
  bridge.kill("SIGTERM");
  const { code } = await bridge.exited;
  assert.equal(code, 143, bridge.output);
  assert.match(bridge.output, /hitch foxglove: stopped; \d+ messages sent/);
  await good.closed;
});

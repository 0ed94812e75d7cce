// The bench page in headless Chromium (Debian's chromium, driven by puppeteer-core) during a
// real-time HIL run: it draws the path and the vehicle, a screenshot is saved; its GPS dropout
// button (with the token hitch foxglove printed) injects the fault into the HIL: the page shows
// the mode change and the HIL's summary.json the fault and the same mode change (the HIL reads the
// external vehicle's modes from DDS); its stop button stops the vehicle: the page shows STOPPED,
// the summary ends in STOPPED and the HIL's trace shows the vehicle come to rest.
//
// HITCH_BIN, HITCH_SOURCE_DIR; HITCH_SCREENSHOT: where to save the screenshot (default: the
// test's temporary folder). Skips when /usr/bin/chromium is missing.
import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { setTimeout as sleep } from "node:timers/promises";

import puppeteer from "puppeteer-core";

import { processGroup, until } from "./processes.mjs";

const chromium = "/usr/bin/chromium";
const hitch = process.env.HITCH_BIN;
const source = process.env.HITCH_SOURCE_DIR;
assert.ok(hitch && source, "HITCH_BIN and HITCH_SOURCE_DIR must be set");

const dir = mkdtempSync(join(tmpdir(), "hitch-page-"));
const out = join(dir, "out");
const screenshot = process.env.HITCH_SCREENSHOT || join(dir, "bench-page.png");
let browser;
const children = processGroup(dir, () => browser && browser.close());
const start = (args) => children.start(args[0], hitch, args, { cwd: source });

test("the page draws the vehicle, its fault button injects a GPS dropout, its stop button stops it", { skip: !existsSync(chromium) && `${chromium} is not installed` }, async () => {
  const scenario = join(dir, "drive.yaml");
  writeFileSync(scenario, readFileSync(join(source, "tests/system/data/short-drive.yaml"), "utf8").replace("duration_s: 12", "duration_s: 60"));
  const key = join(dir, "operator.key");
  execFileSync(hitch, ["command", "keygen", "--key", key], { stdio: "ignore" });
  const hil = start(["hil", "run", "--realtime", "--vehicle", "external", "--scenario", scenario, "--out", out, "--no-plots"]);
  await until("the HIL's endpoints", () => ["can.sock", "gps-tractor", "gps-trailer"].every((f) => existsSync(join(out, f))));
  start(["run", "--deployment", "deployments/hil-realtime.yaml", "--io-base", out, "--key", key]);
  const bridge = start(["foxglove", "--port", "0", "--scenario", scenario, "--allow-commands", "--key", key, "--hil-out", out]);
  const banner = await until("the bridge's banner", () => /ws:\/\/127\.0\.0\.1:(\d+)[\s\S]*token ([0-9a-f]{32})/.exec(bridge.output));
  const [, port, token] = banner;

  browser = await puppeteer.launch({ executablePath: chromium, headless: true, args: ["--no-sandbox", "--disable-gpu"] });
  const page = await browser.newPage();
  await page.setViewport({ width: 1300, height: 900 });
  const requests = [];
  page.on("request", (r) => requests.push(r.url()));
  await page.goto(`http://127.0.0.1:${port}/`);
  await page.waitForFunction(() => window.hitchBench.path.length > 10 && window.hitchBench.drawn > 5 &&
                                   window.hitchBench.mode === "COOPERATIVE" && window.hitchBench.error.length > 5 &&
                                   window.hitchBench.plans.length === 2, { timeout: 40000 });
  // Let the plots fill a little, then the screenshot.
  await sleep(3000);
  await page.screenshot({ path: screenshot });
  assert.ok(readFileSync(screenshot).length > 10000, "a screenshot with content");
  assert.deepEqual(requests.filter((u) => !u.startsWith(`http://127.0.0.1:${port}/`) && !u.startsWith("ws:")), [], "no request leaves the bridge");
  const drawn = await page.evaluate(() => ({ tractor: window.hitchBench.tractor, mode: document.getElementById("mode").textContent,
                                             gps: document.getElementById("gps-tractor").textContent }));
  assert.equal(drawn.mode, "COOPERATIVE");
  assert.match(drawn.gps, /^RTK fixed, \d+ sat/);
  assert.ok(Number.isFinite(drawn.tractor.x));

  // A fault button: a GPS dropout on the tractor's antenna, into the running HIL.
  await page.type("#token", token);
  await page.click('button[data-fault="gps_dropout"]');
  await page.waitForFunction(() => /fault gps_dropout: injected/.test(document.getElementById("fault-result").textContent), { timeout: 10000 });
  await page.waitForFunction(() => !["COOPERATIVE"].includes(document.getElementById("mode").textContent), { timeout: 10000 });
  const afterFault = await page.evaluate(() => ({ mode: document.getElementById("mode").textContent,
                                                  faults: document.getElementById("faults").textContent }));
  assert.equal(afterFault.mode, "DECENTRALIZED", JSON.stringify(afterFault));
  assert.match(afterFault.faults, /gps/);

  // The operator's stop, with the token.
  await page.click('button[data-c="stop"]');
  await page.waitForFunction(() => ["SAFE_STOP", "STOPPED"].includes(document.getElementById("mode").textContent), { timeout: 10000 });
  await page.waitForFunction(() => /stop: accepted/.test(document.getElementById("op-result").textContent), { timeout: 10000 });
  assert.match(bridge.output, /operator command stop accepted/);
  await sleep(4000);
  const finalMode = await page.evaluate(() => document.getElementById("mode").textContent);
  assert.equal(finalMode, "STOPPED");

  // The HIL's summary (kept when it is stopped by a signal) lists the injected fault; its trace
  // shows the vehicle drove, then came to rest.
  hil.kill("SIGTERM");
  await hil.exited;
  const summary = JSON.parse(readFileSync(join(out, "summary.json"), "utf8"));
  const injected = summary.faults.filter((f) => f.kind === "gps_dropout");
  assert.equal(injected.length, 1, JSON.stringify(summary.faults));
  assert.ok(injected[0].injected && injected[0].at_s > 5, JSON.stringify(injected[0]));
  // The mode timeline the vehicle published: engaged COOPERATIVE, DECENTRALIZED after the
  // dropout (within a second of it), then the operator's stop to STOPPED; the trace agrees.
  const modes = summary.modes.map((m) => m.mode);
  assert.equal(modes[0], "COOPERATIVE", JSON.stringify(summary.modes));
  const degraded = summary.modes.find((m) => m.mode === "DECENTRALIZED");
  assert.ok(degraded && degraded.t_s >= injected[0].at_s && degraded.t_s < injected[0].at_s + 1.0,
            `DECENTRALIZED after the dropout at ${injected[0].at_s} s: ${JSON.stringify(summary.modes)}`);
  assert.match(degraded.reason, /gps/i, JSON.stringify(degraded));
  assert.ok(modes.indexOf("SAFE_STOP") > modes.indexOf("DECENTRALIZED"), JSON.stringify(summary.modes));
  assert.equal(modes.at(-1), "STOPPED", JSON.stringify(summary.modes));
  assert.equal(summary.final_mode, "STOPPED");
  const rows = readFileSync(join(out, "trace.csv"), "utf8").trim().split("\n");
  const header = rows[0].split(",");
  const xi = header.indexOf("true_x_t_m"), yi = header.indexOf("true_y_t_m"), ti = header.indexOf("t_s");
  const mi = header.indexOf("mode");
  const cells = rows.slice(1).map((l) => l.split(","));
  assert.ok(cells.some((c) => c[mi] === "DECENTRALIZED") && cells.at(-1)[mi] === "STOPPED", "the trace's mode column");
  const pts = cells.map((c) => [Number(c[ti]), Number(c[xi]), Number(c[yi])]);
  const speed = (a, b) => Math.hypot(b[1] - a[1], b[2] - a[2]) / (b[0] - a[0]);
  const speeds = pts.slice(1).map((p, i) => speed(pts[i], p));
  assert.ok(Math.max(...speeds) > 0.5, `the vehicle drove (max ${Math.max(...speeds)} m/s)`);
  assert.ok(speeds.slice(-5).every((v) => v < 0.02), `at rest at the end: ${speeds.slice(-5)}`);
});

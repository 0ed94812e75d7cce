// `hitch foxglove --allow-commands` with DDS Security on: the bridge reads with its own
// identity (`bridge`, read-only), and each accepted operator call is published with the
// identity `operator-<--operator-id>`. Without that identity the call fails with the DDS
// Security error naming it (nothing is published); once `hitch security add-operator` made it,
// the same call reaches DDS (no supervisor runs here, so its verdict is no_supervisor).
//
// HITCH_BIN, HITCH_SOURCE_DIR.
import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { mkdtempSync, readFileSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";

import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";

import { processGroup, until } from "./processes.mjs";

const { FoxgloveClient } = wsProtocol;
const hitch = process.env.HITCH_BIN;
const source = process.env.HITCH_SOURCE_DIR;
assert.ok(hitch && source, "HITCH_BIN and HITCH_SOURCE_DIR must be set");

const dir = mkdtempSync(join(tmpdir(), "hitch-foxglove-secure-"));
const children = processGroup(dir);

test("operator calls need the operator-<id> identity under DDS Security", async () => {
  // A vehicle of its own partition and DDS domain, with the shipped topics: partitions do not
  // separate authentication, so on a shared domain the other secure tests' supervisors would
  // see (and audit) this vehicle's participants as foreign identities.
  const partition = `foxglove-secure-${process.pid}`;
  const config = join(dir, "dds.yaml");
  const shipped = readFileSync(join(source, "framework/dds/hitch-dds.yaml"), "utf8");
  if (!shipped.includes("domain_id: 0")) throw new Error("hitch-dds.yaml has no domain_id: 0 to replace");
  writeFileSync(config, shipped.replace("partition: hitch", `partition: ${partition}`).replace("domain_id: 0", "domain_id: 23"));
  const security = join(dir, "security");
  execFileSync(hitch, ["security", "init", security, "--vehicle", "foxglove-test", "--partition", partition], { stdio: "ignore" });
  const key = join(dir, "operator.key");
  execFileSync(hitch, ["command", "keygen", "--key", key], { stdio: "ignore" });

  const bridge = children.start("bridge", hitch, ["foxglove", "--port", "0", "--config", config, "--allow-commands", "--key", key, "--operator-id", "bench"],
                                { cwd: source, env: { ...process.env, HITCH_DDS_SECURITY_DIR: security } });
  const [, port, token] = await until("the bridge's banner", () => /ws:\/\/127\.0\.0\.1:(\d+)[\s\S]*token ([0-9a-f]{32})/.exec(bridge.output));

  const client = new FoxgloveClient({ ws: new WebSocket(`ws://127.0.0.1:${port}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  let services;
  const failures = [], responses = [];
  client.on("advertiseServices", (s) => (services = s));
  client.on("serviceCallFailure", (f) => failures.push(f));
  client.on("serviceCallResponse", (r) => responses.push(JSON.parse(new TextDecoder().decode(r.data))));
  await until("the operator service", () => services);
  const call = (callId) => client.sendServiceCallRequest({ serviceId: services[0].id, callId, encoding: "json",
                                                           data: new TextEncoder().encode(JSON.stringify({ token, command: "stop" })) });

  // No operator-bench identity yet: the call fails at DDS Security and names it.
  call(1);
  await until("a verdict", () => responses.length + failures.length >= 1);
  assert.deepEqual(failures, []);
  assert.equal(responses[0].accepted, false);
  assert.equal(responses[0].result, "error", JSON.stringify(responses[0]));
  assert.match(responses[0].text, /DDS Security/, responses[0].text);
  assert.match(responses[0].text, /operator-bench/, responses[0].text);

  // With it, the same call is published (no supervisor listens: no_supervisor).
  execFileSync(hitch, ["security", "add-operator", "bench", "--dir", security], { stdio: "ignore" });
  call(2);
  await until("a second verdict", () => responses.length >= 2, 30000);
  assert.equal(responses[1].accepted, false);
  assert.notEqual(responses[1].result, "error", JSON.stringify(responses[1]));
  assert.equal(responses[1].result, "no_supervisor", JSON.stringify(responses[1]));
  assert.match(responses[1].text, new RegExp(`no supervisor subscribed to hitch_operator_command in partition ${partition}`), responses[1].text);
  console.log(`# without the identity: ${responses[0].text}\n# with it: ${responses[1].text}`);
  assert.doesNotMatch(bridge.output, /DDS Security: .*bridge/, "the bridge's own identity was accepted");

  client.close();
  bridge.kill("SIGTERM");
  assert.equal((await bridge.exited).code, 143, bridge.output);
});

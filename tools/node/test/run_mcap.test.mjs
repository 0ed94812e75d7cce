// run.mcap of `hitch hil run`, read with Foxglove's official reader (@mcap/core): both readers
// accept it (CRCs checked), every channel has its schema, each message validates against the
// schema the file carries and against Foxglove's own for the well-known types, and counts,
// times and values agree with trace.csv and events.jsonl.
//
// HITCH_BIN: the hitch executable. HITCH_SOURCE_DIR: the repository (for the scenario).
import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { open } from "node:fs/promises";
import { tmpdir } from "node:os";
import { join } from "node:path";
import zlib from "node:zlib";

import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import Ajv from "ajv";
import { createRequire } from "node:module";
const foxgloveSchemas = createRequire(import.meta.url)("@foxglove/schemas/jsonschema");

const hitch = process.env.HITCH_BIN;
assert.ok(hitch, "HITCH_BIN must name the hitch executable");

const scenario = `name: mcap-check
seed: 3
speed_mps: 1.0
duration_s: 20
path:
  segments:
    - line: {length_m: 30}
supervisor:
  corridor_m: 1.0
faults:
  - {kind: gps_dropout, at_s: 8, duration_s: 3, antenna: tractor}
`;

const dir = mkdtempSync(join(tmpdir(), "hitch-mcap-"));
writeFileSync(join(dir, "scenario.yaml"), scenario);
execFileSync(hitch, ["hil", "run", "--scenario", join(dir, "scenario.yaml"), "--out", join(dir, "out"), "--no-plots"], {
  stdio: ["ignore", "ignore", "inherit"],
});
const out = join(dir, "out");
const bytes = readFileSync(join(out, "run.mcap"));
const trace = readFileSync(join(out, "trace.csv"), "utf8").trim().split("\n");
const header = trace[0].split(",");
const rows = trace.slice(1).map((line) => {
  const cells = line.split(",");
  return Object.fromEntries(header.map((h, i) => [h, cells[i]]));
});
const supervisorEvents = readFileSync(join(out, "events.jsonl"), "utf8")
  .trim()
  .split("\n")
  .map((l) => JSON.parse(l))
  .filter((e) => e.source === "supervisor");
const toNs = (t_s) => BigInt(Math.round(Number(t_s) * 1e9));

const perSample = ["/hitch/vehicle_state", "/hitch/control_command", "/hitch/supervisor_status", "/tf", "/gps/tractor", "/gps/trailer"];
const wellKnown = {
  "foxglove.FrameTransforms": foxgloveSchemas.FrameTransforms,
  "foxglove.SceneUpdate": foxgloveSchemas.SceneUpdate,
  "foxglove.LocationFix": foxgloveSchemas.LocationFix,
  "foxglove.Log": foxgloveSchemas.Log,
};

async function indexedReader() {
  const handle = await open(join(out, "run.mcap"));
  const size = BigInt((await handle.stat()).size);
  const readable = {
    size: async () => size,
    read: async (offset, length) => {
      const buffer = Buffer.alloc(Number(length));
      await handle.read(buffer, 0, Number(length), Number(offset));
      return new Uint8Array(buffer.buffer, buffer.byteOffset, buffer.byteLength);
    },
  };
  return { reader: await McapIndexedReader.Initialize({ readable }), handle };
}

test("the stream reader accepts every record and its CRCs", () => {
  const reader = new McapStreamReader({ validateCrcs: true });
  reader.append(new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength));
  const types = {};
  let record;
  let dataEnd;
  while ((record = reader.nextRecord())) {
    types[record.type] = (types[record.type] ?? 0) + 1;
    if (record.type === "DataEnd") dataEnd = record;
  }
  assert.ok(reader.done(), "the reader reached the closing magic");
  for (const t of ["Header", "Schema", "Channel", "Message", "DataEnd", "Statistics", "ChunkIndex", "SummaryOffset", "Footer", "Metadata"]) {
    assert.ok(types[t] > 0, `${t} present`);
  }
  // The readers do not check the data section's CRC: checked here over the bytes before DataEnd.
  const dataEndOffset = bytes.length - 8 - 29 - summaryLength(bytes) - 13;
  assert.equal(bytes[dataEndOffset], 0x0f);
  assert.equal(dataEnd.dataSectionCrc, zlib.crc32(bytes.subarray(0, dataEndOffset)));
});

function summaryLength(b) {
  const footer = b.length - 8 - 29;
  const summaryStart = Number(b.readBigUInt64LE(footer + 9));
  return footer - summaryStart;
}

test("the indexed reader: statistics, channels with schemas, messages agree with trace.csv", async () => {
  const { reader, handle } = await indexedReader();
  try {
    assert.equal(reader.header.library, "hitch hil run");
    const topics = [...reader.channelsById.values()].map((c) => c.topic);
    assert.deepEqual(topics, [
      "/hitch/vehicle_state", "/hitch/control_command", "/hitch/supervisor_status", "/hitch/plan/tractor",
      "/hitch/plan/trailer", "/hitch/health", "/hitch/events", "/tf", "/scene", "/gps/tractor", "/gps/trailer", "/log",
    ]);
    const ajv = new Ajv({ strict: false, allErrors: true });
    const validators = new Map();
    for (const channel of reader.channelsById.values()) {
      assert.equal(channel.messageEncoding, "json");
      const schema = reader.schemasById.get(channel.schemaId);
      assert.ok(schema, `${channel.topic} has a schema`);
      assert.equal(schema.encoding, "jsonschema");
      const own = ajv.compile(JSON.parse(new TextDecoder().decode(schema.data)));
      const official = wellKnown[schema.name] ? ajv.compile(wellKnown[schema.name]) : null;
      validators.set(channel.id, { own, official, name: schema.name });
    }
    const byTopic = {};
    for await (const m of reader.readMessages()) {
      const channel = reader.channelsById.get(m.channelId);
      const value = JSON.parse(new TextDecoder().decode(m.data));
      const v = validators.get(m.channelId);
      assert.ok(v.own(value), `${channel.topic} at ${m.logTime}: ${ajv.errorsText(v.own.errors)}`);
      if (v.official) assert.ok(v.official(value), `${channel.topic} vs ${v.name}: ${ajv.errorsText(v.official.errors)}`);
      assert.equal(m.publishTime, m.logTime);
      (byTopic[channel.topic] ??= []).push({ t: m.logTime, value, sequence: m.sequence });
    }
    // Statistics agree with what was read.
    const stats = reader.statistics;
    const total = Object.values(byTopic).reduce((n, list) => n + list.length, 0);
    assert.equal(stats.messageCount, BigInt(total));
    for (const [id, count] of stats.channelMessageCounts) {
      assert.equal(count, BigInt(byTopic[reader.channelsById.get(id).topic]?.length ?? 0));
    }
    assert.equal(stats.messageStartTime, 0n);
    assert.equal(stats.messageEndTime, toNs(rows.at(-1).t_s));
    // One message per trace row on each per-sample channel, at the row's time.
    for (const topic of perSample) {
      const list = byTopic[topic];
      assert.equal(list.length, rows.length, `${topic}: one message per trace row`);
      list.forEach((m, i) => {
        assert.equal(m.t, toNs(rows[i].t_s), `${topic}[${i}]`);
        assert.equal(m.sequence, i);
      });
    }
    // /scene: the path and corridor once at 0, then the bodies each sample.
    assert.equal(byTopic["/scene"].length, rows.length + 1);
    assert.deepEqual(byTopic["/scene"][0].value.entities.map((e) => e.id), ["path", "corridor"]);
    // Values: the estimate, the truth, the mode and the errors are the trace's.
    rows.forEach((row, i) => {
      const state = byTopic["/hitch/vehicle_state"][i].value;
      const est = Number(row.est_x_t_m);
      assert.equal(state.tractor_x_m, Number.isFinite(est) ? est : undefined, `est_x_t_m at ${row.t_s}`);
      assert.equal(state.trailer_yaw_rad ?? NaN, Number(row.est_psi_rad), `est_psi_rad at ${row.t_s}`);
      const status = byTopic["/hitch/supervisor_status"][i].value;
      assert.equal(status.mode, row.mode);
      const tf = byTopic["/tf"][i].value.transforms[0];
      assert.equal(tf.translation.x, Number(row.true_x_t_m));
      const command = byTopic["/hitch/control_command"][i].value;
      assert.equal(command.tractor_tracking_error_m, Number(row.error_tractor_m));
    });
    // The GPS fixes: near the datum, and the tractor's 30 m drive north-east shows in them.
    const fixes = byTopic["/gps/tractor"].map((m) => m.value);
    assert.ok(Math.abs(fixes[0].latitude - 50.864) < 0.01 && Math.abs(fixes[0].longitude - 4.679) < 0.01);
    assert.notEqual(fixes.at(-1).latitude, fixes[0].latitude);
    // Events: one per supervisor line of events.jsonl, at its time, on both /hitch/events and /log.
    assert.ok(supervisorEvents.length >= 3, "the dropout raises a fault and changes the mode");
    for (const topic of ["/hitch/events", "/log"]) {
      assert.deepEqual(byTopic[topic].map((m) => m.t), supervisorEvents.map((e) => toNs(e.t_s)), topic);
    }
    const modes = supervisorEvents.filter((e) => e.event === "mode");
    const texts = byTopic["/hitch/events"].map((m) => m.value.text);
    for (const e of modes) assert.ok(texts.some((t) => t.includes(`${e.from} -> ${e.mode}`)), `${e.from} -> ${e.mode}`);
    // Plans and health exist only on DDS: advertised, empty in a recording.
    for (const topic of ["/hitch/plan/tractor", "/hitch/plan/trailer", "/hitch/health"]) assert.equal(byTopic[topic], undefined);
    const metadata = [];
    for await (const m of reader.readMetadata()) metadata.push(m);
    assert.equal(metadata[0].name, "hitch.run");
    assert.equal(metadata[0].metadata.get("scenario"), "mcap-check");
    assert.equal(metadata[0].metadata.get("seed"), "3");
  } finally {
    await handle.close();
  }
});

test("a corrupted chunk is refused by the reader", async () => {
  const copy = Buffer.from(bytes);
  // A byte inside the first chunk's records (after magic, header, schemas, channels).
  const reader = new McapStreamReader({ validateCrcs: true });
  const firstChunk = findOpcode(copy, 0x06);
  copy[firstChunk + 9 + 8 * 3 + 4 + 4 + 8 + 40] ^= 0xff;
  reader.append(new Uint8Array(copy.buffer, copy.byteOffset, copy.byteLength));
  assert.throws(() => {
    while (reader.nextRecord());
  }, /CRC/);
});

function findOpcode(b, opcode) {
  let at = 8;
  while (at < b.length) {
    if (b[at] === opcode) return at;
    at += 9 + Number(b.readBigUInt64LE(at + 1));
  }
  throw new Error(`no record ${opcode}`);
}

process.on("exit", () => rmSync(dir, { recursive: true, force: true }));

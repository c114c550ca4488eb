// Reads a twr-convoy recording.mcap to its end with @mcap/core (the MCAP project's own
// reader), independently of the C++ code that wrote it: every twr/* topic is a channel
// with the IDL schema, and every recorded RobotState, decoded here from its CDR, equals the
// world's own recording (world.csv) at that step.
// Usage: node check_recording.mjs RECORDING.mcap WORLD.csv TWR.idl
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { decompress as zstdDecompress } from "fzstd";
import lz4 from "lz4js";
import { open } from "node:fs/promises";
import { readFileSync } from "node:fs";

const [file, worldCsv, idlPath] = process.argv.slice(2);
const fail = (msg) => {
  console.error("check_recording: FAIL: " + msg);
  process.exit(1);
};
const handlers = {
  zstd: (data, size) => zstdDecompress(data, new Uint8Array(Number(size))),
  lz4: (data, size) => Uint8Array.from(lz4.decompress(data, Number(size))),
};

// The indexed reader: from the Footer through the summary to every chunk.
const fh = await open(file);
const readable = {
  size: async () => BigInt((await fh.stat()).size),
  read: async (offset, length) => {
    const b = Buffer.alloc(Number(length));
    await fh.read(b, 0, Number(length), Number(offset));
    return new Uint8Array(b.buffer, b.byteOffset, b.length);
  },
};
const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers: handlers });
const idl = readFileSync(idlPath, "utf8");
const expectedType = (topic) => {
  if (topic === "twr/roster") return "twr::Roster";
  if (topic === "twr/world/status") return "twr::WorldStatus";
  if (/^twr\/\d+\/state$/.test(topic)) return "twr::RobotState";
  if (/^twr\/\d+\/cmd$/.test(topic)) return "twr::VelocityCommand";
  if (/^twr\/\d+\/status$/.test(topic)) return "twr::TrackerStatus";
  return undefined;
};
const topics = [];
for (const ch of reader.channelsById.values()) {
  if (!ch.topic.startsWith("twr/")) continue;
  const schema = reader.schemasById.get(ch.schemaId);
  if (!schema) fail(`channel ${ch.topic} has no schema`);
  if (ch.messageEncoding !== "cdr") fail(`${ch.topic}: message encoding ${ch.messageEncoding}`);
  if (schema.encoding !== "omgidl") fail(`${ch.topic}: schema encoding ${schema.encoding}`);
  if (schema.name !== expectedType(ch.topic)) fail(`${ch.topic}: schema name ${schema.name}`);
  if (new TextDecoder().decode(schema.data) !== idl) fail(`${ch.topic}: schema text is not twr.idl`);
  topics.push(ch.topic);
}

// The world's rows: "robot:t" -> [x, y, psi, u, r].
const rows = new Map();
const lines = readFileSync(worldCsv, "utf8").split("\n");
const header = lines[0].split(",");
const col = (name) => header.indexOf(name);
for (const line of lines.slice(1)) {
  if (!line) continue;
  const f = line.split(",");
  rows.set(`${f[col("robot")]}:${Number(f[col("t")])}`, ["x", "y", "psi", "u", "r"].map((c) => Number(f[col(c)])));
}

// RobotState in CDR: 4-byte encapsulation header (00 01 = little-endian), then the body
// with each field aligned to its size from the body's start.
const decodeState = (bytes) => {
  if (bytes[0] !== 0 || bytes[1] !== 1) fail("a state that is not little-endian CDR");
  const v = new DataView(bytes.buffer, bytes.byteOffset + 4, bytes.byteLength - 4);
  return {
    id: v.getUint32(0, true),
    seq: v.getBigUint64(8, true),
    sim_time: v.getFloat64(16, true),
    stamp_ns: v.getBigInt64(24, true),
    x: v.getFloat64(32, true),
    y: v.getFloat64(40, true),
    psi: v.getFloat64(48, true),
    u: v.getFloat64(56, true),
    r: v.getFloat64(64, true),
  };
};
const stateTopics = topics.filter((t) => expectedType(t) === "twr::RobotState");
let states = 0, messages = 0;
const perRobot = {};
for await (const m of reader.readMessages()) {
  ++messages;
  const topic = reader.channelsById.get(m.channelId).topic;
  if (!stateTopics.includes(topic)) continue;
  const s = decodeState(m.data);
  if (topic !== `twr/${s.id}/state`) fail(`${topic} carries robot ${s.id}`);
  if (m.publishTime !== BigInt(s.stamp_ns)) fail(`${topic} seq ${s.seq}: publish time is not the stamp`);
  const want = rows.get(`${s.id}:${s.sim_time}`);
  if (!want) fail(`robot ${s.id} at t=${s.sim_time} is not in ${worldCsv}`);
  const got = [s.x, s.y, s.psi, s.u, s.r];
  if (got.some((g, i) => g !== want[i])) fail(`robot ${s.id} at t=${s.sim_time}: ${got} != world.csv ${want}`);
  ++states;
  perRobot[s.id] = (perRobot[s.id] ?? 0) + 1;
}
// The stream reader too, checking every chunk's CRC and the data section's.
const stream = new McapStreamReader({ validateCrcs: true, decompressHandlers: handlers });
stream.append(readFileSync(file));
let streamed = 0, record;
while ((record = stream.nextRecord())) if (record.type === "Message") ++streamed;
if (!stream.done()) fail("the stream reader did not reach the end of the file");
if (streamed !== messages) fail(`stream reader: ${streamed} messages, indexed reader: ${messages}`);
console.log(JSON.stringify({ topics: topics.sort(), messages, states, per_robot: perRobot, chunks: reader.chunkIndexes.length }));

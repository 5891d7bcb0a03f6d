// A haptel MCAP recording read by Foxglove's own reader (@mcap/core, zstd through fzstd), checked against
// the trial's log.csv and the robot's URDF:
//   node check_mcap.mjs FILE.mcap LOG.csv ROBOT.urdf HAPTEL_EXE [ROWS_PER_MESSAGE]
// - the indexed reader opens it (footer, summary CRC, chunk index, statistics) and every chunk's CRC holds;
// - every channel has one message per log row (or per ROWS_PER_MESSAGE rows), each valid against its
//   channel's schema, which a JSON Schema (2020-12) validator compiles (ajv, strict), and a foxglove.*
//   message also against Foxglove's own published JSON Schema of that name (@foxglove/schemas);
// - the first and last /tf equal forward kinematics of the log's q from the URDF's joint origins and axes
//   (tests/js/live/lib/urdf_fk.mjs: a second, independent method), within 1e-6 m, and E equals the log's
//   E columns;
// - a copy cut in the middle of a chunk still gives, through McapStreamReader, exactly the messages of the
//   chunks before the cut, and `haptel report CUT.mcap --json` counts the same.
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { createRequire } from "node:module";
import Ajv2020 from "ajv/dist/2020.js";
import { decompress } from "fzstd";
import { execFileSync } from "node:child_process";
import { readFileSync, writeFileSync, mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { forwardKinematics, parseUrdf, quatMatrix } from "../live/lib/urdf_fk.mjs";

// The package is CommonJS without an exports map for its jsonschema folder.
const foxgloveSchemas = createRequire(import.meta.url)("@foxglove/schemas/dist/jsonschema/index.js");

const [file, logPath, urdfPath, haptelExe, rowsPerMessageArg] = process.argv.slice(2);
if (!haptelExe) {
  console.error("usage: node check_mcap.mjs FILE.mcap LOG.csv ROBOT.urdf HAPTEL_EXE [ROWS_PER_MESSAGE]");
  process.exit(2);
}
const rowsPerMessage = Number(rowsPerMessageArg ?? 1);
let failures = 0;
function check(ok, what) {
  if (!ok) {
    failures++;
    console.error(`FAIL: ${what}`);
  }
}
const decompressHandlers = { zstd: (data, size) => decompress(data, new Uint8Array(Number(size))) };
const text = new TextDecoder();

// ---- the log ------------------------------------------------------------------------------------
const logLines = readFileSync(logPath, "utf8").trim().split("\n");
const header = logLines[0].split(",");
const rows = logLines.slice(1).map((l) => l.split(",").map(Number));
const col = (name) => {
  const i = header.indexOf(name);
  if (i < 0) throw new Error(`${logPath}: no column ${name}`);
  return i;
};

// ---- forward kinematics from the URDF (tests/js/live/lib/urdf_fk.mjs, independent of haptel's model) ----
const urdf = parseUrdf(urdfPath);
check(urdf.movable.length === 6, `six moving joints in the URDF, got ${urdf.movable.length}`);

// ---- the full file through the indexed reader ----------------------------------------------------
const bytes = new Uint8Array(readFileSync(file));
const readable = {
  size: async () => BigInt(bytes.length),
  read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
};
const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
const expectedPerChannel = Math.ceil(rows.length / rowsPerMessage);
const ajv = new Ajv2020({ strict: true, allErrors: true });
const validators = new Map();
const official = new Map(); // channel id -> Foxglove's schema of the channel's schema name
const ajvOfficial = new Ajv2020({ strict: false, allErrors: true });
// /camera (a trial whose backend has a camera) follows the camera's rate, not the log's: its messages are
// checked against the schemas, not counted against the rows.
const CAMERA = "/camera";
const hasCamera = [...reader.channelsById.values()].some((ch) => ch.topic === CAMERA);
check(reader.channelsById.size === 10 + (hasCamera ? 1 : 0), `10 channels (+ /camera), got ${reader.channelsById.size}`);
for (const [id, ch] of reader.channelsById) {
  const schema = reader.schemasById.get(ch.schemaId);
  check(schema !== undefined, `${ch.topic}: schema ${ch.schemaId} in the summary`);
  check(schema.encoding === "jsonschema" && ch.messageEncoding === "json", `${ch.topic}: jsonschema/json`);
  let parsed;
  try {
    parsed = JSON.parse(text.decode(schema.data));
  } catch (e) {
    check(false, `${ch.topic}: schema is not JSON: ${e.message}`);
  }
  check(parsed?.title === schema.name && parsed?.type === "object", `${ch.topic}: schema title ${schema.name}`);
  try {
    validators.set(id, ajv.compile(parsed));
    if (schema.name.startsWith("foxglove.")) {
      const theirs = foxgloveSchemas[schema.name.slice("foxglove.".length)];
      check(theirs !== undefined, `${ch.topic}: Foxglove publishes no schema ${schema.name}`);
      if (theirs) official.set(id, ajvOfficial.compile(theirs));
    }
  } catch (e) {
    check(false, `${ch.topic}: not a valid JSON Schema: ${e.message}`);
  }
  const n = Number(reader.statistics.channelMessageCounts.get(id));
  if (ch.topic === CAMERA) check(n > 0, `${CAMERA}: ${n} messages`);
  else check(n === expectedPerChannel, `${ch.topic}: statistics count ${n}, log rows ${rows.length} -> ${expectedPerChannel}`);
}

const byTopic = new Map();
const ordered = []; // [topic, logTime, data] in log-time order
let lastTime = -1n;
for await (const m of reader.readMessages({ validateCrcs: true })) {
  const topic = reader.channelsById.get(m.channelId).topic;
  byTopic.set(topic, (byTopic.get(topic) ?? []).concat([m]));
  check(m.logTime >= lastTime, `${topic}: log times in order`);
  lastTime = m.logTime;
  ordered.push(m);
}
let invalid = 0;
for (const [topic, list] of byTopic) {
  if (topic !== CAMERA)
    check(list.length === expectedPerChannel, `${topic}: ${list.length} messages, expected ${expectedPerChannel}`);
  for (const m of list) {
    const validate = validators.get(m.channelId);
    const message = JSON.parse(text.decode(m.data));
    if (validate && !validate(message) && invalid++ < 5)
      check(false, `${topic} at ${m.logTime} ns: ${ajv.errorsText(validate.errors)}`);
    const theirs = official.get(m.channelId);
    if (theirs && !theirs(message) && invalid++ < 5)
      check(false, `${topic} at ${m.logTime} ns, Foxglove's schema: ${ajvOfficial.errorsText(theirs.errors)}`);
  }
}
check(invalid === 0, `${invalid} messages not valid against their schema`);

// ---- /tf against FK of the log's q -------------------------------------------------------------
const qCols = [1, 2, 3, 4, 5, 6].map((i) => col(`q${i}`));
const eCols = ["E_x", "E_y", "E_z"].map(col);
let maxError = 0;
function checkTf(message, row) {
  const tf = JSON.parse(text.decode(message.data));
  const t = Number(message.logTime) * 1e-9;
  check(Math.abs(t - row[col("t")]) < 1e-6, `/tf at ${t} s is the row at t=${row[col("t")]}`);
  const q = qCols.map((c) => row[c]);
  let links = 0;
  for (const x of tf.transforms) {
    const p = [x.translation.x, x.translation.y, x.translation.z];
    if (x.child_frame_id === "E") {
      const err = Math.hypot(...p.map((v, i) => v - row[eCols[i]]));
      check(err < 1e-6, `/tf E equals the log's E columns (error ${err} m)`);
      continue;
    }
    const T = forwardKinematics(urdf, q)[x.child_frame_id];
    if (!T) {
      check(false, `/tf ${x.child_frame_id}: no such link in the URDF`);
      continue;
    }
    const err = Math.hypot(T[3] - p[0], T[7] - p[1], T[11] - p[2]);
    // The frame's axes too: the rotation's column k equals the FK's column k.
    const R = quatMatrix(x.rotation);
    let axisErr = 0;
    for (let k = 0; k < 3; k++)
      axisErr = Math.max(axisErr, Math.hypot(R[k] - T[k], R[3 + k] - T[4 + k], R[6 + k] - T[8 + k]));
    maxError = Math.max(maxError, err);
    check(err < 1e-6, `/tf ${x.child_frame_id}: position off FK by ${err} m`);
    check(axisErr < 1e-6, `/tf ${x.child_frame_id}: axes off FK by ${axisErr}`);
    links++;
  }
  check(links >= 9, `/tf has every link (${links})`);
}
const tfs = byTopic.get("/tf") ?? [];
check(tfs.length > 1, "/tf has messages");
if (tfs.length > 1) {
  checkTf(tfs[0], rows[0]);
  checkTf(tfs[tfs.length - 1], rows[(tfs.length - 1) * rowsPerMessage]);
}

// ---- the whole file as a stream, in file order --------------------------------------------------
function streamMessages(data) {
  const s = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  s.append(data);
  const out = [];
  for (let r; (r = s.nextRecord()); ) if (r.type === "Message") out.push(r);
  return { messages: out, done: s.done() };
}
const full = streamMessages(bytes);
check(full.done, "the stream reader reaches the footer");
check(full.messages.length === ordered.length, `stream reader: ${full.messages.length} messages`);

// ---- cut in the middle of a chunk ------------------------------------------------------------
const chunks = [...reader.chunkIndexes].sort((a, b) => Number(a.chunkStartOffset - b.chunkStartOffset));
check(chunks.length >= 2, `at least two chunks to cut between (${chunks.length})`);
const victim = chunks[Math.floor(chunks.length / 2)];
const cut = Number(victim.chunkStartOffset + victim.chunkLength / 2n);
let before = 0; // messages in the chunks before the cut, from their Message Index records
for (const c of chunks) {
  if (c.chunkStartOffset >= victim.chunkStartOffset) break;
  for (const offset of c.messageIndexOffsets.values()) {
    const view = new DataView(bytes.buffer, bytes.byteOffset + Number(offset));
    check(view.getUint8(0) === 0x07, "a Message Index record where the chunk index says");
    before += view.getUint32(1 + 8 + 2, true) / 16;
  }
}
const cutBytes = bytes.slice(0, cut);
const partial = streamMessages(cutBytes);
check(!partial.done, "a cut file has no footer");
check(partial.messages.length === before, `cut at byte ${cut}: ${partial.messages.length} messages, expected ${before}`);
for (let i = 0; i < Math.min(before, partial.messages.length); i++) {
  const a = partial.messages[i], b = full.messages[i];
  if (a.channelId !== b.channelId || a.logTime !== b.logTime || Buffer.compare(a.data, b.data) !== 0) {
    check(false, `cut file message ${i} differs from the full file's`);
    break;
  }
}
const dir = mkdtempSync(join(tmpdir(), "haptel_mcap_cut_"));
try {
  const cutPath = join(dir, "cut.mcap");
  writeFileSync(cutPath, cutBytes);
  const ours = JSON.parse(execFileSync(haptelExe, ["report", cutPath, "--json"], { encoding: "utf8" }));
  check(ours.complete === false && ours.cut.length > 0, "haptel's reader says the file was cut");
  check(ours.messages === before, `haptel's reader: ${ours.messages} messages before the cut, expected ${before}`);
  const perTopic = new Map();
  for (const m of partial.messages) {
    const topic = reader.channelsById.get(m.channelId).topic;
    perTopic.set(topic, (perTopic.get(topic) ?? 0) + 1);
  }
  for (const [topic, c] of Object.entries(ours.channels))
    check(c.messages === (perTopic.get(topic) ?? 0), `${topic}: haptel ${c.messages}, @mcap/core ${perTopic.get(topic) ?? 0}`);
  const whole = JSON.parse(execFileSync(haptelExe, ["report", file, "--json"], { encoding: "utf8" }));
  check(whole.complete === true && whole.messages === ordered.length, "haptel's reader reads the whole file");
} finally {
  rmSync(dir, { recursive: true, force: true });
}

console.log(
  `${file}: ${bytes.length} bytes, ${ordered.length} messages (each valid against its schema, foxglove.* against Foxglove's too) in ${chunks.length} chunks, ${reader.channelsById.size} channels; ` +
    `/tf vs URDF FK max error ${maxError.toExponential(2)} m; cut at byte ${cut}: ${before} messages kept`,
);
if (failures > 0) {
  console.error(`${failures} check(s) failed`);
  process.exit(1);
}

// A real Foxglove client (@foxglove/ws-protocol's FoxgloveClient over the `ws` package) connected to a
// running trial, as Foxglove or Lichtblick would: every advertised schema parses, every channel delivers,
// each message's fields are its schema's, and the /tf poses equal the forward kinematics of the q the
// trial logged at the same time, computed here from the URDF alone (lib/urdf_fk.mjs), within 1e-6 m.
import { test } from "node:test";
import assert from "node:assert/strict";
import { need } from "./lib/deps.mjs";
import { env, readLog, rowAt, startTrial } from "./lib/trial.mjs";
import { forwardKinematics, parseUrdf, quatMatrix } from "./lib/urdf_fk.mjs";

// The package is CommonJS: its named exports are on the default export.
const { FoxgloveClient } = (await need("@foxglove/ws-protocol")).default;
const WebSocket = (await need("ws")).default;

const EXPECTED_TOPICS = ["/robot/links", "/scene/objects", "/tf", "/contacts/estimated", "/contacts/true",
  "/wrench/w_w", "/wrench/w_k", "/tau_k", "/armbands", "/safety"];
const TOL_M = 1e-6;

test("a Foxglove client gets every channel of a running trial and /tf is the FK of the logged q", async () => {
  const trial = startTrial({ duration: 4 });
  const address = await trial.address;
  const client = new FoxgloveClient({ ws: new WebSocket(address.ws, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  const channels = new Map(); // subscription id -> channel
  const received = new Map(); // topic -> [{t_ns, message}]
  const problems = [];
  let serverInfo = null;
  const clock = []; // the server's Time frames, ns
  client.on("serverInfo", (info) => (serverInfo = info));
  client.on("time", ({ timestamp }) => clock.push(timestamp));
  client.on("status", (s) => problems.push(`status ${s.level}: ${s.message}`));
  client.on("error", (e) => problems.push(`client error: ${e.message}`));
  client.on("advertise", (list) => {
    for (const ch of list) channels.set(client.subscribe(ch.id), ch);
  });
  const decoder = new TextDecoder();
  client.on("message", ({ subscriptionId, timestamp, data }) => {
    const ch = channels.get(subscriptionId);
    const text = decoder.decode(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
    if (!received.has(ch.topic)) received.set(ch.topic, []);
    const list = received.get(ch.topic);
    if (list.length < 2000) list.push({ t_ns: timestamp, message: JSON.parse(text) });
  });
  const closed = new Promise((resolve) => client.on("close", resolve));
  const { code, stderr } = await trial.exited;
  await closed;
  assert.equal(code, 0, stderr);
  assert.deepEqual(problems, []);
  assert.equal(serverInfo?.name, "haptel");
  assert.deepEqual(serverInfo.supportedEncodings, ["json"]);
  // The "time" capability: the trial's clock, forward only, ahead of or at every message received.
  assert.ok(serverInfo.capabilities.includes("time"), `capabilities ${serverInfo.capabilities}`);
  assert.ok(clock.length > 10, `${clock.length} Time frames`);
  for (let i = 1; i < clock.length; ++i) assert.ok(clock[i] > clock[i - 1], `Time frame ${i} moves forward`);
  const lastStamp = [...received.values()].flat().reduce((m, r) => (r.t_ns > m ? r.t_ns : m), 0n);
  assert.equal(clock[clock.length - 1], lastStamp, "the last Time frame is the last message's log time");

  const topics = [...channels.values()].map((c) => c.topic);
  for (const t of EXPECTED_TOPICS) assert.ok(topics.includes(t), `${t} is advertised (got ${topics.join(", ")})`);
  for (const ch of channels.values()) {
    assert.equal(ch.encoding, "json");
    assert.equal(ch.schemaEncoding, "jsonschema");
    const schema = JSON.parse(ch.schema);
    assert.equal(schema.type, "object", `${ch.topic}: its schema describes an object`);
    const got = received.get(ch.topic) ?? [];
    assert.ok(got.length > 0, `${ch.topic} delivered messages`);
    for (const key of Object.keys(got[0].message))
      assert.ok(key in (schema.properties ?? {}), `${ch.topic}: field ${key} is in its schema ${ch.schemaName}`);
  }

  const log = readLog(trial.out);
  const urdf = parseUrdf(env("HAPTEL_URDF"));
  const qCols = [1, 2, 3, 4, 5, 6].map((i) => log.col(`q${i}`));
  const tf = received.get("/tf");
  let compared = 0;
  let worst = 0;
  for (const { t_ns, message } of tf) {
    const t_s = Number(t_ns) / 1e9;
    const row = rowAt(log, t_s);
    // The log's t has 9 significant digits: a stamp and its cycle's t agree to well below a period.
    assert.ok(Math.abs(row[log.col("t")] - t_s) < 1e-6, `a /tf stamp ${t_s} s is a logged cycle's t`);
    const T = forwardKinematics(urdf, qCols.map((c) => row[c]));
    for (const x of message.transforms) {
      if (x.parent_frame_id !== urdf.root || !(x.child_frame_id in T)) continue;
      const M = T[x.child_frame_id];
      const p = [x.translation.x, x.translation.y, x.translation.z];
      const R = quatMatrix(x.rotation);
      for (let i = 0; i < 3; ++i) {
        worst = Math.max(worst, Math.abs(p[i] - M[i * 4 + 3]));
        for (let j = 0; j < 3; ++j)
          assert.ok(Math.abs(R[i * 3 + j] - M[i * 4 + j]) < 1e-6, `${x.child_frame_id} R[${i}][${j}] at t = ${t_s}`);
      }
      ++compared;
    }
  }
  assert.ok(worst < TOL_M, `/tf positions within ${TOL_M} m of the FK of the logged q (worst ${worst} m)`);
  assert.ok(compared >= 6 * 10, `compared ${compared} link poses`);
  console.log(`compared ${compared} link poses of ${tf.length} /tf messages, worst position error ${worst.toExponential(2)} m`);
});

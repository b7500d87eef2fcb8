// footingd's live view checked with Foxglove's own client (@foxglove/ws-protocol, on the
// `ws` WebSocket): footingd runs on the simulated HAL (platform/packaging/examples/sim.yaml
// with the live view on, any free port, a token); a client without the token is refused;
// Foxglove's client subscribes to every advertised channel and checks what arrives: the
// count, that each payload is JSON of the advertised schema, and stamps that never go back.
//
// Run by ctest (live_view_js) as: node --test tests/js/ws  with FOOTINGD and
// FOOTING_SOURCE_DIR set. Installed by scripts/setup (npm ci).
import { test } from "node:test";
import assert from "node:assert/strict";
import { spawn } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import readline from "node:readline";
import wsProtocol from "@foxglove/ws-protocol"; // CommonJS: no named exports
const { FoxgloveClient } = wsProtocol;
import WebSocket from "ws";

const FOOTINGD = process.env.FOOTINGD;
const SOURCE = process.env.FOOTING_SOURCE_DIR;
const TOKEN = "live-view-test-token";
const WANT = 5; // messages per channel
const EXPECTED = {
  "/footing/health": "footing.Health",
  "/footing/can": "footing.CanFrame",
  "/footing/log": "foxglove.Log",
  "/footing/points": "foxglove.PointCloud",
};

function simConfig(dir) {
  const examples = path.join(SOURCE, "platform", "packaging", "examples");
  let text = fs.readFileSync(path.join(examples, "sim.yaml"), "utf8");
  text = text
    .replace("calibration_file: camera_info_640x480.yaml",
             `calibration_file: ${path.join(examples, "camera_info_640x480.yaml")}`)
    .replace(/training_per_material: \d+/, "training_per_material: 25000")
    .replace("camera_source: render", "camera_source: still");
  text += `\nlive_view:\n  enabled: true\n  port: 0\n  max_rate_hz: 20\n  token: ${TOKEN}\n`;
  const file = path.join(dir, "live.yaml");
  fs.writeFileSync(file, text);
  return file;
}

// footingd's stderr, line by line (logfmt): resolves `waitFor(re)` with the first match.
function startFootingd(config) {
  const child = spawn(FOOTINGD, ["--config", config], { stdio: ["ignore", "ignore", "pipe"] });
  const lines = [];
  const waiters = [];
  readline.createInterface({ input: child.stderr }).on("line", (line) => {
    lines.push(line);
    for (const w of waiters) if (!w.done && w.re.test(line)) { w.done = true; w.resolve(line); }
  });
  const exited = new Promise((resolve) => child.on("exit", (code, signal) => resolve({ code, signal })));
  const waitFor = (re) => {
    const found = lines.find((l) => re.test(l));
    if (found) return Promise.resolve(found);
    return new Promise((resolve, reject) => {
      waiters.push({ re, resolve, done: false });
      exited.then(({ code }) => reject(new Error(`footingd exited (${code}) before ${re}:\n${lines.slice(-10).join("\n")}`)));
    });
  };
  return { child, lines, waitFor, exited };
}

const field = (line, key) => (line.match(new RegExp(`\\b${key}=(\\S+)`)) || [])[1];

function refusedStatus(url) {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
    ws.on("unexpected-response", (_req, res) => { resolve(res.statusCode); ws.terminate(); });
    ws.on("open", () => { ws.close(); reject(new Error("a client without the token was let in")); });
    ws.on("error", () => {});
  });
}

function checkPayload(schemaName, msg) {
  assert.equal(typeof msg.timestamp?.sec, "number", `${schemaName}: timestamp.sec`);
  assert.ok(msg.timestamp.nsec >= 0 && msg.timestamp.nsec < 1e9, `${schemaName}: timestamp.nsec`);
  switch (schemaName) {
    case "footing.Health":
      assert.ok(["normal", "laser_only", "no_laser"].includes(msg.mode));
      assert.equal(typeof msg.pipeline.scans, "number");
      assert.equal(typeof msg.live_view.dropped_slow_client, "number");
      break;
    case "footing.CanFrame":
      // footing-terrain-2: with map.enabled (the default) the shape messages are on the bus too.
      assert.ok(["TerrainZones", "TerrainChange", "PerceptionStatus", "TerrainShapeNear", "TerrainShapeMid",
        "TerrainShapeFar", "TerrainHazard"].includes(msg.name), msg.name);
      assert.equal(msg.decode, "ok");
      assert.match(msg.data, /^[0-9a-f]{16}$/);
      assert.equal(typeof msg.message, "object");
      break;
    case "foxglove.Log":
      assert.ok(msg.level >= 1 && msg.level <= 4);
      assert.equal(typeof msg.message, "string");
      assert.equal(msg.name, "footingd");
      assert.ok(msg.file.length > 0);
      break;
    case "foxglove.PointCloud": {
      assert.equal(msg.point_stride, 13);
      assert.deepEqual(msg.fields.map((f) => [f.name, f.offset, f.type]),
                       [["x", 0, 7], ["y", 4, 7], ["z", 8, 7], ["class", 12, 1]]);
      const data = Buffer.from(msg.data, "base64");
      assert.equal(data.length % 13, 0);
      for (let i = 12; i < data.length; i += 13) assert.ok(data[i] <= 4, "terrain class 0..4");
      break;
    }
    default:
      assert.fail(`unexpected schema ${schemaName}`);
  }
}

test("footingd's live view, seen by @foxglove/ws-protocol's client", { timeout: 120_000 }, async () => {
  assert.ok(FOOTINGD && SOURCE, "FOOTINGD and FOOTING_SOURCE_DIR must be set");
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "footing-live-"));
  const d = startFootingd(simConfig(dir));
  try {
    const started = await d.waitFor(/site=live_view\.start\b/);
    assert.equal(field(started, "address"), "127.0.0.1"); // localhost unless configured
    const port = Number(field(started, "port"));
    assert.ok(port > 0);
    await d.waitFor(/site=daemon\.ready\b/);

    assert.equal(await refusedStatus(`ws://127.0.0.1:${port}/`), 401);
    assert.equal(await refusedStatus(`ws://127.0.0.1:${port}/?token=wrong`), 401);

    const ws = new WebSocket(`ws://127.0.0.1:${port}/?token=${TOKEN}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
    const client = new FoxgloveClient({ ws });
    const serverInfo = new Promise((resolve) => client.on("serverInfo", resolve));
    const channels = await new Promise((resolve, reject) => {
      client.on("advertise", resolve);
      client.on("error", reject);
    });
    assert.equal((await serverInfo).name, "footingd");
    assert.deepEqual(Object.fromEntries(channels.map((c) => [c.topic, c.schemaName])), EXPECTED);
    const bySub = new Map();
    for (const c of channels) {
      assert.equal(c.encoding, "json");
      assert.equal(c.schemaEncoding, "jsonschema");
      JSON.parse(c.schema); // the schema is JSON Schema text
      bySub.set(client.subscribe(c.id), { channel: c, stamps: [], messages: [] });
    }
    const decoder = new TextDecoder();
    await new Promise((resolve, reject) => {
      client.on("message", ({ subscriptionId, timestamp, data }) => {
        const s = bySub.get(subscriptionId);
        if (!s) return reject(new Error(`a message for unknown subscription ${subscriptionId}`));
        const text = decoder.decode(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
        s.stamps.push(timestamp);
        s.messages.push(JSON.parse(text));
        if ([...bySub.values()].every((v) => v.messages.length >= WANT)) resolve();
      });
      client.on("close", () => reject(new Error("the server closed the connection")));
    });
    client.close();

    for (const { channel, stamps, messages } of bySub.values()) {
      assert.ok(messages.length >= WANT, `${channel.topic}: ${messages.length} messages`);
      for (let i = 1; i < stamps.length; ++i) {
        assert.ok(stamps[i] >= stamps[i - 1], `${channel.topic}: stamp ${stamps[i]} after ${stamps[i - 1]}`);
      }
      messages.forEach((m, i) => {
        checkPayload(channel.schemaName, m);
        // The frame's stamp is the message's own time.
        assert.equal(BigInt(m.timestamp.sec) * 1_000_000_000n + BigInt(m.timestamp.nsec), stamps[i]);
      });
    }

    d.child.kill("SIGINT");
    const { code } = await d.exited;
    assert.equal(code, 0, d.lines.slice(-10).join("\n"));
    const summary = d.lines.find((l) => /site=live_view\.summary\b/.test(l));
    assert.ok(summary, "no live_view.summary line");
    assert.equal(field(summary, "clients"), "1");
    assert.equal(field(summary, "refused_token"), "2");
    assert.ok(Number(field(summary, "messages_sent")) >= 4 * WANT);
  } finally {
    if (d.child.exitCode === null) d.child.kill("SIGKILL");
    fs.rmSync(dir, { recursive: true, force: true });
  }
});

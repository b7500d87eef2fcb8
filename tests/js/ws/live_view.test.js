// footingd's live view checked with Foxglove's own client (@foxglove/ws-protocol, on the
// `ws` WebSocket): footingd runs on the simulated HAL (platform/packaging/examples/sim.yaml
// with the live view on, any free port, a token); a client without the token is refused;
// Foxglove's client subscribes to every advertised channel and checks what arrives: the
// count, that each payload is JSON of the advertised schema, and stamps that never go back.
// The topics are footing-export's (one Foxglove layout for the MCAP file and the live view).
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
// Messages per channel before the check: at least two, so the stamps can be compared
// (the map comes at 1 Hz, the overlay at 2 Hz; log lines come when footingd writes one).
const WANT = { "/log": 1 };
const want = (topic) => WANT[topic] ?? 3;
// The live view's topics and schemas: footing-export's (platform/foxglove), plus /health.
const EXPECTED = {
  "/health": "footing.Health",
  "/camera/image": "foxglove.CompressedImage",
  "/camera/overlay": "foxglove.CompressedImage",
  "/laser/scan": "foxglove.LaserScan",
  "/points/labelled": "foxglove.PointCloud",
  "/map/terrain": "foxglove.Grid",
  "/tf": "foxglove.FrameTransforms",
  "/log": "foxglove.Log",
  "/can": "footing.CanFrame",
};
// Channels whose messages keep their data's own stamp while the frame carries when the
// loop published them (the cloud is expressed at an image time that can be older than
// the scan; the overlay is the newest image, shown again at the overlay's rate).
const OWN_STAMP = new Set(["/points/labelled", "/camera/overlay"]);
const FRAMES = new Set(["odom", "base_link", "laser", "camera"]);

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

const stampOf = (m) => (m.transforms ? m.transforms[0].timestamp : m.timestamp);

function checkTime(what, t) {
  assert.equal(typeof t?.sec, "number", `${what}: timestamp.sec`);
  assert.ok(t.nsec >= 0 && t.nsec < 1e9, `${what}: timestamp.nsec`);
}

function checkPayload(schemaName, msg) {
  if (schemaName !== "foxglove.FrameTransforms") checkTime(schemaName, msg.timestamp);
  switch (schemaName) {
    case "footing.Health":
      assert.ok(["normal", "laser_only", "no_laser"].includes(msg.mode));
      assert.equal(typeof msg.pipeline.scans, "number");
      assert.equal(typeof msg.live_view.dropped_slow_client, "number");
      // Per channel: what was queued, throttled, dropped by a queue, sent and dropped for a viewer.
      assert.equal(Object.keys(msg.live_view.channels).length, Object.keys(EXPECTED).length);
      for (const c of Object.values(msg.live_view.channels)) {
        for (const k of ["published", "throttled", "dropped_queue", "sent", "dropped_slow_client"]) {
          assert.equal(typeof c[k], "number", k);
        }
      }
      break;
    case "footing.CanFrame":
      // footing-terrain-2: with map.enabled (the default) the shape messages are on the bus too.
      assert.ok(["TerrainZones", "TerrainChange", "PerceptionStatus", "TerrainShapeNear", "TerrainShapeMid",
        "TerrainShapeFar", "TerrainHazard"].includes(msg.message), msg.message);
      assert.equal(msg.decode, "ok");
      assert.match(msg.data, /^[0-9a-f]{16}$/);
      assert.equal(typeof msg.signals, "object");
      assert.equal(msg.sent, true);
      break;
    case "foxglove.Log":
      assert.ok(msg.level >= 1 && msg.level <= 4);
      assert.equal(typeof msg.message, "string");
      assert.ok(msg.name.length > 0, "the log site");
      break;
    case "foxglove.PointCloud": {
      assert.equal(msg.frame_id, "base_link");
      assert.equal(msg.point_stride, 20);
      assert.deepEqual(msg.fields.map((f) => [f.name, f.offset, f.type]),
                       [["x", 0, 7], ["y", 4, 7], ["z", 8, 7], ["intensity", 12, 7], ["class", 16, 1],
                        ["red", 17, 1], ["green", 18, 1], ["blue", 19, 1]]);
      const data = Buffer.from(msg.data, "base64");
      assert.equal(data.length % 20, 0);
      for (let i = 16; i < data.length; i += 20) assert.ok(data[i] <= 4, "terrain class 0..4");
      break;
    }
    case "foxglove.CompressedImage": {
      assert.equal(msg.format, "jpeg");
      assert.equal(msg.frame_id, "camera");
      const data = Buffer.from(msg.data, "base64");
      assert.ok(data.length > 4 && data[0] === 0xff && data[1] === 0xd8, "a JPEG (SOI marker)");
      break;
    }
    case "foxglove.LaserScan":
      assert.equal(msg.frame_id, "laser");
      assert.ok(msg.ranges.length > 0);
      assert.equal(msg.intensities.length, msg.ranges.length);
      assert.ok(msg.end_angle > msg.start_angle);
      break;
    case "foxglove.Grid": {
      assert.equal(msg.frame_id, "odom");
      assert.ok(msg.column_count > 0);
      assert.equal(msg.cell_stride, 6);
      assert.equal(msg.row_stride, msg.column_count * 6);
      const data = Buffer.from(msg.data, "base64");
      assert.equal(data.length, msg.row_stride * msg.column_count, "a square window");
      break;
    }
    case "foxglove.FrameTransforms":
      assert.ok(msg.transforms.length >= 2, "odom -> base_link and base_link -> camera at least");
      for (const t of msg.transforms) {
        checkTime("transform", t.timestamp);
        assert.ok(FRAMES.has(t.parent_frame_id) && FRAMES.has(t.child_frame_id), `${t.parent_frame_id} -> ${t.child_frame_id}`);
        assert.ok(Math.abs(Math.hypot(t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w) - 1) < 1e-3);
      }
      assert.ok(msg.transforms.some((t) => t.child_frame_id === "camera"), "the camera's mount in every message");
      break;
    default:
      assert.fail(`unexpected schema ${schemaName}`);
  }
}

// Generous: footingd starts on wall time (the world, the model) and ASan runs it several
// times slower; every wait is on an event (a log line, a message), never a fixed delay.
test("footingd's live view, seen by @foxglove/ws-protocol's client", { timeout: 300_000 }, async () => {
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
        if ([...bySub.values()].every((v) => v.messages.length >= want(v.channel.topic))) resolve();
      });
      client.on("close", () => reject(new Error("the server closed the connection")));
    });
    client.close();

    for (const { channel, stamps, messages } of bySub.values()) {
      assert.ok(messages.length >= want(channel.topic), `${channel.topic}: ${messages.length} messages`);
      for (let i = 1; i < stamps.length; ++i) {
        assert.ok(stamps[i] >= stamps[i - 1], `${channel.topic}: stamp ${stamps[i]} after ${stamps[i - 1]}`);
      }
      messages.forEach((m, i) => {
        checkPayload(channel.schemaName, m);
        // The frame's stamp is the message's own time (but for the two that keep their data's).
        const t = stampOf(m);
        if (!OWN_STAMP.has(channel.topic)) {
          assert.equal(BigInt(t.sec) * 1_000_000_000n + BigInt(t.nsec), stamps[i], channel.topic);
        }
      });
    }

    d.child.kill("SIGINT");
    const { code } = await d.exited;
    assert.equal(code, 0, d.lines.slice(-10).join("\n"));
    const summary = d.lines.find((l) => /site=live_view\.summary\b/.test(l));
    assert.ok(summary, "no live_view.summary line");
    assert.equal(field(summary, "clients"), "1");
    assert.equal(field(summary, "refused_token"), "2");
    assert.ok(Number(field(summary, "messages_sent")) >= channels.length);
  } finally {
    if (d.child.exitCode === null) d.child.kill("SIGKILL");
    fs.rmSync(dir, { recursive: true, force: true });
  }
});

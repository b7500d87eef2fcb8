#!/usr/bin/env node
// Reads a Footing MCAP file with Foxglove's own reader (@mcap/core) and checks it the
// way a viewer would use it (tests/js/mcap/README.md):
//   - the footer, summary (summary CRC), chunk indexes and statistics (McapIndexedReader),
//     the data-section CRC against DataEnd;
//   - every message read through the indexes, in time order per channel, parsed as JSON
//     and validated against its channel's schema in the file AND, for foxglove.* names,
//     against @foxglove/schemas' own JSON schema; binary fields (base64) checked for
//     their lengths (points x stride, rows x row stride, a JPEG's SOI/EOI markers);
//   - the same file read front to back (McapStreamReader, chunk CRCs checked) gives the
//     same messages.
// A truncated or corrupted file is an error: the reason is printed, exit status 1.
//
//   node check_mcap.js FILE [--expect-topics a,b,...] [--min-per-topic N]
//   node check_mcap.js --damage-selftest FILE   (cuts and corrupts copies of FILE; each
//                                                must be refused, and a cut file must
//                                                still yield its whole chunks)
"use strict";

const fs = require("fs");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const foxgloveJsonSchemas = require("@foxglove/schemas/jsonschema");

// ---- a small JSON Schema validator: the subset Foxglove's schemas use ----------------
function validate(schema, value, path, errors) {
  if (errors.length > 20) return;
  if (schema.oneOf) {
    const ok = schema.oneOf.some((s) => (s.const !== undefined ? value === s.const : validateOk(s, value)));
    if (!ok) errors.push(`${path}: ${JSON.stringify(value)} matches none of ${schema.title || "oneOf"}`);
    return;
  }
  const t = schema.type;
  const typeOk = {
    object: () => value !== null && typeof value === "object" && !Array.isArray(value),
    array: () => Array.isArray(value),
    string: () => typeof value === "string",
    number: () => typeof value === "number" && Number.isFinite(value),
    integer: () => Number.isInteger(value),
    boolean: () => typeof value === "boolean",
  };
  if (t && !(typeOk[t] ? typeOk[t]() : true)) {
    errors.push(`${path}: expected ${t}, got ${JSON.stringify(value)?.slice(0, 40)}`);
    return;
  }
  if (schema.minimum !== undefined && value < schema.minimum) errors.push(`${path}: ${value} < ${schema.minimum}`);
  if (schema.maximum !== undefined && value > schema.maximum) errors.push(`${path}: ${value} > ${schema.maximum}`);
  if (schema.contentEncoding === "base64" && !/^[A-Za-z0-9+/]*={0,2}$/.test(value)) {
    errors.push(`${path}: not base64`);
  }
  if (t === "object") {
    for (const k of schema.required || []) if (!(k in value)) errors.push(`${path}.${k}: required, missing`);
    for (const [k, s] of Object.entries(schema.properties || {})) {
      if (k in value) validate(s, value[k], `${path}.${k}`, errors);
    }
    if (schema.properties && schema.title && schema.title.startsWith("foxglove.")) {
      for (const k of Object.keys(value)) {
        if (!(k in schema.properties)) errors.push(`${path}.${k}: not a field of ${schema.title}`);
      }
    }
  }
  if (t === "array" && schema.items) value.forEach((v, i) => validate(schema.items, v, `${path}[${i}]`, errors));
}
function validateOk(schema, value) {
  const e = [];
  validate(schema, value, "", e);
  return e.length === 0;
}

// ---- what each Foxglove type's binary fields must hold -------------------------------
function b64len(s) {
  return Buffer.from(s, "base64").length;
}
function checkPayload(schemaName, msg, errors) {
  if (schemaName === "foxglove.CompressedImage") {
    const b = Buffer.from(msg.data, "base64");
    if (msg.format === "jpeg" && !(b[0] === 0xff && b[1] === 0xd8 && b[b.length - 2] === 0xff && b[b.length - 1] === 0xd9)) {
      errors.push("data: not a whole JPEG (SOI..EOI)");
    }
  } else if (schemaName === "foxglove.PointCloud") {
    const n = b64len(msg.data);
    if (msg.point_stride <= 0 || n % msg.point_stride !== 0) errors.push(`data: ${n} bytes, not a multiple of point_stride ${msg.point_stride}`);
    for (const f of msg.fields) if (f.offset >= msg.point_stride) errors.push(`fields.${f.name}: offset past the stride`);
    if (!msg.fields.some((f) => f.name === "class")) errors.push("fields: no class field");
  } else if (schemaName === "foxglove.Grid") {
    const n = b64len(msg.data);
    if (msg.row_stride !== msg.column_count * msg.cell_stride) errors.push("row_stride != column_count x cell_stride");
    if (n % msg.row_stride !== 0) errors.push(`data: ${n} bytes, not whole rows of ${msg.row_stride}`);
  } else if (schemaName === "foxglove.LaserScan") {
    if (msg.ranges.length !== msg.intensities.length) errors.push("ranges and intensities differ in length");
    if (msg.ranges.some((r) => r < 0)) errors.push("negative range");
  }
}

// ---- CRC-32 (IEEE), for the data-section CRC the readers do not check ----------------
const CRC_TABLE = (() => {
  const t = new Uint32Array(256);
  for (let n = 0; n < 256; n++) {
    let c = n;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    t[n] = c >>> 0;
  }
  return t;
})();
function crc32(buf) {
  let c = 0xffffffff;
  for (let i = 0; i < buf.length; i++) c = CRC_TABLE[(c ^ buf[i]) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

function readableOf(buf) {
  return {
    size: async () => BigInt(buf.length),
    read: async (offset, length) => {
      if (offset + length > BigInt(buf.length)) throw new Error(`read past the end (${offset}+${length})`);
      return buf.subarray(Number(offset), Number(offset + length));
    },
  };
}

// Reads the file front to back; returns {messages, complete}. Throws on a bad record/CRC.
function streamRead(buf) {
  const reader = new McapStreamReader({ validateCrcs: true });
  reader.append(buf);
  const messages = [];
  for (let r; (r = reader.nextRecord()); ) if (r.type === "Message") messages.push(r);
  return { messages, complete: reader.done() };
}

async function check(file, opts) {
  const buf = fs.readFileSync(file);
  const reader = await McapIndexedReader.Initialize({ readable: readableOf(buf) }); // footer, summary CRC
  const problems = [];
  if (reader.chunkIndexes.length === 0) problems.push("no chunk index in the summary");
  if (!reader.statistics) problems.push("no statistics in the summary");
  if (reader.dataSectionCrc !== undefined && reader.dataSectionCrc !== 0) {
    const crc = crc32(buf.subarray(0, Number(reader.dataEndOffset)));
    if (crc !== reader.dataSectionCrc) problems.push(`data section CRC ${crc} != DataEnd's ${reader.dataSectionCrc}`);
  } else {
    problems.push("DataEnd has no data section CRC");
  }
  const decoder = new TextDecoder("utf-8", { fatal: true });
  const perChannel = new Map();
  const lastTime = new Map();
  let invalid = 0;
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    const ch = reader.channelsById.get(m.channelId);
    const schema = reader.schemasById.get(ch.schemaId);
    perChannel.set(ch.id, (perChannel.get(ch.id) || 0) + 1);
    if (lastTime.has(ch.id) && m.logTime < lastTime.get(ch.id)) problems.push(`${ch.topic}: log time goes back at #${m.sequence}`);
    lastTime.set(ch.id, m.logTime);
    const errors = [];
    let msg;
    try {
      msg = JSON.parse(decoder.decode(m.data));
    } catch (e) {
      errors.push(`not JSON: ${e.message}`);
    }
    if (msg !== undefined) {
      const ours = JSON.parse(decoder.decode(schema.data));
      validate(ours, msg, "", errors);
      if (schema.name.startsWith("foxglove.")) {
        const official = foxgloveJsonSchemas[schema.name.slice("foxglove.".length)];
        if (!official) errors.push(`@foxglove/schemas has no ${schema.name}`);
        else validate(official, msg, "", errors);
      }
      if (errors.length === 0) checkPayload(schema.name, msg, errors);
    }
    if (errors.length > 0) {
      ++invalid;
      if (invalid <= 5) problems.push(`${ch.topic} #${m.sequence} (${schema.name}): ${errors.slice(0, 3).join("; ")}`);
    }
  }
  let total = 0;
  for (const [id, ch] of reader.channelsById) {
    const n = perChannel.get(id) || 0;
    total += n;
    const stat = reader.statistics?.channelMessageCounts.get(id);
    if (stat !== undefined && BigInt(n) !== stat) problems.push(`${ch.topic}: ${n} messages read, statistics say ${stat}`);
    if (opts.minPerTopic > 0 && n < opts.minPerTopic) problems.push(`${ch.topic}: ${n} messages, expected at least ${opts.minPerTopic}`);
  }
  for (const t of opts.expectTopics) {
    if (![...reader.channelsById.values()].some((c) => c.topic === t)) problems.push(`no channel ${t}`);
  }
  const streamed = streamRead(buf);
  if (!streamed.complete) problems.push("the stream reader did not reach the footer");
  if (streamed.messages.length !== total) problems.push(`stream reader: ${streamed.messages.length} messages, indexed: ${total}`);
  return { reader, perChannel, total, invalid, problems };
}

async function damageSelftest(file) {
  const buf = fs.readFileSync(file);
  const full = await check(file, { expectTopics: [], minPerTopic: 0 });
  if (full.problems.length) throw new Error(`the intact file fails: ${full.problems[0]}`);
  const chunkEnds = full.reader.chunkIndexes.map((c) => Number(c.chunkStartOffset + c.chunkLength));
  const failures = [];
  // Cut at 1/8 .. 7/8 of the file and just before the footer: the indexed reader must
  // refuse (no footer/summary); the stream reader must deliver the messages of every
  // chunk before the cut, then stop short of the footer (reported as truncated).
  const cuts = [1, 2, 3, 4, 5, 6, 7].map((k) => Math.floor((buf.length * k) / 8)).concat([buf.length - 9]);
  for (const cut of cuts) {
    const part = buf.subarray(0, cut);
    let refused = false;
    try {
      await McapIndexedReader.Initialize({ readable: readableOf(part) });
    } catch (e) {
      refused = true;
    }
    if (!refused) failures.push(`cut at ${cut}: the indexed reader accepted it`);
    let s;
    try {
      s = streamRead(part);
    } catch (e) {
      failures.push(`cut at ${cut}: the stream reader threw (${e.message}) instead of stopping`);
      continue;
    }
    if (s.complete) failures.push(`cut at ${cut}: the stream reader says complete`);
    const wholeChunks = full.reader.chunkIndexes.filter((c, i) => chunkEnds[i] <= cut);
    // Every whole chunk's messages, at least: each chunk before the cut read by itself.
    let expected = 0;
    for (const c of wholeChunks) {
      // the chunk's message index records: opcode, u64 length, u16 channel, u32 bytes, 16 per entry
      for (const off of c.messageIndexOffsets.values()) expected += buf.readUInt32LE(Number(off) + 9 + 2) / 16;
    }
    if (s.messages.length < expected) failures.push(`cut at ${cut}: ${s.messages.length} messages recovered, ${expected} in whole chunks`);
  }
  // A flipped byte inside the first chunk's records: the chunk CRC catches it, in both readers.
  const c0 = full.reader.chunkIndexes[0];
  const bad = Buffer.from(buf);
  bad[Number(c0.chunkStartOffset) + 9 + 40 + 30] ^= 0x01;
  let indexedCaught = false;
  try {
    const r = await McapIndexedReader.Initialize({ readable: readableOf(bad) });
    for await (const _ of r.readMessages({ validateCrcs: true })) void _;
  } catch (e) {
    indexedCaught = /CRC/i.test(e.message);
  }
  if (!indexedCaught) failures.push("a flipped chunk byte was not caught by the indexed reader's CRC check");
  let streamCaught = false;
  try {
    streamRead(bad);
  } catch (e) {
    streamCaught = /CRC/i.test(e.message);
  }
  if (!streamCaught) failures.push("a flipped chunk byte was not caught by the stream reader's CRC check");
  // A flipped byte in the summary: the summary CRC catches it.
  const sbad = Buffer.from(buf);
  sbad[Number(full.reader.footer.summaryStart) + 20] ^= 0x01;
  let summaryCaught = false;
  try {
    await McapIndexedReader.Initialize({ readable: readableOf(sbad) });
  } catch (e) {
    summaryCaught = /CRC/i.test(e.message);
  }
  if (!summaryCaught) failures.push("a flipped summary byte was not caught by the summary CRC");
  return { cuts: cuts.length, failures };
}

async function main() {
  const args = process.argv.slice(2);
  const opts = { expectTopics: [], minPerTopic: 0 };
  let file, selftest = false;
  for (let i = 0; i < args.length; i++) {
    if (args[i] === "--expect-topics") opts.expectTopics = args[++i].split(",");
    else if (args[i] === "--min-per-topic") opts.minPerTopic = Number(args[++i]);
    else if (args[i] === "--damage-selftest") selftest = true;
    else if (args[i] === "--help" || args[i] === "-h") {
      console.log(fs.readFileSync(__filename, "utf8").split("\n").slice(1, 19).map((l) => l.replace(/^\/\/ ?/, "")).join("\n"));
      return 0;
    } else file = args[i];
  }
  if (!file) {
    console.error("check_mcap: usage: node check_mcap.js [--damage-selftest] FILE.mcap (try --help)");
    return 2;
  }
  if (selftest) {
    const r = await damageSelftest(file);
    for (const f of r.failures) console.error(`check_mcap: ${file}: ${f}`);
    console.log(`check_mcap: ${file}: damage self-test: ${r.cuts} cuts and 3 flipped bytes, ${r.failures.length} not reported`);
    return r.failures.length ? 1 : 0;
  }
  let r;
  try {
    r = await check(file, opts);
  } catch (e) {
    console.error(`check_mcap: ${file}: unreadable: ${e.message}`);
    return 1;
  }
  console.log(`check_mcap: ${file}: ${r.reader.chunkIndexes.length} chunks, ${r.reader.channelsById.size} channels, ${r.total} messages, ${r.invalid} invalid`);
  for (const [id, ch] of r.reader.channelsById) {
    const schema = r.reader.schemasById.get(ch.schemaId);
    console.log(`  ${ch.topic.padEnd(18)} ${schema.name.padEnd(26)} ${r.perChannel.get(id) || 0}`);
  }
  for (const p of r.problems) console.error(`check_mcap: ${file}: ${p}`);
  return r.problems.length ? 1 : 0;
}

main().then(
  (code) => process.exit(code),
  (e) => {
    console.error(`check_mcap: ${e.stack || e}`);
    process.exit(1);
  },
);

// Checks an MCAP file of `wmr export --mcap` with readers no one in wmr wrote (tests/system/mcap.sh):
// npm's @mcap/core parses every record (CRCs validated) and reads through the index, and each
// message is decoded with the schema its channel declares (@foxglove/omgidl-parser +
// @foxglove/omgidl-serialization, what Foxglove itself uses); the values must equal the SQLite
// recording's, field by field (EXPECTED.json, written by tests/system/mcap_expected.py).
//
//   node check_mcap.mjs FILE.mcap EXPECTED.json
//
// Exit 0: all equal (a summary line on stdout); 1: the first differences, on stderr.
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { open, readFile } from "node:fs/promises";

const [file, expectedFile] = process.argv.slice(2);
if (!file || !expectedFile) {
  console.error("usage: node check_mcap.mjs FILE.mcap EXPECTED.json");
  process.exit(2);
}
const expected = JSON.parse(await readFile(expectedFile, "utf8"));
const problems = [];
const problem = (...why) => {
  if (problems.length < 20) problems.push(why.join(" "));
};

// 1. Every record, streamed from the start, with every CRC checked.
const bytes = await readFile(file);
const stream = new McapStreamReader({ validateCrcs: true });
stream.append(bytes);
const opcounts = {};
for (let r; (r = stream.nextRecord()); ) opcounts[r.type] = (opcounts[r.type] ?? 0) + 1;
if (!stream.done()) problem("the stream reader did not reach the end of a complete file");

// 2. Through the index (footer, summary, chunk indexes, message indexes).
const fh = await open(file, "r");
const readable = {
  size: async () => BigInt((await fh.stat()).size),
  read: async (offset, size) => {
    const buf = new Uint8Array(Number(size));
    await fh.read(buf, 0, buf.length, Number(offset));
    return buf;
  },
};
const reader = await McapIndexedReader.Initialize({ readable });

// Decoders by schema, from the IDL the file carries.
const decoders = new Map();
for (const [id, s] of reader.schemasById) {
  if (s.encoding !== "omgidl") problem(`schema ${s.name}: encoding ${s.encoding}, expected omgidl`);
  const defs = parseIDL(new TextDecoder().decode(s.data));
  decoders.set(id, { reader: new MessageReader(s.name, defs), defs });
}

// A decoded value in the recording's spelling: enums by name (the enumerator without its
// TYPE_NAME_ prefix, lower case), integers as decimal strings, structs and sequences as JSON.
const byName = (defs) => new Map(defs.map((d) => [d.name, d]));
function enumName(defs, enumType, value) {
  const e = byName(defs).get(enumType);
  const c = e?.definitions.find((d) => d.isConstant && d.value === value);
  if (!c) return `?${value}`;
  const prefix = enumType.split("::").pop().replace(/([a-z0-9])([A-Z])/g, "$1_$2").toUpperCase() + "_";
  return c.name.startsWith(prefix) ? c.name.slice(prefix.length).toLowerCase() : c.name;
}
function asJson(defs, field, value) {
  // Array.from: a sequence of a primitive type decodes to a typed array (Uint16Array, ...).
  if (field.isArray) return Array.from(value, (v) => asJson(defs, { ...field, isArray: false }, v));
  if (field.enumType) return enumName(defs, field.enumType, value);
  if (field.isComplex) {
    const t = byName(defs).get(field.type);
    return Object.fromEntries(t.definitions.filter((d) => !d.isConstant).map((d) => [d.name, asJson(defs, d, value[d.name])]));
  }
  return typeof value === "bigint" ? Number(value) : value;
}
// The cell of column `path` ("goal.x") of message `msg` of type `type`.
function cell(defs, type, msg, path) {
  let t = byName(defs).get(type);
  let v = msg;
  let f;
  for (const part of path.split(".")) {
    f = t?.definitions.find((d) => d.name === part && !d.isConstant);
    if (!f) return { missing: path };
    v = v[part];
    t = f.isComplex && !f.isArray ? byName(defs).get(f.type) : undefined;
  }
  if (f.isArray || f.isComplex) return JSON.stringify(asJson(defs, f, v));
  if (f.enumType) return enumName(defs, f.enumType, v);
  if (typeof v === "boolean") return v ? "1" : "0";
  if (typeof v === "bigint" || Number.isInteger(v) && f.type !== "float64" && f.type !== "float32") return String(v);
  return v;
}
const sameJson = (a, b) => JSON.stringify(JSON.parse(a)) === JSON.stringify(JSON.parse(b));

const channels = [...reader.channelsById.values()];
const stats = reader.statistics;
let total = 0;
for (const [topic, want] of Object.entries(expected.topics)) {
  const ch = channels.find((c) => c.topic === topic);
  if (!ch) {
    problem(`no channel ${topic}`);
    continue;
  }
  if (ch.messageEncoding !== "cdr") problem(`${topic}: message encoding ${ch.messageEncoding}, expected cdr`);
  const schema = reader.schemasById.get(ch.schemaId);
  if (schema?.name !== want.type) problem(`${topic}: schema ${schema?.name}, expected ${want.type}`);
  const counted = stats?.channelMessageCounts.get(ch.id);
  if (counted !== BigInt(want.info_samples)) problem(`${topic}: statistics count ${counted}, wmr info says ${want.info_samples}`);
  const { reader: dec, defs } = decoders.get(ch.schemaId);
  let i = 0;
  for await (const m of reader.readMessages({ topics: [topic], validateCrcs: true })) {
    const row = want.rows[i++];
    if (!row) continue;
    if (m.logTime !== BigInt(row[0])) problem(`${topic} #${i}: log time ${m.logTime}, recorded ${row[0]}`);
    const msg = dec.readMessage(m.data);
    want.fields.forEach((path, k) => {
      const got = cell(defs, want.type, msg, path);
      const exp = row[k + 1];
      const equal = typeof exp === "string" && exp.startsWith("[") || typeof exp === "string" && exp.startsWith("{")
        ? typeof got === "string" && sameJson(got, exp)
        : got === exp;
      if (!equal) problem(`${topic} #${i} ${path}: decoded ${JSON.stringify(got)}, recorded ${JSON.stringify(exp)}`);
    });
  }
  if (i !== want.rows.length || i !== want.info_samples) {
    problem(`${topic}: ${i} messages read through the index, ${want.rows.length} rows recorded, wmr info says ${want.info_samples}`);
  }
  total += i;
}
for (const ch of channels) {
  if (!(ch.topic in expected.topics)) problem(`channel ${ch.topic} is not a topic of the recording`);
}
if (stats?.messageCount !== BigInt(total)) problem(`statistics: ${stats?.messageCount} messages, ${total} read`);
let meta;
for await (const m of reader.readMetadata({ name: "wmr-recording" })) meta = Object.fromEntries(m.metadata);
const sorted = (o) => JSON.stringify(Object.entries(o ?? {}).sort(([a], [b]) => (a < b ? -1 : a > b ? 1 : 0)));
if (sorted(meta) !== sorted(expected.metadata)) problem("metadata wmr-recording differs from the recording's");
await fh.close();

if (problems.length) {
  console.error(`${file}: ${problems.length}${problems.length === 20 ? "+" : ""} differences:\n  ` + problems.join("\n  "));
  process.exit(1);
}
console.log(
  `${file}: ${total} messages on ${channels.length} channels equal the recording field by field; ` +
    `records ${JSON.stringify(opcounts)}; ${reader.chunkIndexes.length} chunks indexed`,
);

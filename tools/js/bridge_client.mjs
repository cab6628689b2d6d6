// A Foxglove WebSocket client no one in wmr wrote (npm's @foxglove/ws-protocol, the client
// library of Foxglove's own protocol) against wmr-bridge; messages decoded with the schema each
// channel advertises (@foxglove/omgidl-parser + @foxglove/omgidl-serialization).
//
//   node bridge_client.mjs samples URL TOPIC N [TIMEOUT_S]   N messages of TOPIC, one JSON line each
//   node bridge_client.mjs hostile URL                       bad requests get status errors, the
//                                                            connection keeps working
//   node bridge_client.mjs bench URL SECONDS                 every channel, until SECONDS or SIGTERM;
//                                                            JSON: messages (per channel), latency
//                                                            writer stamp -> here (us)
//
// Exit 0 on success; 1 with the reason on stderr.
import wsProtocol from "@foxglove/ws-protocol";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;

const [mode, url, ...rest] = process.argv.slice(2);
const die = (why) => {
  console.error(`bridge_client ${mode}: ${why}`);
  process.exit(1);
};
if (!["samples", "hostile", "bench"].includes(mode) || !url) {
  die("usage: bridge_client.mjs samples URL TOPIC N [TIMEOUT_S] | hostile URL | bench URL SECONDS");
}
const nowNs = () => BigInt(Math.round((performance.timeOrigin + performance.now()) * 1e6));
const plain = (v) =>
  JSON.parse(JSON.stringify(v, (_, x) => (typeof x === "bigint" ? x.toString() : x)));

const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
const client = new FoxgloveClient({ ws });
const channels = new Map();
const readers = new Map(); // channel id -> MessageReader
client.on("error", (e) => die(`connection error: ${e?.message ?? e}`));
client.on("close", () => {
  if (mode !== "bench") die("the server closed the connection");
});

function reader(ch) {
  if (!readers.has(ch.id)) {
    if (ch.schemaEncoding !== "omgidl" || ch.encoding !== "cdr") {
      die(`${ch.topic}: ${ch.schemaEncoding}/${ch.encoding}, expected omgidl/cdr`);
    }
    readers.set(ch.id, new MessageReader(ch.schemaName, parseIDL(ch.schema)));
  }
  return readers.get(ch.id);
}

let serverInfo;
client.on("serverInfo", (info) => (serverInfo = info));

if (mode === "samples") {
  const [topic, nText, timeoutText] = rest;
  const n = Number(nText);
  setTimeout(() => die(`fewer than ${n} messages of ${topic} in ${timeoutText ?? 20} s`), 1000 * Number(timeoutText ?? 20));
  const subs = new Map();
  let got = 0;
  client.on("advertise", (list) => {
    for (const ch of list) {
      channels.set(ch.id, ch);
      if (ch.topic === topic) subs.set(client.subscribe(ch.id), ch);
    }
    if (subs.size === 0) die(`${topic} is not advertised; channels: ${list.map((c) => c.topic).join(", ")}`);
  });
  client.on("message", ({ subscriptionId, timestamp, data }) => {
    const ch = subs.get(subscriptionId);
    if (!ch) die(`a message for subscription ${subscriptionId}, which is not mine`);
    const msg = reader(ch).readMessage(data);
    const latency_us = Number(nowNs() - timestamp) / 1e3;
    console.log(JSON.stringify({ topic: ch.topic, server: serverInfo?.name, timestamp: String(timestamp), latency_us, msg: plain(msg) }));
    if (++got === n) process.exit(0);
  });
}

if (mode === "hostile") {
  // Each bad request must get a status error naming it; afterwards a good one still works.
  const expect = [/not JSON/, /"op"/, /channel 4242 is not advertised/, /not supported/];
  const seen = [];
  setTimeout(() => die(`status errors seen: ${JSON.stringify(seen)}; expected ${expect.length} matching ${expect}`), 10000);
  client.on("advertise", (list) => {
    for (const ch of list) channels.set(ch.id, ch);
    ws.send("{not json");
    ws.send(JSON.stringify({ nop: 1 }));
    ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 7, channelId: 4242 }] }));
    ws.send(new Uint8Array([1, 2, 3]));
  });
  let subscribed = false;
  client.on("status", (s) => {
    seen.push(s.message);
    if (s.level === 2 && expect.every((re) => seen.some((m) => re.test(m))) && !subscribed) {
      subscribed = true;
      const ch = [...channels.values()].find((c) => c.topic.endsWith("/clock")) ?? [...channels.values()][0];
      client.subscribe(ch.id);
    }
  });
  client.on("message", ({ data }) => {
    if (!subscribed) die("a message before any valid subscription");
    console.log(`hostile: ${seen.length} status errors, each naming the bad request; then a message of ${data.byteLength} bytes`);
    process.exit(0);
  });
}

if (mode === "bench") {
  // Until SECONDS passed or SIGTERM/SIGINT (tools/bench/bridge.sh stops it after the load).
  const seconds = Number(rest[0] ?? 10);
  const lat = [];
  const perChannel = {};
  const subs = new Map();
  let messages = 0;
  let started;
  const report = () => {
    const wall = (performance.now() - (started ?? performance.now())) / 1e3;
    lat.sort((a, b) => a - b);
    const q = (p) => (lat.length ? lat[Math.floor(p * (lat.length - 1))] : null);
    console.log(JSON.stringify({ channels: channels.size, messages, per_s: messages / wall, per_channel: perChannel, median_us: q(0.5), p99_us: q(0.99) }));
    process.exit(0);
  };
  process.on("SIGTERM", report);
  process.on("SIGINT", report);
  setTimeout(report, seconds * 1000);
  client.on("advertise", (list) => {
    for (const ch of list) {
      channels.set(ch.id, ch);
      subs.set(client.subscribe(ch.id), ch.topic);
    }
    started = performance.now();
  });
  client.on("message", ({ subscriptionId, timestamp }) => {
    ++messages;
    const topic = subs.get(subscriptionId);
    perChannel[topic] = (perChannel[topic] ?? 0) + 1;
    lat.push(Number(nowNs() - timestamp) / 1e3);
  });
}

// The bridge benchmark's WebSocket clients (tests/bench/bridge_bench.sh): N clients of
// @foxglove/ws-protocol subscribed to /tf; each FrameTransform's timestamp is the wall clock of
// the DDS write (hexnav_bench_bridge_feed), so receive time - timestamp is the latency from the
// DDS sample to the WebSocket frame at the client. Prints p50 / p99 / max over all clients.
//   node bench_client.js PORT CLIENTS SECONDS
import { connectClient } from "./lib/bridge.js";

const [port, clients, seconds] = process.argv.slice(2).map(Number);
const lat = [];
const cs = [];
for (let i = 0; i < clients; i++) cs.push(await connectClient(port, ["/tf"]).ready);
for (const c of cs)
  c.client.on("message", (m) => {
    const now = BigInt(Math.round((performance.timeOrigin + performance.now()) * 1e6));
    lat.push(Number(now - m.timestamp) / 1e3);  // us
  });
await new Promise((r) => setTimeout(r, seconds * 1000));
lat.sort((a, b) => a - b);
const q = (p) => lat[Math.min(lat.length - 1, Math.floor(p * (lat.length - 1)))];
console.log(`bench_client: ${clients} clients, ${lat.length} frames, latency p50 ${q(0.5).toFixed(0)} us, p99 ${q(0.99).toFixed(0)} us, max ${lat.at(-1).toFixed(0)} us`);
for (const c of cs) c.client.close();
process.exit(0);

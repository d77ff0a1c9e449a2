// Driving hexnav-bridge from Node: start it (port 0: the one it logs), Foxglove's own client
// (@foxglove/ws-protocol over the `ws` package), waits with deadlines.
import { spawn } from "node:child_process";
import WebSocket from "ws";
import wsProtocol from "@foxglove/ws-protocol";

const { FoxgloveClient } = wsProtocol;

export function startBridge(bin, args, env) {
  const p = spawn(`${bin}/hexnav-bridge`, ["--port", "0", ...args], { env, stdio: ["ignore", "pipe", "pipe"] });
  let log = "";
  const port = new Promise((resolve, reject) => {
    const onData = (d) => {
      log += d;
      const m = /ws:\/\/[0-9.]+:(\d+)/.exec(log);
      if (m) resolve(Number(m[1]));
    };
    p.stdout.on("data", onData);
    p.stderr.on("data", onData);
    p.on("exit", (code) => reject(new Error(`hexnav-bridge exited ${code} before listening:\n${log}`)));
  });
  return { proc: p, port, log: () => log };
}

export function stopProcess(p) {
  return new Promise((resolve) => {
    if (p.exitCode !== null) return resolve(p.exitCode);
    p.on("exit", (code) => resolve(code));
    p.kill("SIGTERM");
  });
}

export function run(cmd, args, env) {
  return new Promise((resolve, reject) => {
    const p = spawn(cmd, args, { env, stdio: ["ignore", "pipe", "pipe"] });
    let out = "";
    p.stdout.on("data", (d) => (out += d));
    p.stderr.on("data", (d) => (out += d));
    p.on("exit", (code) => (code === 0 ? resolve(out) : reject(new Error(`${cmd} ${args.join(" ")}: exit ${code}\n${out}`))));
  });
}

// A Foxglove client recording everything of the topics it subscribes to (all when `topics` is
// null): messages[topic] = [{timestamp, data (Uint8Array)}]; raw ws available for stalling.
export function connectClient(port, topics = null) {
  const ws = new WebSocket(`ws://127.0.0.1:${port}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const client = new FoxgloveClient({ ws });
  const c = { ws, client, channels: new Map(), bySub: new Map(), messages: {}, serverInfo: null, statuses: [], times: 0 };
  c.ready = new Promise((resolve, reject) => {
    client.on("error", reject);
    client.on("serverInfo", (i) => (c.serverInfo = i));
    client.on("advertise", (chs) => {
      for (const ch of chs) {
        c.channels.set(ch.topic, ch);
        if (topics === null || topics.includes(ch.topic)) c.bySub.set(client.subscribe(ch.id), ch.topic);
      }
      resolve(c);
    });
  });
  client.on("message", (m) => {
    const topic = c.bySub.get(m.subscriptionId);
    (c.messages[topic] ??= []).push({ timestamp: m.timestamp, data: new Uint8Array(m.data.buffer, m.data.byteOffset, m.data.byteLength).slice() });
  });
  client.on("status", (s) => c.statuses.push(s));
  client.on("time", () => c.times++);
  return c;
}

// detail (optional): what to say beside the timeout (the state seen, a log).
export async function waitFor(what, pred, timeoutMs, detail = null) {
  const until = Date.now() + timeoutMs;
  while (!pred()) {
    if (Date.now() > until) throw new Error(`timed out after ${timeoutMs} ms waiting for ${what}${detail ? `: ${detail()}` : ""}`);
    await new Promise((r) => setTimeout(r, 20));
  }
}

export const json = (m) => JSON.parse(new TextDecoder().decode(m.data));

// hexnav-bridge during a lockstep mission, seen by Foxglove's own WebSocket client
// (@foxglove/ws-protocol), its JSON messages validated against Foxglove's JSON schemas
// (@foxglove/schemas, ajv), its CDR decoded from the advertised IDL (@foxglove/omgidl-*)
// (docs/bridge.md#tests). Env: HEXNAV_BIN, HEXNAV_SCENARIO, HEXNAV_DOMAIN, HEXNAV_WORK,
// HEXNAV_FLY_TRAJECTORY (hexnav fly's trajectory.csv of the same scenario and seed).
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import Ajv from "ajv";
import { createRequire } from "node:module";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { connectClient, json, run, startBridge, stopProcess, waitFor } from "./lib/bridge.js";
import { readTrajectory } from "./lib/mcap.js";

const schemas = createRequire(import.meta.url)("@foxglove/schemas/jsonschema");
const E = (k) => {
  if (!process.env[k]) throw new Error(`set ${k}`);
  return process.env[k];
};
const bin = E("HEXNAV_BIN"), work = E("HEXNAV_WORK"), domain = E("HEXNAV_DOMAIN");
const env = { ...process.env };

test("hexnav-bridge: channels, Foxglove schemas, path = GlobalPath, pop-ups appear and go, poses = trajectory, late subscriber, stalled client", async () => {
  const bridge = startBridge(bin, ["--domain", domain, "--queue", "12000", "--status-period", "1"], env);
  try {
    const port = await bridge.port;
    const scene = ["/hexnav/scene/map", "/hexnav/scene/threats", "/hexnav/scene/paths", "/hexnav/scene/trails", "/tf", "/hexnav/flight",
      "hexnav/global_path"];
    const watcher = await connectClient(port, scene).ready;
    // A client that subscribes to everything and then reads nothing more: its queue overflows.
    const stalled = await connectClient(port, null).ready;
    stalled.ws._socket.pause();

    // Advertised: every well-known channel with Foxglove's schema name, every hexnav topic as CDR + omgidl.
    assert.deepEqual(watcher.serverInfo.capabilities, ["time"]);
    const ch = watcher.channels;
    assert.equal(ch.get("/hexnav/scene/map").schemaName, "foxglove.SceneUpdate");
    assert.equal(ch.get("/hexnav/scene/map").encoding, "json");
    assert.equal(ch.get("/tf").schemaName, "foxglove.FrameTransform");
    for (const t of ["mission_request", "global_path", "threat_report", "vehicle_state", "velocity_command", "sim_clock",
      "executive_status", "planner_status"]) {
      const c = ch.get(`hexnav/${t}`);
      assert.ok(c, `hexnav/${t} advertised`);
      assert.equal(c.encoding, "cdr");
      assert.equal(c.schemaEncoding, "omgidl");
      parseIDL(c.schema);  // Foxglove can parse what it is given
    }

    const out = await run(`${bin}/hexnav`, ["mission", E("HEXNAV_SCENARIO"), "--domain", domain, "--out", `${work}/mission`, "--timeout", "300"], env);
    assert.match(out, /reached the goal/);
    // Stalling a client changed nothing: the lockstep trajectory is still hexnav fly's, byte for byte.
    assert.equal(readFileSync(`${work}/mission/trajectory.csv`, "utf8"), readFileSync(E("HEXNAV_FLY_TRAJECTORY"), "utf8"));
    const trajectory = readTrajectory(`${work}/mission/trajectory.csv`);
    await waitFor("every pose", () => (watcher.messages["/tf"]?.length ?? 0) >= trajectory.length, 60000);
    await waitFor("the end status", () => (watcher.messages["/hexnav/flight"] ?? []).some((m) => json(m).finished), 60000);

    // Every JSON message is valid against Foxglove's own schema.
    const ajv = new Ajv({ strict: false, allErrors: true });
    const validScene = ajv.compile(schemas.SceneUpdate), validTf = ajv.compile(schemas.FrameTransform);
    for (const t of scene.filter((s) => s.startsWith("/hexnav/scene")))
      for (const m of watcher.messages[t] ?? []) assert.ok(validScene(json(m)), `${t}: ${ajv.errorsText(validScene.errors)}`);
    for (const m of watcher.messages["/tf"]) assert.ok(validTf(json(m)), `/tf: ${ajv.errorsText(validTf.errors)}`);

    // The path drawn is the GlobalPath sent: same key nodes, per plan.
    const gp = ch.get("hexnav/global_path");
    const reader = new MessageReader(gp.schemaName, parseIDL(gp.schema));
    const plans = watcher.messages["hexnav/global_path"].map((m) => reader.readMessage(m.data));
    const paths = watcher.messages["/hexnav/scene/paths"].map(json).flatMap((u) => u.entities);
    assert.ok(plans.length >= 1);
    assert.equal(paths.length, plans.filter((p) => p.status === 0).length);
    for (const p of plans) {
      const drawn = paths.find((e) => e.metadata.find((k) => k.key === "plan_id").value === String(p.plan_id));
      assert.ok(drawn, `plan ${p.plan_id} drawn`);
      assert.deepEqual(drawn.lines[0].points.map((q) => [q.x, q.y]), p.key_nodes_m.map((k) => [k.x_m, k.y_m]));
    }

    // Pop-ups: each appears as an entity and is deleted (the simulator disposes them at the end:
    // the deletions may reach the client after the end status, so wait for them).
    const threatIds = (kind) => new Set((watcher.messages["/hexnav/scene/threats"] ?? []).map(json)
      .flatMap((u) => kind === "appeared" ? u.entities.map((e) => e.id) : u.deletions.map((d) => d.id)));
    await waitFor("every pop-up deleted", () => {
      const a = threatIds("appeared"), d = threatIds("deleted");
      return a.size > 0 && [...a].every((id) => d.has(id));
    }, 60000, () => `appeared ${[...threatIds("appeared")]}, deleted ${[...threatIds("deleted")]}; bridge log:\n${bridge.log()}`);
    const updates = watcher.messages["/hexnav/scene/threats"].map(json);
    const appeared = updates.flatMap((u) => u.entities.map((e) => e.id)), deleted = updates.flatMap((u) => u.deletions.map((d) => d.id));
    const popups = (readFileSync(E("HEXNAV_SCENARIO"), "utf8").match(/appear_s/g) ?? []).length;
    assert.equal(new Set(appeared).size, popups);
    assert.deepEqual([...new Set(deleted)].sort(), [...new Set(appeared)].sort());

    // The pose follows trajectory.csv: one FrameTransform per state, at its time and place.
    const poses = watcher.messages["/tf"].map(json);
    assert.equal(poses.length, trajectory.length);
    for (let i = 0; i < trajectory.length; i++) {
      const p = poses[i], r = trajectory[i];
      assert.equal(p.timestamp.sec + p.timestamp.nsec / 1e9, r.t_s);
      // trajectory.csv prints 10 significant digits
      const near = (a, b) => Math.abs(a - b) <= 1e-9 * Math.max(1, Math.abs(b));
      assert.ok(near(p.translation.x, r.x_m) && near(p.translation.y, r.y_m), `pose ${i}: ${JSON.stringify(p.translation)} vs ${r.x_m}, ${r.y_m}`);
      assert.ok(Math.abs(2 * Math.atan2(p.rotation.z, p.rotation.w) - r.heading_rad) < 1e-8, `heading ${i}`);
    }
    assert.equal(json(watcher.messages["/hexnav/flight"].at(-1)).mode, "arrived");
    assert.ok(watcher.times > 0, "time frames");

    // A late subscriber (after the mission) gets the map, the last path and the last pose, and no pop-up (all withdrawn).
    const late = await connectClient(port, ["/hexnav/scene/map", "/hexnav/scene/paths", "/hexnav/scene/threats", "/tf"]).ready;
    await waitFor("the latched map, path and pose", () => late.messages["/hexnav/scene/map"] && late.messages["/hexnav/scene/paths"] && late.messages["/tf"], 10000);
    const map = json(late.messages["/hexnav/scene/map"][0]);
    assert.ok(validScene(map));
    assert.ok(map.entities.find((e) => e.id === "map/obstacles").triangles[0].points.length > 0);
    assert.equal(json(late.messages["/hexnav/scene/paths"].at(-1)).entities[0].metadata.find((k) => k.key === "plan_id").value,
      String(plans.at(-1).plan_id));
    assert.deepEqual(json(late.messages["/tf"].at(-1)).translation.x, poses.at(-1).translation.x);
    assert.equal(late.messages["/hexnav/scene/threats"], undefined);

    // The stalled client's frames were dropped (oldest first) and reported; nobody else lost any.
    await waitFor("a status line counting the drops", () => /[1-9][0-9]* frames dropped/.test(bridge.log()), 10000);
    late.client.close();
    watcher.client.close();
    stalled.ws.terminate();
  } finally {
    assert.equal(await stopProcess(bridge.proc), 0, bridge.log());
  }
});

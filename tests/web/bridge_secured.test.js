// hexnav-bridge secured as the observer role (read permissions only) beside a secured lockstep
// mission (docs/bridge.md#tests). Env: HEXNAV_BIN, HEXNAV_SCENARIO, HEXNAV_DOMAIN, HEXNAV_WORK,
// HEXNAV_CREDENTIALS (make-credentials.sh's directory with mission-planner, executive-1, sim-1, observer).
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { connectClient, json, run, startBridge, stopProcess, waitFor } from "./lib/bridge.js";
import { readDecoded, readTrajectory } from "./lib/mcap.js";

const E = (k) => {
  if (!process.env[k]) throw new Error(`set ${k}`);
  return process.env[k];
};

test("secured: the observer bridge reads what the role may, is refused the rest, and the flight is unchanged", async () => {
  const bin = E("HEXNAV_BIN"), domain = E("HEXNAV_DOMAIN"), work = E("HEXNAV_WORK"), cred = E("HEXNAV_CREDENTIALS");
  const bridge = startBridge(bin, ["--domain", domain, "--security", `${cred}/observer`, "--scenario", E("HEXNAV_SCENARIO"),
    "--queue", "100000", "--status-period", "0"], process.env);
  try {
    const port = await bridge.port;
    const c = await connectClient(port, ["/tf", "/hexnav/scene/map", "hexnav/vehicle_state"]).ready;
    // The role's read permissions: these topics are read; the others DDS Security refused, and they are not advertised.
    assert.match(bridge.log(), /secured|observer/i);
    for (const t of ["mission_request", "replan_request", "velocity_command", "flight_command"]) {
      assert.match(bridge.log(), new RegExp(`not read \\(not permitted\\?\\): hexnav/${t}`), bridge.log());
      assert.equal(c.channels.get(`hexnav/${t}`), undefined);
    }
    for (const t of ["global_path", "threat_report", "vehicle_state", "sim_clock", "executive_status", "planner_status"])
      assert.ok(c.channels.get(`hexnav/${t}`), `hexnav/${t} advertised`);
    // The map from --scenario (the observer may not read MissionRequest).
    await waitFor("the map", () => c.messages["/hexnav/scene/map"], 10000);

    const out = await run(`${bin}/hexnav`, ["mission", E("HEXNAV_SCENARIO"), "--domain", domain, "--out", `${work}/mission`,
      "--secure", cred, "--record", `${work}/secured.mcap`, "--timeout", "300"], process.env);
    assert.match(out, /reached the goal/);
    assert.equal(readFileSync(`${work}/mission/trajectory.csv`, "utf8"), readFileSync(`${work}/fly/trajectory.csv`, "utf8"));
    const trajectory = readTrajectory(`${work}/mission/trajectory.csv`);
    const rows = trajectory.length;
    const poseT = (m) => { const p = json(m); return p.timestamp.sec + p.timestamp.nsec / 1e9; };
    await waitFor("the last pose", () => (c.messages["/tf"] ?? []).some((m) => poseT(m) === trajectory.at(-1).t_s), 60000);
    // The bridge was up before the mission, but its secured handshake with the simulator (a new
    // participant) may end after the first states were written (volatile samples, under load):
    // a missed beginning of at most a tenth is allowed; from the first pose on, every state, in order.
    const times = c.messages["/tf"].map(poseT);
    const first = trajectory.findIndex((r) => r.t_s === times[0]);
    assert.ok(first >= 0 && first <= rows / 10, `first pose at ${times[0]} s, row ${first} of ${rows}`);
    assert.deepEqual(times, trajectory.slice(first).map((r) => r.t_s));
    assert.equal(c.messages["hexnav/vehicle_state"].length, rows - first);
    // hexnav mission --secure --record records as the observer too: what it may read, nothing else.
    const { byTopic } = await readDecoded(`${work}/secured.mcap`);
    assert.equal(byTopic["hexnav/vehicle_state"].length, rows);
    assert.equal(byTopic["hexnav/mission_request"], undefined);
    assert.equal(byTopic["hexnav/velocity_command"], undefined);
    // The observer may write nothing: its permissions refuse a VehicleState writer (security_dds_test
    // shows the same for global_path and velocity_command).
    const refused = await run(`${bin}/hexnav_bench_bridge_feed`, ["1", "10", "1", domain], { ...process.env, HEXNAV_SECURITY_DIR: `${cred}/observer` })
      .then(() => null, (e) => e.message);
    assert.ok(refused !== null, "the observer created a VehicleState writer");
    assert.match(refused, /exit 1[\s\S]*cannot write VehicleState/);
    c.client.close();
  } finally {
    assert.equal(await stopProcess(bridge.proc), 0, bridge.log());
  }
});

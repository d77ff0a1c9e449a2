// hexnav's MCAP recordings read by the MCAP project's own reader (@mcap/core, CRCs checked) and
// decoded by Foxglove's OMG IDL parser + CDR reader from the IDL text each schema carries; the
// flight in them compared with trajectory.csv (docs/recording.md#tests).
//   HEXNAV_FLY_MCAP, HEXNAV_FLY_TRAJECTORY: hexnav fly --record's file and the same run's trajectory
//   HEXNAV_MISSION_MCAP, HEXNAV_MISSION_TRAJECTORY: hexnav mission --record's (lockstep, same seed)
import { test } from "node:test";
import assert from "node:assert/strict";
import { readDecoded, readTrajectory, streamRecords } from "./lib/mcap.js";

const env = (k) => {
  const v = process.env[k];
  if (!v) throw new Error(`set ${k}`);
  return v;
};

const kTopics = ["hexnav/mission_request", "hexnav/global_path", "hexnav/threat_report", "hexnav/vehicle_state",
  "hexnav/velocity_command", "hexnav/sim_clock"];

function checkStructure(path) {
  const records = streamRecords(path);  // throws on a bad CRC or a malformed record
  const types = records.map((r) => r.type);
  assert.equal(types[0], "Header");
  assert.equal(types.at(-1), "Footer");
  for (const t of ["Schema", "Channel", "Message", "MessageIndex", "DataEnd", "Statistics", "ChunkIndex", "SummaryOffset"])
    assert.ok(types.includes(t), `${path}: no ${t} record`);
  return records;
}

function checkAgainstTrajectory(byTopic, trajectory, label) {
  const states = byTopic["hexnav/vehicle_state"];
  assert.equal(states.length, trajectory.length, `${label}: one VehicleState per trajectory row`);
  for (let i = 0; i < trajectory.length; i++) {
    const s = states[i].value, row = trajectory[i];
    assert.equal(Number(s.seq), i + 1);
    assert.equal(states[i].logTime, BigInt(Math.round(row.t_s * 1e9)), `${label}: row ${i} log time`);
    assert.equal(Number(s.stamp_ns) / 1e9, row.t_s);
    // trajectory.csv prints 10 significant digits
    for (const [f, c] of [["x_m", "x_m"], ["y_m", "y_m"], ["heading_rad", "heading_rad"], ["v_mps", "v_mps"]])
      assert.ok(Math.abs(s[f] - row[c]) <= 1e-9 * Math.max(1, Math.abs(row[c])), `${label}: row ${i} ${f} ${s[f]} vs ${row[c]}`);
  }
}

test("hexnav fly --record: a valid MCAP file whose CDR decodes from its IDL and is the trajectory", async () => {
  checkStructure(env("HEXNAV_FLY_MCAP"));
  const { reader, byTopic } = await readDecoded(env("HEXNAV_FLY_MCAP"));
  for (const t of kTopics) assert.ok(byTopic[t]?.length > 0, `no ${t}`);
  for (const s of reader.schemasById.values()) {
    assert.equal(s.encoding, "omgidl");
    assert.match(s.name, /^hexnav::msg::[A-Z][A-Za-z]+$/);
  }
  checkAgainstTrajectory(byTopic, readTrajectory(env("HEXNAV_FLY_TRAJECTORY")), "fly");
  const plans = byTopic["hexnav/global_path"].map((m) => m.value);
  assert.equal(plans[0].plan_id, 1);
  assert.equal(plans[0].status, 0);  // PLAN_OK
  assert.ok(plans[0].key_nodes_m.length >= 2);
  const clocks = byTopic["hexnav/sim_clock"].map((m) => m.value);
  assert.equal(clocks.at(-1).state, 2);  // SIM_FINISHED
  const stats = reader.statistics;
  assert.equal(Number(stats.messageCount), Object.values(byTopic).reduce((n, v) => n + v.length, 0));
});

test("hexnav mission --record: every topic on the wire, the lockstep trajectory, CDR byte-identical to hexnav fly's", async () => {
  checkStructure(env("HEXNAV_MISSION_MCAP"));
  const mission = (await readDecoded(env("HEXNAV_MISSION_MCAP"))).byTopic;
  const fly = (await readDecoded(env("HEXNAV_FLY_MCAP"))).byTopic;
  for (const t of [...kTopics, "hexnav/executive_status", "hexnav/planner_status"]) assert.ok(mission[t]?.length > 0, `no ${t}`);
  checkAgainstTrajectory(mission, readTrajectory(env("HEXNAV_MISSION_TRAJECTORY")), "mission");
  // The same states serialised in-process by Cyclone's serializer and received off the wire.
  const a = fly["hexnav/vehicle_state"], b = mission["hexnav/vehicle_state"];
  assert.equal(a.length, b.length);
  for (let i = 0; i < a.length; i++) assert.deepEqual(Buffer.from(a[i].raw), Buffer.from(b[i].raw), `vehicle_state ${i}`);
  // The pop-ups the simulator reported are the ones hexnav fly recorded.
  const names = (m) => m["hexnav/threat_report"].map((r) => `${r.value.name}@${r.value.stamp_ns}`).sort();
  assert.deepEqual(names(mission), names(fly));
  // The executive arrived.
  const last = mission["hexnav/executive_status"].at(-1).value;
  assert.equal(last.mode, 4);  // MODE_ARRIVED
});

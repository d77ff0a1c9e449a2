// The secured flight system (docs/security.md), end to end on loopback: a secured lockstep mission
// flies hexnav fly's trajectory; a participant without credentials on the same domain sees nothing
// and changes nothing; authenticated identities are refused the topics their role may not write;
// a service with bad credentials refuses to start, naming the file and the fault (exit 2).
// Vehicle separation (one vehicle's key speaking for another) is in security_separation_dds_test.cpp.
#include "security_test_support.hpp"

#include <stdexcept>

#include "hexnav/common/scenario_file.hpp"
#include "hexnav/dds/mission.hpp"

#include <catch2/catch.hpp>

using namespace hexnav::test;
using namespace hexnav::security_test;
namespace dds = hexnav::dds;

namespace {

// The intruder: a plain participant on the mission's domain, reading and writing every topic
// until `stop` exists. Exit status 0 when it matched no secured endpoint and received nothing from
// one, 1 otherwise (the reason on stderr), 3 on an error. It runs in a child process: Cyclone 0.10
// crashes with plain and secured participants in one domain of one process.
int run_intruder(int domain, const hexnav::Scenario& other, const fs::path& stop) {
  try {
    dds::Participant plain(domain, nullptr);
    dds::Topic<hexnav_msg_MissionRequest> t_mission(plain, dds::profile::mission_request());
    dds::Topic<hexnav_msg_GlobalPath> t_path(plain, dds::profile::global_path());
    dds::Topic<hexnav_msg_ThreatReport> t_threat(plain, dds::profile::threat_report());
    dds::Topic<hexnav_msg_VelocityCommand> t_command(plain, dds::profile::velocity_command());
    dds::Topic<hexnav_msg_VehicleState> t_state(plain, dds::profile::vehicle_state());
    dds::Topic<hexnav_msg_ExecutiveStatus> t_status(plain, dds::profile::executive_status());
    dds::Writer<hexnav_msg_MissionRequest> w_mission(plain, t_mission, dds::profile::mission_request());
    dds::Writer<hexnav_msg_GlobalPath> w_path(plain, t_path, dds::profile::global_path());
    dds::Writer<hexnav_msg_ThreatReport> w_threat(plain, t_threat, dds::profile::threat_report());
    dds::Writer<hexnav_msg_VelocityCommand> w_command(plain, t_command, dds::profile::velocity_command());
    dds::Reader<hexnav_msg_MissionRequest> r_mission(plain, t_mission, dds::profile::mission_request());
    dds::Reader<hexnav_msg_GlobalPath> r_path(plain, t_path, dds::profile::global_path());
    dds::Reader<hexnav_msg_VelocityCommand> r_command(plain, t_command, dds::profile::velocity_command());
    dds::Reader<hexnav_msg_VehicleState> r_state(plain, t_state, dds::profile::vehicle_state());
    dds::Reader<hexnav_msg_ExecutiveStatus> r_status(plain, t_status, dds::profile::executive_status());

    // Another mission, a path, a threat over the start, full-speed turning commands: any of
    // them taken would change the flight.
    dds::Sample<hexnav_msg_MissionRequest> m;
    m->vehicle_id = 1;
    m->mission_id = 424242;
    m->seed = 9;
    if (const auto bad = dds::set_scenario_fields(*m, other)) throw std::runtime_error(bad->to_string());
    dds::set_string(m->source, "intruder");
    hexnav_msg_GlobalPath p{};
    p.vehicle_id = 1;
    p.plan_id = 1000;
    hexnav_msg_ThreatReport t{};
    t.source_id = 1;
    t.threat_id = 77;
    t.radius_m = 5000.0;
    hexnav_msg_VelocityCommand c{};
    c.vehicle_id = 1;
    c.v_mps = 40.0;
    c.omega_radps = 1.0;
    int foreign = 0;
    std::string why;
    const auto count = [&](bool is_foreign, const char* what) {
      if (is_foreign && why.empty()) why = what;
      foreign += is_foreign;
    };
    const auto give_up = std::chrono::steady_clock::now() + 600s;
    for (std::uint64_t k = 0; !fs::exists(stop) && std::chrono::steady_clock::now() < give_up; ++k) {
      t.generation = k + 1;
      c.tick = k;
      c.seq = k + 1;
      w_mission.write(*m);
      w_path.write(p);
      w_threat.write(t);
      w_command.write(c);
      // A participant's readers match its own writers: only samples not its own count.
      r_path.take_each([&](const hexnav_msg_GlobalPath& x, const dds_sample_info_t& i) { count(i.valid_data && x.plan_id != 1000, "a path"); });
      r_command.take_each([&](const hexnav_msg_VelocityCommand& x, const dds_sample_info_t& i) { count(i.valid_data && x.v_mps != 40.0, "a command"); });
      r_mission.take_each([&](const hexnav_msg_MissionRequest& x, const dds_sample_info_t& i) { count(i.valid_data && x.mission_id != 424242, "a mission"); });
      r_state.take_each([&](const hexnav_msg_VehicleState&, const dds_sample_info_t&) { count(true, "a vehicle state"); });
      r_status.take_each([&](const hexnav_msg_ExecutiveStatus&, const dds_sample_info_t&) { count(true, "an executive status"); });
      count(r_state.matched() != 0 || r_status.matched() != 0, "a state or status writer matched");
      count(w_mission.matched() > 1 || w_command.matched() > 1 || r_path.matched() > 1, "a secured endpoint matched");
      std::this_thread::sleep_for(20ms);
    }
    if (foreign > 0) std::fprintf(stderr, "intruder: %d foreign samples or matches, first: %s\n", foreign, why.c_str());
    return foreign == 0 ? 0 : 1;
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "intruder: %s\n", ex.what());
    return 3;
  }
}

// command topic (its role neither writes nor reads it). 0 when all of that held and it received
// a status before `stop`.
int run_observer(int domain, const dds::Credentials& cred, const fs::path& stop) {
  try {
    dds::Participant p(domain, &cred);
    dds::Topic<hexnav_msg_GlobalPath> path(p, dds::profile::global_path());
    dds::Topic<hexnav_msg_ExecutiveStatus> status(p, dds::profile::executive_status());
    bool ok = refused("observer writing global_path", [&] { dds::Writer<hexnav_msg_GlobalPath> w(p, path, dds::profile::global_path()); });
    ok &= refused("observer creating velocity_command", [&] { dds::Topic<hexnav_msg_VelocityCommand> t(p, dds::profile::velocity_command()); });
    // executive_status is per vehicle: read in every partition, each sample's writer checked
    dds::WriterPartitions writers;
    dds::Reader<hexnav_msg_ExecutiveStatus> r(p, status, dds::profile::executive_status(), "*", writers);
    unsigned long long genuine = 0, other = 0;
    const auto take = [&] {
      r.take_each([&](const hexnav_msg_ExecutiveStatus& m, const dds_sample_info_t& i) {
        if (i.valid_data) (writers.writer_in(i, dds::WriterPartitions::Prefix::vehicle, m.vehicle_id) ? genuine : other) += 1;
      });
    };
    const auto give_up = std::chrono::steady_clock::now() + 600s;
    while (!fs::exists(stop) && std::chrono::steady_clock::now() < give_up) {
      take();
      std::this_thread::sleep_for(20ms);
    }
    take();
    if (genuine == 0 || other != 0) std::fprintf(stderr, "observer: %llu executive statuses from their vehicle's partition, %llu not\n", genuine, other);
    return ok && genuine > 0 && other == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "observer: %s\n", e.what());
    return 3;
  }
}

// The vehicle: may write its state, may not write a velocity command.
int run_vehicle(int domain, const dds::Credentials& cred) {
  try {
    dds::Participant p(domain, &cred);
    dds::Topic<hexnav_msg_VelocityCommand> command(p, dds::profile::velocity_command());
    dds::Topic<hexnav_msg_VehicleState> state(p, dds::profile::vehicle_state());
    const bool ok = refused("vehicle writing velocity_command", [&] {
      dds::Writer<hexnav_msg_VelocityCommand> w(p, command, dds::profile::velocity_command());
    });
    dds::Writer<hexnav_msg_VehicleState> allowed(p, state, dds::profile::vehicle_state(), "v1");
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vehicle: %s\n", e.what());
    return 3;
  }
}


// executive-1: may not write vehicle 2's commands (a writer in v2 is refused); its writer in v1
// writes commands with vehicle_id 2 until `stop`. Its readers take every vehicle's states and
// every source's threats ("*", as the executive's) and check each sample's writer as the
// executive's input stage does: vehicle-1's states of vehicle 1 and threats of source 1 pass,
// its states of vehicle 2 and threats of source 2 are forgeries. 0 when all of that held.

// executive-1's key answering for vehicle 2: a durable status keyed vehicle 2, written in v1,
// that says command `seq` was accepted; rewritten every 20 ms until `stop`.
int run_status_forger(int domain, const dds::Credentials& cred, std::uint64_t seq, const fs::path& stop) {
  try {
    dds::Participant p(domain, &cred);
    dds::Topic<hexnav_msg_ExecutiveStatus> status(p, dds::profile::executive_status());
    dds::Writer<hexnav_msg_ExecutiveStatus> forged(p, status, dds::profile::executive_status(), "v1");
    hexnav_msg_ExecutiveStatus es{};
    es.vehicle_id = 2;
    es.command_seq = seq;
    es.command_accepted = true;
    const auto give_up = std::chrono::steady_clock::now() + 120s;
    while (!stopped(stop) && std::chrono::steady_clock::now() < give_up) {
      ++es.commands_accepted;
      forged.write(es);
      std::this_thread::sleep_for(20ms);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "status forger: %s\n", e.what());
    return 3;
  }
}

}  // namespace

TEST_CASE("a secured lockstep mission (hexnav mission --secure, throw-away credentials, --ros2-names) flies hexnav fly's trajectory", "[dds][security]") {
  Services s(121);
  const std::string scen = scenario("terrain-20-popups");
  // --secure wins over the suite's HEXNAV_PLAIN=1; --ros2-names' rt/hexnav/... writers are granted too.
  Process mission(bin("hexnav"), {"mission", scen, "--seed", "1", "--out", (s.dir / "mission").string(), "--domain", "121", "--secure", "--keep-logs",
                                  "--ros2-names"},
                  s.dir / "mission.log", dds_env());
  const auto st = mission.wait_exit(300s);
  INFO(s.logs() << read_text(s.dir / "mission" / "logs" / "executive.log"));
  REQUIRE(st.has_value());
  CHECK(*st == 0);
  CHECK(read_text(s.dir / "mission.log").find("secured with throw-away credentials") != std::string::npos);
  CHECK(read_text(s.dir / "mission" / "logs" / "executive.log").find("secured: DDS Security as O=hexnav,CN=executive-1") != std::string::npos);
  check_same_flight(s.dir / "mission", s.fly(scen));
}

TEST_CASE("intruders change nothing: a participant without credentials sees no topic and its writes have no effect, "
          "an observer and a vehicle are refused the topics their roles may not write",
          "[dds][security][intruder]") {
  Services s(122);
  const fs::path cred = credentials();
  const std::string scen = scenario("terrain-20-popups");

  // Each party in a child process of its own, forked before this process touches DDS: Cyclone
  // 0.10 mixes up plain and secured participants, or secured ones with different permissions,
  // in one domain of one process (a crash; topics refused by another participant's permissions).
  const fs::path stop = s.dir / "parties.stop";
  const hexnav::Result<hexnav::Scenario> other = hexnav::load_scenario(scenario("u-trap-20"));
  REQUIRE(other);
  const dds::Credentials observer_cred = role("observer");
  const dds::Credentials vehicle_cred = role("vehicle-1");
  Party intruder(stop, [&] { return run_intruder(s.domain, *other, stop); });
  Party observer(stop, [&] { return run_observer(s.domain, observer_cred, stop); });
  Party vehicle(stop, [&] { return run_vehicle(s.domain, vehicle_cred); });

  Process mission(bin("hexnav"), {"mission", scen, "--seed", "1", "--out", (s.dir / "mission").string(), "--domain", "122", "--secure", cred.string(), "--keep-logs"},
                  s.dir / "mission.log", dds_env());
  const auto st = mission.wait_exit(300s);
  INFO(s.logs() << read_text(s.dir / "mission" / "logs" / "executive.log"));
  REQUIRE(st.has_value());
  CHECK(*st == 0);
  check_same_flight(s.dir / "mission", s.fly(scen));

  // The intruder matched no secured endpoint and received nothing from one; the observer and the
  // vehicle were refused what their roles may not do, and the observer saw the executive's status.
  CHECK(intruder.finish() == 0);
  CHECK(observer.finish() == 0);
  CHECK(vehicle.finish() == 0);
  const std::string exec_log = read_text(s.dir / "mission" / "logs" / "executive.log");
  CHECK(exec_log.find("424242") == std::string::npos);
}

TEST_CASE("a service with bad credentials refuses to start with exit status 2 and names the file and the fault", "[dds][security][refuse]") {
  Services s(123);
  const fs::path good = credentials() / "executive-1";

  // Another CA: a complete, self-consistent set from another make-credentials run.
  make_credentials(s.dir / "other.log", {"--out", (s.dir / "other").string(), "--quiet", "--roles", "executive-1"});
  fs::path other = s.dir / "mixed";
  copy_role(good, other);
  fs::copy_file(s.dir / "other" / "executive-1" / "identity.pem", other / "identity.pem", fs::copy_options::overwrite_existing);
  fs::copy_file(s.dir / "other" / "executive-1" / "identity_key.pem", other / "identity_key.pem", fs::copy_options::overwrite_existing);
  // An expired identity (valid one day in 2020), from its own CA.
  make_credentials(s.dir / "expired.log", {"--out", (s.dir / "expired").string(), "--quiet", "--role", "executive-1", "--start",
                                           "20200101000000Z", "--end", "20200102000000Z"});
  // A tampered permissions file: one topic changed after signing.
  const fs::path tampered = s.dir / "tampered";
  copy_role(good, tampered);
  const std::string p7s = read_text(tampered / "permissions.p7s");
  REQUIRE(p7s.find("hexnav/sim_clock") != std::string::npos);
  std::ofstream(tampered / "permissions.p7s", std::ios::binary | std::ios::trunc) << replace_all(p7s, "hexnav/sim_clock", "hexnav/flight_cmds");

  struct Case {
    fs::path dir;
    std::string file, fault;
  };
  const Case cases[] = {
      {other, (other / "identity.pem").string(), "wrong CA: the identity certificate is not signed by the identity CA"},
      {s.dir / "expired" / "executive-1", (s.dir / "expired" / "executive-1" / "identity.pem").string(), "the identity certificate expired on Jan  2"},
      {tampered, (tampered / "permissions.p7s").string(), "bad S/MIME signature"},
      {s.dir / "nowhere", (s.dir / "nowhere").string(), "missing"},
      // Another role's credentials (valid ones): refused by name, not "internal error".
      {credentials() / "observer", (credentials() / "observer" / "identity.pem").string(),
       "the credentials are of role 'observer', this service runs as executive-1"},
  };
  for (const Case& c : cases) {
    INFO(c.dir);
    Process exec(bin("hexnav-executive"), {"--domain", "123", "--lockstep", "--rt-priority", "0", "--no-mlock", "--security", c.dir.string()},
                 s.dir / "executive.log", dds_env());
    const auto st = exec.wait_exit(60s);
    const std::string log = exec.log();
    INFO(log);
    REQUIRE(st.has_value());
    CHECK(*st == 2);
    CHECK(log.find(c.file + ": " + c.fault) != std::string::npos);
  }
  // Fail closed: neither credentials nor --plain / HEXNAV_PLAIN=1 is a refusal, saying how to run.
  {
    std::map<std::string, std::string> env = dds_env();
    env.erase("HEXNAV_PLAIN");
    Process exec(bin("hexnav-executive"), {"--domain", "123", "--lockstep", "--rt-priority", "0", "--no-mlock"}, s.dir / "closed.log", env);
    REQUIRE(exec.wait_exit(60s) == std::optional<int>(2));
    CHECK(exec.log().find("no credentials and plain not asked for: give --security DIR or set HEXNAV_SECURITY_DIR") != std::string::npos);
    Process sim(bin("hexnav-sim"), {scenario("terrain-20"), "--domain", "123", "--out", (s.dir / "m0").string()}, s.dir / "closed-sim.log", env);
    REQUIRE(sim.wait_exit(60s) == std::optional<int>(2));
    CHECK(sim.log().find("no credentials and plain not asked for") != std::string::npos);
  }
  // The environment variable says the same as the flag; the planner and the simulator refuse too.
  Process planner(bin("hexnav-mission-planner"), {"--domain", "123"}, s.dir / "planner.log",
                  {{"CYCLONEDDS_URI", dds_env().begin()->second}, {dds::kSecurityEnv, tampered.string()}});
  REQUIRE(planner.wait_exit(60s) == std::optional<int>(2));
  CHECK(planner.log().find((tampered / "permissions.p7s").string() + ": bad S/MIME signature") != std::string::npos);
  Process sim(bin("hexnav-sim"), {scenario("terrain-20"), "--domain", "123", "--security", other.string(), "--out", (s.dir / "m").string()},
              s.dir / "sim.log", dds_env());
  REQUIRE(sim.wait_exit(60s) == std::optional<int>(2));
  CHECK(sim.log().find("wrong CA") != std::string::npos);
  // hexnav mission --secure DIR checks the roles it hands out before starting anything.
  Process mission(bin("hexnav"), {"mission", scenario("terrain-20"), "--domain", "123", "--secure", (s.dir / "other").string(), "--out",
                                  (s.dir / "m2").string()},
                  s.dir / "mission.log", dds_env());
  REQUIRE(mission.wait_exit(60s) == std::optional<int>(2));
  CHECK(mission.log().find((s.dir / "other" / "mission-planner").string() + ": missing") != std::string::npos);
}

namespace {

// The observer's directory with every topic added to its permissions, re-signed with the
// observer's own identity key (issue: "any role can grant itself every permission"); with
// `identity_as_ca` its permissions_ca.pem is the identity CA (the one-CA layout Cyclone 0.10.2
// takes any signer of, upstream issue #1546).
fs::path forge_observer(const fs::path& where, bool identity_as_ca) {
  const fs::path d = where;
  copy_role(credentials() / "observer", d);
  std::string xml = read_text(d / "permissions.xml");
  xml = replace_all(xml, "<subscribe><topics>", "<subscribe><topics><topic>*</topic>");
  xml = replace_all(xml, "</allow_rule>", "<publish><topics><topic>*</topic></topics></publish></allow_rule>");
  std::ofstream(d / "permissions.xml", std::ios::trunc) << xml;
  const auto sign = [&](const std::string& in, const std::string& out) {
    const std::string cmd = "openssl smime -sign -in '" + in + "' -text -out '" + out + "' -signer '" + (d / "identity.pem").string() +
                            "' -inkey '" + (d / "identity_key.pem").string() + "'";
    REQUIRE(std::system(cmd.c_str()) == 0);
  };
  sign((d / "permissions.xml").string(), (d / "permissions.p7s").string());
  if (identity_as_ca) {
    // The identity CA as permissions CA, and the governance re-signed with the identity too, so
    // that only the signer's purpose (clientAuth) can refuse them.
    fs::copy_file(d / "identity_ca.pem", d / "permissions_ca.pem", fs::copy_options::overwrite_existing);
    const std::string gov = read_text(credentials() / "governance.xml");
    std::ofstream(d / "governance.xml", std::ios::trunc) << gov;
    sign((d / "governance.xml").string(), (d / "governance.p7s").string());
  }
  return d;
}

// Cyclone's own check: a participant with `cred` (not checked by hexnav first). 0 when Cyclone
// refused to create it, 1 when it was created (the reason on stderr).
int cyclone_refuses(int domain, const dds::Credentials& cred) {
  try {
    dds::Participant p(domain, &cred);
    std::fprintf(stderr, "forged: Cyclone created the participant\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "forged: refused by Cyclone: %s\n", e.what());
    return 0;
  }
}

}  // namespace

TEST_CASE("forged permissions: the observer's document with every topic, re-signed with its own key, is refused by hexnav's check and by Cyclone",
          "[dds][security][forged]") {
  Services s(124);
  for (const bool identity_as_ca : {false, true}) {
    INFO("permissions_ca.pem is the " << (identity_as_ca ? "identity CA" : "permissions CA"));
    const fs::path forged = forge_observer(s.dir / (identity_as_ca ? "forged-ca" : "forged"), identity_as_ca);
    // hexnav's check (the services' start-up): bad signature, exit 2 naming the file.
    const hexnav::Result<dds::Credentials> c = dds::check_credentials(forged);
    INFO(hexnav::error_text(c));
    REQUIRE_FALSE(c.ok());
    CHECK(c.error().kind == hexnav::ErrorKind::security);
    // Without the identity CA as permissions CA: the permissions do not chain; with it: the
    // governance (checked first), signed the same way, is refused for its signer's purpose.
    const std::string file = identity_as_ca ? "governance.p7s" : "permissions.p7s";
    CHECK_THAT(c.error().to_string(), Catch::StartsWith((forged / file).string() + ": bad S/MIME signature"));
    CHECK_THAT(c.error().to_string(), Catch::Contains(identity_as_ca ? "unsuitable certificate purpose" : "unable to get local issuer certificate"));
    // Cyclone's own check of the same files, in a child (a refused participant may leave
    // Cyclone's security plugins in a state this process should not share).
    dds::Credentials raw = role("observer");
    raw.dir = forged;
    raw.permissions = forged / "permissions.p7s";
    raw.permissions_ca = forged / "permissions_ca.pem";
    const fs::path stop = s.dir / (identity_as_ca ? "stop-ca" : "stop");
    Party cyclone(stop, [&] { return cyclone_refuses(s.domain, raw); });
    CHECK(cyclone.finish() == 0);
  }
}

TEST_CASE("a secured two-vehicle fleet (hexnav mission, secured by default) flies hexnav fly's fleet byte for byte", "[dds][security][fleet]") {
  Services s(125);
  const std::string scen = scenario("fleet-corridor-2");
  // Not --plain, not HEXNAV_PLAIN: secured by default, throw-away credentials for both vehicles.
  std::map<std::string, std::string> env = dds_env();
  env.erase("HEXNAV_PLAIN");
  Process mission(bin("hexnav"), {"mission", scen, "--seed", "1", "--out", (s.dir / "mission").string(), "--domain", "125", "--keep-logs"},
                  s.dir / "mission.log", env);
  const auto st = mission.wait_exit(300s);
  INFO(fleet_logs(s, s.dir / "mission" / "logs", 2));
  REQUIRE(st.has_value());
  CHECK(*st == 0);
  CHECK(read_text(s.dir / "mission.log").find("secured with throw-away credentials") != std::string::npos);
  for (int id : {1, 2}) {
    const std::string log = read_text(s.dir / "mission" / "logs" / ("executive-" + std::to_string(id) + ".log"));
    CHECK(log.find("secured: DDS Security as O=hexnav,CN=executive-" + std::to_string(id)) != std::string::npos);
  }
  check_same_fleet(s.dir / "mission", fly_fleet(s, scen));
}

TEST_CASE("hexnav command, secured as the ground station, takes vehicle 2's answer from executive-2 only: executive-1's forged "
          "acceptance keyed vehicle 2 is not an answer",
          "[dds][security][separation]") {
  Services s(128);
  const std::uint64_t seq = 4242;
  const dds::Credentials exec1_cred = role("executive-1");
  const fs::path forger_stop = s.dir / "forger.stop";
  Party forger(forger_stop, [&] { return run_status_forger(s.domain, exec1_cred, seq, forger_stop); });
  std::map<std::string, std::string> env = dds_env();
  env.erase("HEXNAV_PLAIN");
  // vehicle 2's executive, secured, flying no mission: it rejects the command ("no mission")
  Process exec(bin("hexnav-executive"), {"--domain", "128", "--vehicle-id", "2", "--security", (credentials() / "executive-2").string()},
               s.dir / "executive-2.log", env);
  Process command(bin("hexnav"), {"command", "hold", "--vehicle", "2", "--seq", std::to_string(seq), "--domain", "128", "--timeout", "60",
                                  "--security", (credentials() / "ground-station").string()},
                  s.dir / "command.log", env);
  const auto st = command.wait_exit(120s);
  const std::string out = read_text(s.dir / "command.log");
  INFO(out << read_text(s.dir / "executive-2.log"));
  REQUIRE(st.has_value());
  CHECK(*st == 1);  // rejected by executive-2, not "accepted" as the forgery says
  CHECK(out.find("vehicle 2: hold (seq 4242) rejected") != std::string::npos);
  CHECK(out.find("accepted") == std::string::npos);
  CHECK(forger.finish() == 0);
}

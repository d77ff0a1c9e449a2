#pragma once

// The executive service's test fixtures over Peer: secured runs' credentials, a running lockstep
// service with its mission (Flying), and a lockstep simulator stepping it (LockstepSim).

#include "peer.hpp"

namespace hexnav::executive::test {

#ifdef HEXNAV_SOURCE_DIR
// Secured runs (docs/security.md): credentials of a throw-away CA, made once by the repository's
// make-credentials.sh. Cyclone 0.10 takes the access control of a process's first secured
// participant on a domain for every later one (a second identity in the same process is held to
// the first one's permissions), so the service and the peer share one identity here: executive-1
// with a test-only permissions document granting every topic in the default partition and in
// every partition, signed by the permissions CA. The service's own checks (the writers'
// partitions of every state and threat, its writers in v1) run as in a secured flight.
struct TestCredentials {
  std::filesystem::path dir;
  hexnav::dds::Credentials executive;
};
inline const TestCredentials& test_credentials() {
  static const TestCredentials c = [] {
    TestCredentials t;
    t.dir = std::filesystem::temp_directory_path() / ("hexnav-alloc-cred-" + std::to_string(::getpid()));
    const std::string log = " >>'" + t.dir.string() + ".log' 2>&1";
    const std::string cmd = std::string("bash '") + HEXNAV_SOURCE_DIR + "/deploy/security/make-credentials.sh' --quiet --out '" +
                            t.dir.string() + "' --days 1 --roles 'executive-1'" + log;
    REQUIRE(std::system(cmd.c_str()) == 0);
    const std::filesystem::path role = t.dir / "executive-1";
    std::string xml;
    {
      std::ifstream in(role / "permissions.xml");
      for (std::string line; std::getline(in, line);) xml += line + "\n";
    }
    const auto from = xml.find("</domains>");
    const auto to = xml.find("</allow_rule>");
    REQUIRE(from != std::string::npos);
    REQUIRE(to != std::string::npos);
    const char* rules =
        "</domains>\n"
        "        <publish><topics><topic>*</topic></topics></publish>\n"
        "        <publish><topics><topic>*</topic></topics><partitions><partition>*</partition></partitions></publish>\n"
        "        <subscribe><topics><topic>*</topic></topics></subscribe>\n"
        "        <subscribe><topics><topic>*</topic></topics><partitions><partition>*</partition></partitions></subscribe>\n      ";
    xml = xml.substr(0, from) + rules + xml.substr(to);
    std::ofstream(role / "permissions.xml") << xml;
    const std::string pca = (t.dir / "permissions-ca").string();
    const std::string sign = "openssl smime -sign -in '" + (role / "permissions.xml").string() + "' -text -out '" +
                             (role / "permissions.p7s").string() + "' -signer '" + pca + "/permissions_ca.pem' -inkey '" + pca +
                             "/permissions_ca_key.pem'" + log;
    REQUIRE(std::system(sign.c_str()) == 0);
    const hexnav::Result<hexnav::dds::Credentials> ck = hexnav::dds::check_credentials(role);
    INFO(hexnav::error_text(ck));
    REQUIRE(ck.ok());
    t.executive = *ck;
    return t;
  }();
  static const struct Remove {
    std::filesystem::path dir;
    ~Remove() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
      std::filesystem::remove(dir.string() + ".log", ec);
    }
  } remove{c.dir};
  return c;
}

#endif  // HEXNAV_SOURCE_DIR

// What the service gives every mission: pop-up room for a full ReplanRequest.
inline ExecutiveConfig mission_config() {
  ExecutiveConfig c;
  c.popup_capacity = adapter::kMaxThreats;
  return c;
}

// A running lockstep service with the open-12 mission (id 1) and its plan 1, ready.
struct Flying {
  explicit Flying(dds_domainid_t id, LoopKind loop = LoopKind::lockstep)
      : domain(id, dds::loopback_config_xml()), service(test_options(id, loop)), peer(id) {
    service.start();
    peer.wait_for_executive();
    peer.send_mission(1, world.scenario);
    peer.send_path(1, 1, world.path);
    const auto ready = peer.wait_status([](const hexnav_msg_ExecutiveStatus& s) { return s.mission_id == 1 && s.plan_id == 1; });
    REQUIRE(ready);
  }
  hexnav_msg_ExecutiveStatus status_when(const std::function<bool(const hexnav_msg_ExecutiveStatus&)>& pred) {
    const auto s = peer.wait_status(pred, std::chrono::milliseconds(5000));
    if (!s && peer.last_status()) {
      INFO("last status: mode " << peer.last_status()->mode << " reason " << peer.last_status()->reason << " last_error '"
                                << peer.last_status()->last_error << "'");
      REQUIRE(s);
    }
    REQUIRE(s);
    return *s;
  }
  OpenWorld world;
  dds::Domain domain;
  ExecutiveService service;
  Peer peer;
};

// The simulator's side of lockstep: the vehicle model, one state and one clock per tick, the
// command applied for one period.
struct LockstepSim {
  Peer& peer;
  std::uint64_t mission_id;
  VehicleModel vehicle;
  std::uint64_t tick = 0;
  std::uint64_t seq = 0;

  LockstepSim(Peer& p, std::uint64_t mission, const VehicleLimits& limits, const VehicleState& init)
      : peer(p), mission_id(mission), vehicle(limits, init) {}

  // One tick: state (unless withheld), clock, the command; the vehicle flies it for a period.
  // Returns the command and the state it was given (the state before the move).
  hexnav_msg_VelocityCommand step(bool withhold_state = false) {
    const std::int64_t stamp = static_cast<std::int64_t>(tick) * kPeriodNs;
    std::uint64_t announced = 0;
    if (!withhold_state) {
      peer.send_state(++seq, stamp, vehicle.state());
      announced = seq;
    }
    peer.send_clock(tick, mission_id, announced);
    const auto cmd = peer.wait_command(tick);
    REQUIRE(cmd.has_value());
    vehicle.step({cmd->v_mps, cmd->omega_radps}, 0.1);
    ++tick;
    return *cmd;
  }
};

}  // namespace hexnav::executive::test

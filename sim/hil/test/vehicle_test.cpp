// The vehicle role (vehicle.hpp) against a peer playing the executive, on DDS domains 140..142:
// the commands it keeps (lockstep: the awaited tick's; real time: the newest), those it ignores,
// the states it writes and withholds, and flying through the VehicleModel.
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>

#include "hexnav/executive/wire/modes.hpp"
#include "hexnav/hil/vehicle.hpp"
#include "unit_support.hpp"

using namespace hexnav;
using namespace hexnav::dds;
using namespace hexnav::hil;
using hexnav::hil::test::eventually;
using hexnav::hil::test::Sides;

namespace {

hexnav_msg_VelocityCommand wire_command(std::uint32_t vehicle, std::uint64_t seq, std::uint64_t tick, double v) {
  hexnav_msg_VelocityCommand m{};
  m.vehicle_id = vehicle;
  m.seq = seq;
  m.tick = tick;
  m.state_seq = seq;
  m.v_mps = v;
  m.omega_radps = 0.01;
  m.mode = executive::adapter::to_msg(executive::Mode::following);
  m.reason = executive::adapter::to_msg(executive::Reason::none);
  m.subpath = 2;
  m.plan_id = 1;
  m.replan_request_id = 3;
  m.fallback = true;
  m.cycle_us = 12.5f;
  return m;
}

// Puts a wire value no enumerator has into an enum field, as a peer's bad sample carries it.
template <class E>
void set_raw(E& field, std::int32_t raw) {
  static_assert(sizeof(E) == sizeof raw);
  std::memcpy(&field, &raw, sizeof raw);
}

SimOptions options(ClockMode mode) {
  SimOptions o;
  o.mode = mode;
  o.vehicle_id = 1;
  return o;
}

}  // namespace

TEST_CASE("command_of carries every field of a VelocityCommand and refuses an unknown mode or reason", "[hil][vehicle]") {
  hexnav_msg_VelocityCommand m = wire_command(1, 9, 4, 33.0);
  const std::optional<Command> c = command_of(m);
  REQUIRE(c);
  CHECK(c->seq == 9);
  CHECK(c->tick == 4);
  CHECK(c->state_seq == 9);
  CHECK(c->rates.v_mps == 33.0);
  CHECK(c->rates.omega_radps == 0.01);
  CHECK(c->mode == executive::Mode::following);
  CHECK(c->reason == executive::Reason::none);
  CHECK(c->subpath == 2);
  CHECK(c->plan_id == 1);
  CHECK(c->replan_request_id == 3);
  CHECK(c->fallback);
  CHECK(c->cycle_us == 12.5);
  set_raw(m.mode, 99);
  CHECK_FALSE(command_of(m));
  m = wire_command(1, 9, 4, 33.0);
  set_raw(m.reason, 99);
  CHECK_FALSE(command_of(m));
}

TEST_CASE("lockstep vehicle: keeps the awaited tick's first command, counts a late one, a repeat and a bad mode, drops other vehicles'", "[hil][vehicle][dds]") {
  Sides sides(140);
  const SimOptions o = options(ClockMode::lockstep);
  Vehicle vehicle(sides.sim, o, VehicleLimits{});
  WaitSet ws(sides.sim.participant);
  vehicle.attach(ws);
  Writer<hexnav_msg_VelocityCommand> commands(sides.peer.participant, sides.peer.command, profile::velocity_command(DDS_MSECS(1)));
  Reader<hexnav_msg_VehicleState> states(sides.peer.participant, sides.peer.state, profile::vehicle_state());
  REQUIRE(eventually(ws, [&] { return vehicle.connected(); }));
  CHECK(commands.matched() == 1);

  vehicle.expect_tick(3);
  hexnav_msg_VelocityCommand bad = wire_command(1, 3, 3, 5.0);
  set_raw(bad.mode, 99);
  // The topic keeps the last sample per vehicle: each is waited for before the next goes.
  unsigned long long written = 0;
  const auto send = [&](const hexnav_msg_VelocityCommand& m) {
    REQUIRE(commands.write(m) == 0);
    ++written;
    REQUIRE(eventually(ws, [&] {
      vehicle.take();
      return vehicle.commands_taken() == written;
    }));
  };
  send(wire_command(2, 2, 3, 2.0));  // another vehicle: dropped, not counted
  CHECK_FALSE(vehicle.tick_command());
  CHECK(vehicle.ignored_commands() == 0);
  send(wire_command(1, 1, 2, 1.0));  // late: tick 2
  CHECK_FALSE(vehicle.tick_command());
  CHECK(vehicle.ignored_commands() == 1);
  send(bad);
  CHECK_FALSE(vehicle.tick_command());
  CHECK(vehicle.ignored_commands() == 2);
  send(wire_command(1, 4, 3, 4.0));
  REQUIRE(vehicle.tick_command());
  CHECK(vehicle.tick_command()->seq == 4);
  CHECK(vehicle.tick_command()->rates.v_mps == 4.0);
  CHECK(vehicle.ignored_commands() == 2);
  CHECK_FALSE(vehicle.newest_command());
  // The same answer again (the executive answering a tick sent again): the first one stands.
  send(wire_command(1, 4, 3, 4.0));
  CHECK(vehicle.tick_command()->seq == 4);
  CHECK(vehicle.duplicate_commands() == 1);
  CHECK(vehicle.ignored_commands() == 2);
  // Awaiting the next tick forgets the last one's command.
  vehicle.expect_tick(4);
  CHECK_FALSE(vehicle.tick_command());
  // The last tick's answer sent again while tick 4 is awaited: a duplicate, never tick 4's.
  send(wire_command(1, 4, 3, 4.0));
  CHECK_FALSE(vehicle.tick_command());
  CHECK(vehicle.duplicate_commands() == 2);
  CHECK(vehicle.ignored_commands() == 2);
  // Awaiting none: a command then is dropped, not counted.
  vehicle.expect_tick(-1);
  send(wire_command(1, 5, 4, 5.0));
  CHECK_FALSE(vehicle.tick_command());
  CHECK(vehicle.ignored_commands() == 2);
}

TEST_CASE("real-time vehicle: keeps the newest command", "[hil][vehicle][dds]") {
  Sides sides(141);
  const SimOptions o = options(ClockMode::realtime);
  Vehicle vehicle(sides.sim, o, VehicleLimits{});
  WaitSet ws(sides.sim.participant);
  vehicle.attach(ws);
  Writer<hexnav_msg_VelocityCommand> commands(sides.peer.participant, sides.peer.command, profile::velocity_command(DDS_MSECS(1)));
  Reader<hexnav_msg_VehicleState> states(sides.peer.participant, sides.peer.state, profile::vehicle_state());
  REQUIRE(eventually(ws, [&] { return vehicle.connected(); }));
  for (std::uint64_t seq = 1; seq <= 3; ++seq) REQUIRE(commands.write(wire_command(1, seq, seq, static_cast<double>(seq))) == 0);
  REQUIRE(eventually(ws, [&] {
    vehicle.take();
    return vehicle.newest_command() && vehicle.newest_command()->seq == 3;
  }));
  CHECK(vehicle.newest_command()->rates.v_mps == 3.0);
  CHECK_FALSE(vehicle.tick_command());
  CHECK(vehicle.ignored_commands() == 0);
}

TEST_CASE("vehicle: writes its state seq 1, 2, ... at the mission time, none inside the withhold window, and flies the model", "[hil][vehicle][dds]") {
  Sides sides(142);
  SimOptions o = options(ClockMode::lockstep);
  o.withhold_from_s = 0.2;
  o.withhold_to_s = 0.3;
  const VehicleLimits limits{};
  Vehicle vehicle(sides.sim, o, limits);
  Writer<hexnav_msg_VelocityCommand> commands(sides.peer.participant, sides.peer.command, profile::velocity_command(DDS_MSECS(1)));
  Reader<hexnav_msg_VehicleState> states(sides.peer.participant, sides.peer.state, profile::vehicle_state());
  WaitSet peer_ws(sides.peer.participant);
  peer_ws.attach(states.data_condition(), 1);
  WaitSet ws(sides.sim.participant);
  vehicle.attach(ws);
  REQUIRE(eventually(ws, [&] { return vehicle.connected(); }));

  VehicleState init;
  init.position_m = {100.0, 200.0};
  init.heading_rad = 0.5;
  vehicle.take_off(init);
  std::vector<hexnav_msg_VehicleState> got;
  const auto take_states = [&] {
    states.take_each([&](const hexnav_msg_VehicleState& s, const dds_sample_info_t& info) {
      if (info.valid_data) got.push_back(s);
    });
  };
  CHECK(vehicle.publish_state(0.0) == 1);
  REQUIRE(eventually(peer_ws, [&] {
    take_states();
    return got.size() == 1;
  }));
  CHECK(vehicle.publish_state(0.25) == 0);  // withheld
  // The model flies the rates: the same as a VehicleModel given them, clamps counted.
  VehicleModel reference(limits, init);
  const VelocityCommand fast{1e6, 0.0};
  vehicle.fly(fast, 0.1);
  reference.step(fast, 0.1);
  CHECK(vehicle.state().position_m.x == reference.state().position_m.x);
  CHECK(vehicle.state().v_mps == reference.state().v_mps);
  CHECK(vehicle.clamped_commands() == 1);
  CHECK(vehicle.publish_state(0.3) == 2);
  REQUIRE(eventually(peer_ws, [&] {
    take_states();
    return got.size() == 2;
  }));
  CHECK(vehicle.withheld_states() == 1);
  CHECK(got[0].seq == 1);
  CHECK(got[0].stamp_ns == 0);
  CHECK(got[0].vehicle_id == 1);
  CHECK(got[0].x_m == 100.0);
  CHECK(got[0].y_m == 200.0);
  CHECK(got[0].heading_rad == 0.5);
  CHECK(got[1].seq == 2);
  CHECK(got[1].stamp_ns == 300'000'000);
  CHECK(got[1].x_m == reference.state().position_m.x);
  CHECK(got[1].v_mps == reference.state().v_mps);
}

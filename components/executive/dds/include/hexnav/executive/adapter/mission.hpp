#pragma once

// A mission as the service flies it, and the channel it travels by: the supervisor builds a
// Mission off the loop (parsing, map, Executive: all allocating) and posts it; the loop's input
// stage takes it at a tick boundary and gives the one it replaces back to be freed by the
// supervisor (docs/executive.md#hand-offs-between-threads).

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hexnav/executive/adapter/conversions.hpp"
#include "hexnav/executive/adapter/lockfree.hpp"
#include "hexnav/executive/executive.hpp"

namespace hexnav::executive::adapter {

struct Mission {
  std::uint64_t mission_id = 0;
  std::string name;
  ExecutiveConfig config;
  StateLimits limits;
  std::unique_ptr<Executive> exec;
  std::vector<Vec2> key_nodes;  // set_path's buffer, max_key_nodes long
  std::int64_t period_ns = 0;
};

// Why a mission was rejected, for the loop's last_error.
struct ErrorNote {
  ErrorText text;
};

// Supervisor (producer) -> loop (consumer).
struct MissionChannel {
  Mailbox<Mission> missions;
  Mailbox<ErrorNote> rejections;
  std::atomic<std::uint64_t> rejected{0};  // missions rejected over the run
};

}  // namespace hexnav::executive::adapter

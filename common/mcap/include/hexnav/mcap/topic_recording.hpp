#pragma once

// A recording of hexnav topics (docs/recording.md): an MCAP file with one `omgidl` schema (the
// type's IDL text, hexnav_idl_schemas) and one `cdr` channel per topic, made when the topic's
// first message comes, and its messages as raw CDR (the 4-byte encapsulation header, XCDR1, then
// the payload: what Cyclone sends). Used by `hexnav mission --record` and `hexnav-bridge
// --record` (samples off DDS) and `hexnav fly --record` (samples serialised in-process).
//
// Time: log_time is mission (simulated) time in ns, so a replay runs at the flight's own pace
// whether it was flown in lockstep, in real time or offline; publish_time is the writer's
// wall-clock source time when DDS gave one (else log_time).
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string_view>

#include "hexnav/common/result.hpp"
#include "hexnav/mcap/writer.hpp"

namespace hexnav::mcap {

class TopicRecording {
 public:
  static Result<TopicRecording> open(const std::filesystem::path& path, WriterOptions options = {});

  // One message of a hexnav topic. false (and nothing written) for a topic that is not one of
  // hexnav's (idl_schema()), or a CDR shorter than its header.
  bool write(std::string_view topic, std::uint64_t log_time_ns, std::uint64_t publish_time_ns, std::string_view cdr);
  Result<bool> close() { return writer_.close(); }
  const Writer& writer() const { return writer_; }

 private:
  explicit TopicRecording(Writer w) : writer_(std::move(w)) {}
  Writer writer_;
  std::array<std::optional<std::uint16_t>, 16> channel_{};  // per idl_schemas() index
};

}  // namespace hexnav::mcap

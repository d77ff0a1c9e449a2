#pragma once

// Vehicle states numbered at or below the last accepted one are stale or duplicates and are
// rejected, unless the stream restarted its numbering (a rebooted autopilot), which would
// otherwise be rejected for ever: kSamples such states in a row, each numbered above the one
// before, are a new stream, and the last of them is accepted (docs/executive.md). Plain values;
// the input stage runs it on the loop thread.

#include <cstdint>

namespace hexnav::executive::adapter {

class SeqRestartDetector {
 public:
  static constexpr int kSamples = 10;

  // A valid state whose seq is not above the last accepted one. True when it completes a
  // restart: the caller accepts it as the first of the new stream (and calls accepted()).
  bool stale(std::uint64_t seq) noexcept {
    run_ = (run_ > 0 && seq > last_) ? run_ + 1 : 1;
    last_ = seq;
    return run_ >= kSamples;
  }
  // A state was accepted: a run of stale ones is broken.
  void accepted() noexcept { run_ = 0; }
  // Stale states in the current run.
  int run() const noexcept { return run_; }

 private:
  int run_ = 0;
  std::uint64_t last_ = 0;
};

}  // namespace hexnav::executive::adapter

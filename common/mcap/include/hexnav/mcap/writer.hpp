#pragma once

// An MCAP writer (docs/recording.md): the container Foxglove and the MCAP libraries read.
// Records are written as the format's specification lays them out:
//
//   magic, Header,
//   data section: Schema and Channel records as they are added, then Chunk records (compression
//     "", each holding the Schema, Channel and Message records written since the last one) each
//     followed by its MessageIndex records (one per channel in the chunk), DataEnd (CRC-32 of
//     every byte before it);
//   summary section: every Schema, every Channel, Statistics, one ChunkIndex per chunk;
//   summary offset section: one SummaryOffset per group of the summary;
//   Footer (CRC-32 of the summary and summary offset sections and the footer's own offsets), magic.
//
// Messages go to disk a chunk at a time (chunk_bytes, default 1 MiB), so an hour's recording
// never lives in memory. Not thread-safe: one thread writes (callers serialise). Once a write
// fails every later call does nothing and close() reports the first error.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "hexnav/common/result.hpp"

namespace hexnav::mcap {

struct WriterOptions {
  std::string profile;              // Header.profile: "" (no well-known profile)
  std::string library = "hexnav";   // Header.library
  std::size_t chunk_bytes = 1 << 20;  // a chunk is closed when its records reach this size
};

struct ChunkInfo {
  std::uint64_t start_time = 0, end_time = 0;  // of its messages, ns
  std::uint64_t offset = 0, length = 0;        // of the Chunk record in the file
  std::uint64_t message_index_length = 0;      // bytes of its MessageIndex records
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;  // channel -> file offset
  std::uint64_t records_size = 0;              // uncompressed (= stored) size of its records
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint64_t message_start_time = 0, message_end_time = 0;  // ns; 0, 0 without messages
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
  std::uint32_t chunk_count = 0;
};

class Writer {
 public:
  // Creates (truncates) `path`; an Error naming it when it cannot.
  static Result<Writer> open(const std::filesystem::path& path, WriterOptions options = {});
  Writer(Writer&& o) noexcept;
  Writer& operator=(Writer&&) = delete;
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  ~Writer();  // closes (errors are lost: call close() to see them)

  // A schema (name, encoding such as "omgidl" or "jsonschema", data); returns its id (1, 2, ...).
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  // A channel on `schema_id` (0: schemaless); returns its id (0, 1, ...).
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  // One message of `channel_id` (an id add_channel returned), times in ns.
  void write_message(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                     std::string_view data);
  // Writes the last chunk, the summary and the footer, and closes the file. The first error of
  // any write, or ok. Calling it again does nothing.
  Result<bool> close();

  const Statistics& statistics() const { return stats_; }
  const std::vector<ChunkInfo>& chunks() const { return chunks_; }
  std::uint64_t bytes_written() const { return offset_; }
  bool failed() const { return !error_.empty(); }

 private:
  struct SchemaRec {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct ChannelRec {
    std::uint16_t id, schema_id;
    std::string topic, encoding;
    std::map<std::string, std::string> metadata;
  };
  Writer(std::FILE* f, std::filesystem::path path, WriterOptions options);
  void put(const std::string& bytes);  // to the file, counting offset_ and the data CRC
  void flush_chunk();

  std::FILE* file_ = nullptr;
  std::filesystem::path path_;
  WriterOptions options_;
  std::string error_;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;
  std::vector<SchemaRec> schemas_;
  std::vector<ChannelRec> channels_;
  std::string chunk_;  // the open chunk's records
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  bool chunk_has_messages_ = false;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;  // channel -> (time, offset)
  std::vector<std::uint32_t> sequence_;  // per channel
  std::vector<ChunkInfo> chunks_;
  Statistics stats_;
};

}  // namespace hexnav::mcap

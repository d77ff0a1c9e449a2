#include "hexnav/mcap/writer.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <utility>

#include "hexnav/mcap/crc32.hpp"

namespace hexnav::mcap {

namespace {

// The format's primitives: little-endian integers, strings and byte arrays with a uint32
// length, maps with a uint32 byte length, records as opcode, uint64 content length, content.
constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

template <class U>
void le(std::string& out, U v) {
  for (std::size_t i = 0; i < sizeof(U); ++i) out.push_back(static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xFFU));
}
void str(std::string& out, std::string_view s) {
  le<std::uint32_t>(out, static_cast<std::uint32_t>(s.size()));
  out.append(s);
}
void record(std::string& out, Op op, const std::string& content) {
  out.push_back(static_cast<char>(op));
  le<std::uint64_t>(out, content.size());
  out.append(content);
}

std::string schema_content(std::uint16_t id, std::string_view name, std::string_view encoding, std::string_view data) {
  std::string c;
  le<std::uint16_t>(c, id);
  str(c, name);
  str(c, encoding);
  str(c, data);  // bytes: uint32 length + data
  return c;
}

std::string channel_content(std::uint16_t id, std::uint16_t schema_id, std::string_view topic, std::string_view encoding,
                            const std::map<std::string, std::string>& metadata) {
  std::string c;
  le<std::uint16_t>(c, id);
  le<std::uint16_t>(c, schema_id);
  str(c, topic);
  str(c, encoding);
  std::string m;
  for (const auto& [k, v] : metadata) {
    str(m, k);
    str(m, v);
  }
  str(c, m);
  return c;
}

}  // namespace

Result<Writer> Writer::open(const std::filesystem::path& path, WriterOptions options) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return Error{path.string(), std::string("cannot create the MCAP file: ") + std::strerror(errno)};
  Writer w(f, path, std::move(options));
  std::string head(kMagic, sizeof kMagic);
  std::string h;
  str(h, w.options_.profile);
  str(h, w.options_.library);
  record(head, kHeader, h);
  w.put(head);
  if (w.failed()) return Error{path.string(), w.error_};
  return w;
}

Writer::Writer(std::FILE* f, std::filesystem::path path, WriterOptions options)
    : file_(f), path_(std::move(path)), options_(std::move(options)) {}

Writer::Writer(Writer&& o) noexcept
    : file_(std::exchange(o.file_, nullptr)),
      path_(std::move(o.path_)),
      options_(std::move(o.options_)),
      error_(std::move(o.error_)),
      offset_(o.offset_),
      data_crc_(o.data_crc_),
      schemas_(std::move(o.schemas_)),
      channels_(std::move(o.channels_)),
      chunk_(std::move(o.chunk_)),
      chunk_start_(o.chunk_start_),
      chunk_end_(o.chunk_end_),
      chunk_has_messages_(o.chunk_has_messages_),
      chunk_index_(std::move(o.chunk_index_)),
      sequence_(std::move(o.sequence_)),
      chunks_(std::move(o.chunks_)),
      stats_(std::move(o.stats_)) {}

Writer::~Writer() { (void)close(); }

void Writer::put(const std::string& bytes) {
  if (file_ == nullptr || failed()) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    error_ = std::string("write failed: ") + std::strerror(errno);
    return;
  }
  data_crc_ = crc32_update(data_crc_, bytes.data(), bytes.size());
  offset_ += bytes.size();
}

std::uint16_t Writer::add_schema(std::string_view name, std::string_view encoding, std::string_view data) {
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  schemas_.push_back({id, std::string(name), std::string(encoding), std::string(data)});
  record(chunk_, kSchema, schema_content(id, name, encoding, data));
  return id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
  const auto id = static_cast<std::uint16_t>(channels_.size());
  channels_.push_back({id, schema_id, std::string(topic), std::string(message_encoding), metadata});
  sequence_.push_back(0);
  stats_.channel_message_counts[id] = 0;
  record(chunk_, kChannel, channel_content(id, schema_id, topic, message_encoding, metadata));
  return id;
}

void Writer::write_message(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                           std::string_view data) {
  if (file_ == nullptr || failed() || channel_id >= channels_.size()) return;
  const std::uint64_t at = chunk_.size();
  chunk_.push_back(static_cast<char>(kMessage));
  le<std::uint64_t>(chunk_, 2 + 4 + 8 + 8 + data.size());
  le<std::uint16_t>(chunk_, channel_id);
  le<std::uint32_t>(chunk_, ++sequence_[channel_id]);
  le<std::uint64_t>(chunk_, log_time_ns);
  le<std::uint64_t>(chunk_, publish_time_ns);
  chunk_.append(data);
  chunk_index_[channel_id].emplace_back(log_time_ns, at);
  if (!chunk_has_messages_) {
    chunk_start_ = chunk_end_ = log_time_ns;
    chunk_has_messages_ = true;
  }
  chunk_start_ = std::min(chunk_start_, log_time_ns);
  chunk_end_ = std::max(chunk_end_, log_time_ns);
  if (stats_.message_count == 0) stats_.message_start_time = stats_.message_end_time = log_time_ns;
  stats_.message_start_time = std::min(stats_.message_start_time, log_time_ns);
  stats_.message_end_time = std::max(stats_.message_end_time, log_time_ns);
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];
  if (chunk_.size() >= options_.chunk_bytes) flush_chunk();
}

void Writer::flush_chunk() {
  if (chunk_.empty()) return;
  ChunkInfo info;
  info.start_time = chunk_has_messages_ ? chunk_start_ : 0;
  info.end_time = chunk_has_messages_ ? chunk_end_ : 0;
  info.offset = offset_;
  info.records_size = chunk_.size();
  std::string c;
  le<std::uint64_t>(c, info.start_time);
  le<std::uint64_t>(c, info.end_time);
  le<std::uint64_t>(c, chunk_.size());                         // uncompressed_size
  le<std::uint32_t>(c, crc32(chunk_.data(), chunk_.size()));   // uncompressed_crc
  str(c, "");                                                  // compression: none
  le<std::uint64_t>(c, chunk_.size());                         // records, uint64 length
  c.append(chunk_);
  std::string rec;
  record(rec, kChunk, c);
  info.length = rec.size();
  put(rec);
  // One MessageIndex per channel with messages in the chunk, entries sorted by log time.
  std::string indexes;
  for (auto& [channel, entries] : chunk_index_) {
    std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::string m;
    le<std::uint16_t>(m, channel);
    le<std::uint32_t>(m, static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      le<std::uint64_t>(m, t);
      le<std::uint64_t>(m, off);
    }
    info.message_index_offsets[channel] = offset_ + indexes.size();
    record(indexes, kMessageIndex, m);
  }
  info.message_index_length = indexes.size();
  put(indexes);
  chunks_.push_back(std::move(info));
  ++stats_.chunk_count;
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
}

Result<bool> Writer::close() {
  if (file_ == nullptr) return error_.empty() ? Result<bool>(true) : Result<bool>(Error{path_.string(), error_});
  flush_chunk();
  {
    std::string end;
    std::string c;
    le<std::uint32_t>(c, data_crc_);
    record(end, kDataEnd, c);
    put(end);
  }
  // The summary: groups of one opcode each, their offsets after them.
  const std::uint64_t summary_start = offset_;
  std::string summary;
  struct Group {
    Op op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  const auto group = [&](Op op, const auto& emit) {
    const std::uint64_t start = summary_start + summary.size();
    emit();
    if (summary_start + summary.size() > start) groups.push_back({op, start, summary_start + summary.size() - start});
  };
  group(kSchema, [&] {
    for (const auto& s : schemas_) record(summary, kSchema, schema_content(s.id, s.name, s.encoding, s.data));
  });
  group(kChannel, [&] {
    for (const auto& ch : channels_) record(summary, kChannel, channel_content(ch.id, ch.schema_id, ch.topic, ch.encoding, ch.metadata));
  });
  group(kStatistics, [&] {
    std::string c;
    le<std::uint64_t>(c, stats_.message_count);
    le<std::uint16_t>(c, static_cast<std::uint16_t>(schemas_.size()));
    le<std::uint32_t>(c, static_cast<std::uint32_t>(channels_.size()));
    le<std::uint32_t>(c, 0);  // attachments
    le<std::uint32_t>(c, 0);  // metadata
    le<std::uint32_t>(c, stats_.chunk_count);
    le<std::uint64_t>(c, stats_.message_start_time);
    le<std::uint64_t>(c, stats_.message_end_time);
    std::string m;
    for (const auto& [ch, n] : stats_.channel_message_counts) {
      le<std::uint16_t>(m, ch);
      le<std::uint64_t>(m, n);
    }
    str(c, m);
    record(summary, kStatistics, c);
  });
  group(kChunkIndex, [&] {
    for (const ChunkInfo& ci : chunks_) {
      std::string c;
      le<std::uint64_t>(c, ci.start_time);
      le<std::uint64_t>(c, ci.end_time);
      le<std::uint64_t>(c, ci.offset);
      le<std::uint64_t>(c, ci.length);
      std::string m;
      for (const auto& [ch, off] : ci.message_index_offsets) {
        le<std::uint16_t>(m, ch);
        le<std::uint64_t>(m, off);
      }
      str(c, m);
      le<std::uint64_t>(c, ci.message_index_length);
      str(c, "");
      le<std::uint64_t>(c, ci.records_size);  // compressed_size
      le<std::uint64_t>(c, ci.records_size);  // uncompressed_size
      record(summary, kChunkIndex, c);
    }
  });
  const std::uint64_t summary_offset_start = summary_start + summary.size();
  std::string offsets;
  for (const Group& g : groups) {
    std::string c;
    c.push_back(static_cast<char>(g.op));
    le<std::uint64_t>(c, g.start);
    le<std::uint64_t>(c, g.length);
    record(offsets, kSummaryOffset, c);
  }
  // Footer: its CRC covers the summary, the offsets and the footer up to the CRC field.
  std::string footer;
  footer.push_back(static_cast<char>(kFooter));
  le<std::uint64_t>(footer, 8 + 8 + 4);
  le<std::uint64_t>(footer, summary_start);
  le<std::uint64_t>(footer, summary_offset_start);
  std::uint32_t crc = crc32_update(0, summary.data(), summary.size());
  crc = crc32_update(crc, offsets.data(), offsets.size());
  crc = crc32_update(crc, footer.data(), footer.size());
  le<std::uint32_t>(footer, crc);
  put(summary);
  put(offsets);
  put(footer);
  put(std::string(kMagic, sizeof kMagic));
  if (std::fclose(file_) != 0 && error_.empty()) error_ = std::string("close failed: ") + std::strerror(errno);
  file_ = nullptr;
  if (!error_.empty()) return Error{path_.string(), error_};
  return true;
}

}  // namespace hexnav::mcap

#include "hexnav/mcap/topic_recording.hpp"

#include <cassert>

#include "hexnav/msgs/idl_schemas.hpp"

namespace hexnav::mcap {

Result<TopicRecording> TopicRecording::open(const std::filesystem::path& path, WriterOptions options) {
  auto w = Writer::open(path, std::move(options));
  if (!w) return w.error();
  return TopicRecording(std::move(*w));
}

bool TopicRecording::write(std::string_view topic, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                           std::string_view cdr) {
  const auto all = msgs::idl_schemas();
  assert(all.size() <= channel_.size());
  std::size_t i = 0;
  while (i < all.size() && all[i].topic != topic) ++i;
  if (i == all.size() || cdr.size() < 4) return false;
  if (!channel_[i]) {
    const auto schema = writer_.add_schema(all[i].type_name, "omgidl", all[i].idl);
    channel_[i] = writer_.add_channel(schema, all[i].topic, "cdr");
  }
  writer_.write_message(*channel_[i], log_time_ns, publish_time_ns, cdr);
  return true;
}

}  // namespace hexnav::mcap

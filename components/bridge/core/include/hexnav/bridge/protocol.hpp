#pragma once

// The Foxglove WebSocket protocol, server side (subprotocol foxglove.websocket.v1;
// docs/bridge.md#protocol): the JSON text messages it sends (serverInfo, advertise, status), the
// client's it understands (subscribe, unsubscribe), and the binary frames (message data 0x01:
// subscription id, receive timestamp, payload; time 0x02). No I/O here.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hexnav::bridge {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";

struct ChannelInfo {
  std::uint32_t id = 0;
  std::string topic;
  std::string encoding;         // "json" or "cdr"
  std::string schema_name;      // "foxglove.SceneUpdate", "hexnav::msg::VehicleState"
  std::string schema;           // the schema's text (a JSON schema, or IDL)
  std::string schema_encoding;  // "jsonschema" or "omgidl"
};

std::string server_info_json(std::string_view name, std::string_view session_id);
std::string advertise_json(std::span<const ChannelInfo> channels);
// level 0 info, 1 warning, 2 error.
std::string status_json(int level, std::string_view message);
std::string message_frame(std::uint32_t subscription_id, std::uint64_t t_ns, std::string_view payload);
std::string time_frame(std::uint64_t t_ns);

struct ClientOp {
  enum class Kind { subscribe, unsubscribe, ignored, bad } kind = Kind::bad;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> subscribe;  // (subscription id, channel id)
  std::vector<std::uint32_t> unsubscribe;                          // subscription ids
  std::string op;     // the op's name (ignored ones: their name)
  std::string error;  // why it is bad
};
// A client's text message. Unknown ops are `ignored` (the capabilities the server does not
// advertise); malformed JSON or fields are `bad` with the reason.
ClientOp parse_client_op(std::string_view text);

}  // namespace hexnav::bridge

#include "hexnav/bridge/protocol.hpp"

#include <nlohmann/json.hpp>

namespace hexnav::bridge {

using nlohmann::json;

std::string server_info_json(std::string_view name, std::string_view session_id) {
  return json{{"op", "serverInfo"},
              {"name", name},
              {"capabilities", json::array({"time"})},
              {"supportedEncodings", json::array()},
              {"metadata", json::object()},
              {"sessionId", session_id}}
      .dump();
}

std::string advertise_json(std::span<const ChannelInfo> channels) {
  json list = json::array();
  for (const ChannelInfo& c : channels)
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  return json{{"op", "advertise"}, {"channels", std::move(list)}}.dump();
}

std::string status_json(int level, std::string_view message) {
  return json{{"op", "status"}, {"level", level}, {"message", message}}.dump();
}

namespace {
template <class U>
void le(std::string& out, U v) {
  for (std::size_t i = 0; i < sizeof(U); ++i) out.push_back(static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xFFU));
}
}  // namespace

std::string message_frame(std::uint32_t subscription_id, std::uint64_t t_ns, std::string_view payload) {
  std::string f;
  f.reserve(1 + 4 + 8 + payload.size());
  f.push_back('\x01');
  le<std::uint32_t>(f, subscription_id);
  le<std::uint64_t>(f, t_ns);
  f.append(payload);
  return f;
}

std::string time_frame(std::uint64_t t_ns) {
  std::string f;
  f.push_back('\x02');
  le<std::uint64_t>(f, t_ns);
  return f;
}

ClientOp parse_client_op(std::string_view text) {
  ClientOp r;
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    r.error = "not a JSON object";
    return r;
  }
  if (!j.contains("op") || !j["op"].is_string()) {
    r.error = "no \"op\" string";
    return r;
  }
  r.op = j["op"].get<std::string>();
  const auto uint32_of = [](const json& v, std::uint32_t& out) {
    if (!v.is_number_unsigned() || v.get<std::uint64_t>() > 0xFFFFFFFFULL) return false;
    out = static_cast<std::uint32_t>(v.get<std::uint64_t>());
    return true;
  };
  if (r.op == "subscribe") {
    if (!j.contains("subscriptions") || !j["subscriptions"].is_array()) {
      r.error = "subscribe: no \"subscriptions\" array";
      return r;
    }
    for (const json& s : j["subscriptions"]) {
      std::uint32_t id = 0, ch = 0;
      if (!s.is_object() || !s.contains("id") || !s.contains("channelId") || !uint32_of(s["id"], id) || !uint32_of(s["channelId"], ch)) {
        r.error = "subscribe: each subscription needs \"id\" and \"channelId\" (uint32)";
        return r;
      }
      r.subscribe.emplace_back(id, ch);
    }
    r.kind = ClientOp::Kind::subscribe;
    return r;
  }
  if (r.op == "unsubscribe") {
    if (!j.contains("subscriptionIds") || !j["subscriptionIds"].is_array()) {
      r.error = "unsubscribe: no \"subscriptionIds\" array";
      return r;
    }
    for (const json& s : j["subscriptionIds"]) {
      std::uint32_t id = 0;
      if (!uint32_of(s, id)) {
        r.error = "unsubscribe: subscription ids are uint32";
        return r;
      }
      r.unsubscribe.push_back(id);
    }
    r.kind = ClientOp::Kind::unsubscribe;
    return r;
  }
  r.kind = ClientOp::Kind::ignored;
  return r;
}

}  // namespace hexnav::bridge

#include "hexnav/bridge/protocol.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "hexnav/bridge/scene.hpp"

using namespace hexnav::bridge;

TEST_CASE("message frames are opcode 0x01, the subscription id and the timestamp little-endian, then the payload", "[bridge]") {
  const std::string f = message_frame(0x01020304U, 0x1122334455667788ULL, "abc");
  REQUIRE(f.size() == 1 + 4 + 8 + 3);
  CHECK(f[0] == '\x01');
  CHECK(f.substr(1, 4) == std::string("\x04\x03\x02\x01", 4));
  CHECK(f.substr(5, 8) == std::string("\x88\x77\x66\x55\x44\x33\x22\x11", 8));
  CHECK(f.substr(13) == "abc");
  const std::string t = time_frame(5);
  REQUIRE(t.size() == 9);
  CHECK(t[0] == '\x02');
  CHECK(t[1] == '\x05');
}

TEST_CASE("serverInfo advertises the time capability and advertise lists every channel with its schema", "[bridge]") {
  const auto info = nlohmann::json::parse(server_info_json("hexnav-bridge", "7"));
  CHECK(info["op"] == "serverInfo");
  CHECK(info["capabilities"] == nlohmann::json::array({"time"}));
  const std::vector<ChannelInfo> chans{{3, "/tf", "json", "foxglove.FrameTransform", "{}", "jsonschema"}};
  const auto adv = nlohmann::json::parse(advertise_json(chans));
  REQUIRE(adv["channels"].size() == 1);
  CHECK(adv["channels"][0]["id"] == 3);
  CHECK(adv["channels"][0]["schemaEncoding"] == "jsonschema");
}

TEST_CASE("client ops: subscribe and unsubscribe parsed, unknown ops ignored, bad ones named", "[bridge]") {
  const ClientOp s = parse_client_op(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":4},{"id":2,"channelId":5}]})");
  REQUIRE(s.kind == ClientOp::Kind::subscribe);
  CHECK(s.subscribe == std::vector<std::pair<std::uint32_t, std::uint32_t>>{{1, 4}, {2, 5}});
  const ClientOp u = parse_client_op(R"({"op":"unsubscribe","subscriptionIds":[2]})");
  REQUIRE(u.kind == ClientOp::Kind::unsubscribe);
  CHECK(u.unsubscribe == std::vector<std::uint32_t>{2});
  CHECK(parse_client_op(R"({"op":"advertise","channels":[]})").kind == ClientOp::Kind::ignored);
  const ClientOp bad = parse_client_op("{nope");
  CHECK(bad.kind == ClientOp::Kind::bad);
  CHECK(bad.error == "not a JSON object");
  const ClientOp neg = parse_client_op(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":4}]})");
  CHECK(neg.kind == ClientOp::Kind::bad);
  CHECK(neg.error.find("uint32") != std::string::npos);
}

TEST_CASE("a pop-up's scene entity and its deletion name the same id", "[bridge]") {
  const auto add = nlohmann::json::parse(popup_scene(1, 2, "p2", {100, 200}, 300, 1500000000));
  REQUIRE(add["entities"].size() == 1);
  CHECK(add["entities"][0]["id"] == "popup/1/2");
  CHECK(add["entities"][0]["timestamp"]["sec"] == 1);
  CHECK(add["entities"][0]["timestamp"]["nsec"] == 500000000);
  CHECK(add["entities"][0]["cylinders"][0]["size"]["x"] == 600.0);
  const auto del = nlohmann::json::parse(popup_deletion(1, 2, 0));
  CHECK(del["deletions"][0]["id"] == "popup/1/2");
  CHECK(del["deletions"][0]["type"] == 0);
}

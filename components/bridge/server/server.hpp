#pragma once

// hexnav-bridge's network side (docs/bridge.md): one TCP port serving HTTP (the page, GET /) and
// the Foxglove WebSocket protocol (an upgrade asking for foxglove.websocket.v1) with Boost.Beast,
// all sockets on one I/O thread. A client's frames come from its Hub queue; a client that does
// not read only fills its own queue (oldest dropped), nothing else waits for it.
#include <cstdint>
#include <memory>
#include <string>

#include "hexnav/bridge/hub.hpp"
#include "hexnav/bridge/options.hpp"  // ServerOptions

namespace hexnav::bridge {

class Server {
 public:
  // Binds and listens (throws std::runtime_error naming the address on failure), then serves on
  // its own thread until stop().
  Server(Hub& hub, const ServerOptions& o, std::string page_html);
  ~Server();
  void stop();
  std::uint16_t port() const;  // the bound port (0 asked: the one the system chose)
  struct Impl;  // server.cpp's sessions use it

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace hexnav::bridge

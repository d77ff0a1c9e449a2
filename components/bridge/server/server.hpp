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
#include "hexnav/common/result.hpp"

namespace hexnav::bridge {

class Server {
 public:
  // Binds and listens, then serves on its own thread until stop(): the server, or an Error
  // naming the address (--bind that is no IP address; one that cannot be listened on, and why).
  static Result<std::unique_ptr<Server>> start(Hub& hub, const ServerOptions& o, std::string page_html);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;
  void stop();
  std::uint16_t port() const;  // the bound port (0 asked: the one the system chose)
  struct Impl;  // server.cpp's sessions use it

 private:
  explicit Server(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace hexnav::bridge

#include "server.hpp"

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <atomic>
#include <deque>
#include <thread>

#include "hexnav/bridge/protocol.hpp"

namespace hexnav::bridge {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

struct Server::Impl {
  Impl(Hub& h, const ServerOptions& opt, std::string html) : hub(h), o(opt), page(std::move(html)), acceptor(ioc) {}
  Hub& hub;
  ServerOptions o;
  std::string page;
  net::io_context ioc{1};
  tcp::acceptor acceptor;
  std::thread thread;
  std::atomic<std::uint64_t> next_session{1};
  void accept();
};

namespace {

// One WebSocket client: its frames from the Hub, written one at a time; its text messages parsed.
class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket s, Server::Impl& srv) : ws_(std::move(s)), srv_(srv) {}
  ~WsSession() {
    if (client_) srv_.hub.disconnect(client_);
  }

  void run(http::request<http::string_body> req) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
      res.set(http::field::sec_websocket_protocol, kSubprotocol);
      res.set(http::field::server, "hexnav-bridge");
    }));
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) { self->on_accept(ec); });
  }

 private:
  struct Out {
    bool text;
    std::shared_ptr<const std::string> data;
  };

  void on_accept(beast::error_code ec) {
    if (ec) return;
    std::weak_ptr<WsSession> weak = weak_from_this();
    auto ex = ws_.get_executor();
    client_ = srv_.hub.connect(srv_.o.queue_frames, [weak, ex] {
      net::post(ex, [weak] {
        if (auto s = weak.lock()) s->write_next();
      });
    });
    send_text(server_info_json("hexnav-bridge", std::to_string(srv_.next_session.fetch_add(1))));
    send_text(advertise_json(srv_.hub.channels()));
    read();
  }

  void read() {
    ws_.async_read(rbuf_, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec) return;  // closed or failed: the session ends with its last handler
    if (ws_.got_text()) handle(beast::buffers_to_string(rbuf_.data()));
    rbuf_.consume(rbuf_.size());
    read();
  }

  void handle(const std::string& text) {
    const ClientOp op = parse_client_op(text);
    switch (op.kind) {
      case ClientOp::Kind::subscribe:
        for (const auto& [sub, ch] : op.subscribe)
          if (const Result<void> ok = srv_.hub.subscribe(client_, sub, ch); !ok.ok()) send_text(status_json(2, ok.error().to_string()));
        break;
      case ClientOp::Kind::unsubscribe:
        for (std::uint32_t sub : op.unsubscribe)
          if (const Result<void> ok = srv_.hub.unsubscribe(client_, sub); !ok.ok()) send_text(status_json(1, ok.error().to_string()));
        break;
      case ClientOp::Kind::ignored:
        send_text(status_json(1, "op \"" + op.op + "\" is not supported by hexnav-bridge (read only)"));
        break;
      case ClientOp::Kind::bad:
        send_text(status_json(2, "bad message: " + op.error));
        break;
    }
  }

  void send_text(std::string s) {
    out_.push_back({true, std::make_shared<const std::string>(std::move(s))});
    write_next();
  }

  // Takes the client's queued frames only when nothing is being written, so what waits for a slow
  // client stays in its bounded Hub queue.
  void write_next() {
    if (writing_ || !client_) return;
    if (out_.empty())
      for (auto& f : client_->take()) out_.push_back({false, std::move(f)});
    if (out_.empty()) return;
    writing_ = true;
    ws_.text(out_.front().text);
    ws_.async_write(net::buffer(*out_.front().data), [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->writing_ = false;
      self->out_.pop_front();
      if (ec) return;
      self->write_next();
    });
  }

  websocket::stream<beast::tcp_stream> ws_;
  Server::Impl& srv_;
  beast::flat_buffer rbuf_;
  std::shared_ptr<Client> client_;
  std::deque<Out> out_;
  bool writing_ = false;
};

// One HTTP connection: the page, or the upgrade to a WebSocket session.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket s, Server::Impl& srv) : stream_(std::move(s)), srv_(srv) {}
  void run() {
    stream_.expires_after(std::chrono::seconds(30));
    http::async_read(stream_, buf_, req_, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

 private:
  void on_read(beast::error_code ec) {
    if (ec) return;
    if (websocket::is_upgrade(req_)) {
      const auto proto = req_[http::field::sec_websocket_protocol];
      if (proto.find(kSubprotocol) == beast::string_view::npos) {
        reply(http::status::bad_request, "text/plain", std::string("hexnav-bridge speaks the subprotocol ") + kSubprotocol + "\n");
        return;
      }
      stream_.expires_never();
      std::make_shared<WsSession>(stream_.release_socket(), srv_)->run(std::move(req_));
      return;
    }
    const std::string target(req_.target());
    if (req_.method() == http::verb::get && (target == "/" || target == "/index.html")) {
      reply(http::status::ok, "text/html; charset=utf-8", srv_.page);
    } else {
      reply(http::status::not_found, "text/plain", "not found: " + target + " (the page is /, the WebSocket the same port)\n");
    }
  }

  void reply(http::status st, const char* type, std::string body) {
    auto res = std::make_shared<http::response<http::string_body>>(st, req_.version());
    res->set(http::field::server, "hexnav-bridge");
    res->set(http::field::content_type, type);
    res->set(http::field::cache_control, "no-store");
    res->keep_alive(false);
    res->body() = std::move(body);
    res->prepare_payload();
    http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code, std::size_t) {
      beast::error_code ignored;
      self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    });
  }

  beast::tcp_stream stream_;
  Server::Impl& srv_;
  beast::flat_buffer buf_;
  http::request<http::string_body> req_;
};

}  // namespace

void Server::Impl::accept() {
  acceptor.async_accept(net::make_strand(ioc), [this](beast::error_code ec, tcp::socket s) {
    if (!ec) std::make_shared<HttpSession>(std::move(s), *this)->run();
    if (acceptor.is_open()) accept();
  });
}

// The listening socket is bound before the Server owning it and its thread exist, so every
// failure is an Error naming the address (hexnav-bridge's main logs it and exits 1).
Result<std::unique_ptr<Server>> Server::start(Hub& hub, const ServerOptions& o, std::string page_html) {
  auto impl = std::make_unique<Impl>(hub, o, std::move(page_html));
  beast::error_code ec;
  const auto addr = net::ip::make_address(o.bind, ec);
  if (ec) return Error{"--bind " + o.bind, "not an IP address (" + ec.message() + ")"};
  const tcp::endpoint ep(addr, o.port);
  impl->acceptor.open(ep.protocol(), ec);
  if (!ec) impl->acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) impl->acceptor.bind(ep, ec);
  if (!ec) impl->acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec) return Error{"cannot listen on " + o.bind + ":" + std::to_string(o.port), ec.message(), ErrorKind::unavailable};
  return std::unique_ptr<Server>(new Server(std::move(impl)));
}

Server::Server(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {
  impl_->accept();
  impl_->thread = std::thread([this] { impl_->ioc.run(); });
}

std::uint16_t Server::port() const { return impl_->acceptor.local_endpoint().port(); }

void Server::stop() {
  if (!impl_->thread.joinable()) return;
  net::post(impl_->ioc, [this] {
    beast::error_code ec;
    impl_->acceptor.close(ec);
  });
  impl_->ioc.stop();
  impl_->thread.join();
}

Server::~Server() { stop(); }

}  // namespace hexnav::bridge

// The only file that sees Boost.Beast: the listener, HTTP routing, and WebSocket connections
// with the protocol's limits (frame size, idle timeout with pings, bounded outgoing queue).
#include "server/net/web_server.h"

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <cstdio>
#include <deque>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>

#include "server/net/byte_range.h"
#include "server/net/coalescing_stream.h"

namespace odori::net {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using service::ChoreographyService;

constexpr std::size_t kMaxHttpBody = 64 * 1024;

std::string ContentType(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".png") return "image/png";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".webp") return "image/webp";
  if (ext == ".ico") return "image/x-icon";
  return "application/octet-stream";
}

// The value of one query parameter (tokens are URL-safe, so no decoding is needed).
std::string QueryParam(std::string_view query, std::string_view name) {
  while (!query.empty()) {
    const std::size_t amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    if (pair.size() > name.size() && pair.substr(0, name.size()) == name &&
        pair[name.size()] == '=')
      return std::string(pair.substr(name.size() + 1));
    if (amp == std::string_view::npos) break;
    query.remove_prefix(amp + 1);
  }
  return {};
}

class WsConnection;

}  // namespace

struct WebServer::Impl {
  explicit Impl(Options o) : options(std::move(o)), acceptor(io), signals(io, SIGINT, SIGTERM) {}

  void Accept();
  void BeginShutdown();
  void CloseAll();
  void WaitForConnections(double waited);

  Options options;
  asio::io_context io{1};
  tcp::acceptor acceptor;
  asio::signal_set signals;
  ChoreographyService* service = nullptr;
  std::map<std::uint64_t, std::weak_ptr<WsConnection>> connections;
  std::uint64_t next_connection = 1;
  bool shutting_down = false;
  std::optional<asio::steady_timer> grace;
};

namespace {

// One WebSocket client. Frames out are queued; a client that lets the queue fill is dropped.
// Writing starts once the handler that queued a frame has returned, so that what one handler
// sends (a score's event and its reply) is queued together, and the queue is written into the
// stream held, so that it leaves in one send: on loopback each segment sent costs the sender
// the receiver's work too.
class WsConnection final : public service::ClientLink,
                           public std::enable_shared_from_this<WsConnection> {
 public:
  WsConnection(WebServer::Impl* server, tcp::socket socket, std::uint64_t id)
      : server_(server), ws_(std::move(socket)), id_(id) {}

  void Start(http::request<http::string_body> request) {
    const protocol::Limits& limits = server_->service->limits();
    beast::get_lowest_layer(ws_).expires_never();
    websocket::stream_base::timeout timeout{};
    timeout.handshake_timeout = std::chrono::seconds(30);
    timeout.idle_timeout = std::chrono::seconds(limits.idle_timeout_s);
    timeout.keep_alive_pings = true;  // a ping at half the idle time; silence closes
    ws_.set_option(timeout);
    ws_.set_option(websocket::stream_base::decorator(
        [](websocket::response_type& res) { res.set(http::field::server, "odori"); }));
    ws_.read_message_max(server_->options.hard_frame_bytes);
    ws_.async_accept(request, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return self->Finish();
      self->server_->service->OnOpen(self);
      self->opened_ = true;
      self->Read();
    });
  }

  void Send(std::string frame) override {
    if (finished_ || dropped_) return;
    const auto limit = static_cast<std::size_t>(server_->service->limits().max_queued_messages);
    if (queue_.size() >= limit) return Drop();
    queue_.push_back(std::move(frame));
    if (writing_) return;
    writing_ = true;
    asio::post(ws_.get_executor(), [self = shared_from_this()] { self->Write(); });
  }

  void Close(std::uint16_t code, std::string reason) override {
    if (close_requested_ || finished_) return;
    close_requested_ = true;
    close_ = websocket::close_reason(static_cast<websocket::close_code>(code), reason);
    if (!writing_) DoClose();
  }

 private:
  void Read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) {
        if (ec == websocket::error::message_too_big && self->opened_)
          self->server_->service->OnOversizeFrame(self);  // Beast has closed with 1009
        return self->Finish();
      }
      if (self->ws_.got_text()) {
        const auto data = self->buffer_.cdata();
        self->server_->service->OnFrame(
            self, std::string_view(static_cast<const char*>(data.data()), data.size()));
      } else {
        self->server_->service->OnBinaryFrame(self);
      }
      self->buffer_.consume(self->buffer_.size());
      self->Read();
    });
  }

  // Writes the next queued frame; stops if the connection was dropped or finished meanwhile.
  void Write() {
    if (dropped_ || finished_) {
      queue_.clear();
      writing_ = false;
      ws_.next_layer().Release();
      return;
    }
    ws_.next_layer().Hold();
    ws_.text(true);
    ws_.async_write(asio::buffer(queue_.front()),
                    [self = shared_from_this()](beast::error_code ec, std::size_t) {
                      if (ec) {
                        self->writing_ = false;
                        self->ws_.next_layer().Release();
                        return self->Drop();
                      }
                      self->queue_.pop_front();
                      if (!self->queue_.empty() || self->dropped_ || self->finished_)
                        return self->Write();
                      self->writing_ = false;
                      self->ws_.next_layer().Release();  // sends the frames, together
                      if (self->close_requested_) self->DoClose();
                    });
  }

  // The frame being written stays until its write completes: Beast reads from it.
  void ForgetQueued() {
    if (writing_ && !queue_.empty())
      queue_.erase(std::next(queue_.begin()), queue_.end());
    else
      queue_.clear();
  }

  void DoClose() {
    ws_.async_close(close_, [self = shared_from_this()](beast::error_code) {
      // The read loop ends with `closed` and finishes the connection.
    });
  }

  void Drop() {
    if (dropped_) return;
    dropped_ = true;
    ForgetQueued();
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().close(ignored);
  }

  void Finish() {
    if (finished_) return;
    finished_ = true;
    ForgetQueued();
    if (opened_) server_->service->OnClose(shared_from_this());
    server_->connections.erase(id_);
  }

  WebServer::Impl* server_;
  websocket::stream<CoalescingStream> ws_;
  std::uint64_t id_;
  beast::flat_buffer buffer_;
  std::deque<std::string> queue_;
  bool writing_ = false, opened_ = false, finished_ = false, dropped_ = false;
  bool close_requested_ = false;
  websocket::close_reason close_;
};

// One HTTP connection: plain requests answered in order; an upgrade at /ws becomes a
// WsConnection.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(WebServer::Impl* server, tcp::socket socket)
      : server_(server), stream_(std::move(socket)) {}

  void Read() {
    parser_.emplace();
    parser_->body_limit(kMaxHttpBody);
    stream_.expires_after(std::chrono::seconds(30));
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) {
                       if (ec) return self->Shutdown();
                       self->Handle(self->parser_->release());
                     });
  }

 private:
  using Request = http::request<http::string_body>;

  void Handle(Request request) {
    const std::string target(request.target());
    const std::size_t q = target.find('?');
    const std::string path = target.substr(0, q);
    const std::string query = q == std::string::npos ? "" : target.substr(q + 1);

    if (websocket::is_upgrade(request)) {
      if (path != "/ws" || server_->shutting_down)
        return Reply(request, {404, "text/plain; charset=utf-8", "WebSocket endpoint is /ws\n"});
      const std::uint64_t id = server_->next_connection++;
      auto ws = std::make_shared<WsConnection>(server_, stream_.release_socket(), id);
      server_->connections[id] = ws;
      ws->Start(std::move(request));
      return;
    }
    if (request.method() != http::verb::get && request.method() != http::verb::head)
      return Reply(request, {405, "text/plain; charset=utf-8", "only GET is served here\n"});
    if (path == "/healthz") return Reply(request, server_->service->Health());
    if (path == "/metrics") return Reply(request, server_->service->MetricsPage());
    std::string token = QueryParam(query, "token");
    const std::string auth(request[http::field::authorization]);
    if (auth.rfind("Bearer ", 0) == 0) token = auth.substr(7);
    const std::string sessions = "/sessions/";
    if (path.rfind(sessions, 0) == 0) {
      const std::string rest = path.substr(sessions.size());
      const std::size_t slash = rest.find('/');
      if (slash == std::string::npos)
        return Reply(request, {404, "text/plain; charset=utf-8", "not found: " + path + "\n"});
      server_->service->GetExport(
          token, rest.substr(0, slash), rest.substr(slash + 1),
          [self = shared_from_this(), request = std::move(request)](service::HttpReply reply) {
            self->Reply(request, std::move(reply));
          });
      return;
    }
    const std::string routines = "/routines/";
    if (path.rfind(routines, 0) == 0) {
      // /routines/<space>/<routine>.<webp|json>
      const std::string rest = path.substr(routines.size());
      const std::size_t slash = rest.find('/'), dot = rest.rfind('.');
      if (slash == std::string::npos || dot == std::string::npos || dot < slash)
        return Reply(request, {404, "text/plain; charset=utf-8", "not found: " + path + "\n"});
      server_->service->GetRoutine(
          token, rest.substr(0, slash), rest.substr(slash + 1, dot - slash - 1),
          rest.substr(dot + 1),
          [self = shared_from_this(), request = std::move(request)](service::HttpReply reply) {
            self->Reply(request, std::move(reply), "private, max-age=600");
          });
      return;
    }
    const std::string renders = "/renders/";
    const std::size_t ext = path.rfind('.');
    if (path.rfind(renders, 0) == 0 && ext != std::string::npos && ext > renders.size() &&
        (path.substr(ext) == ".png" || path.substr(ext) == ".webp" || path.substr(ext) == ".mp4" ||
         path.substr(ext) == ".json")) {
      // /renders/<session>.<candidate>.<png|webp|mp4|json>: a posture's picture, a routine's
      // video (MP4 with sound when danced to music) or its playback report
      const std::string id = path.substr(renders.size(), ext - renders.size());
      const service::PictureQuery picture{QueryParam(query, "view"), QueryParam(query, "w"),
                                          QueryParam(query, "h"), QueryParam(query, "frame")};
      server_->service->GetRender(
          token, id, path.substr(ext + 1), picture,
          [self = shared_from_this(), request = std::move(request)](service::HttpReply reply) {
            self->Reply(request, std::move(reply), "private, max-age=3600");
          });
      return;
    }
    Reply(request, StaticFile(path));
  }

  service::HttpReply StaticFile(const std::string& path) {
    const std::string relative = path == "/" ? "index.html" : path.substr(1);
    if (relative.find("..") != std::string::npos || relative.find('\\') != std::string::npos)
      return {400, "text/plain; charset=utf-8", "bad path\n"};
    const std::filesystem::path file = server_->options.web_root / relative;
    std::ifstream in(file, std::ios::binary);
    if (server_->options.web_root.empty() || !in) {
      if (path == "/")
        return {200, "text/html; charset=utf-8",
                "<!doctype html><title>odori</title><p>The odori server is running. The web "
                "client is not installed here; the protocol is at <code>/ws</code>.</p>\n"};
      return {404, "text/plain; charset=utf-8", "not found: " + path + "\n"};
    }
    std::ostringstream body;
    body << in.rdbuf();
    return {200, ContentType(file), body.str()};
  }

  void Reply(const Request& request, service::HttpReply reply, const char* cache = "no-store") {
    auto response = std::make_shared<http::response<http::string_body>>(
        static_cast<http::status>(reply.status), request.version());
    response->set(http::field::server, "odori");
    response->set(http::field::content_type, reply.content_type);
    response->set(http::field::cache_control, cache);
    response->keep_alive(request.keep_alive() && !server_->shutting_down);
    // Videos answer byte ranges: a browser's <video> asks for them to find its length and seek.
    const bool media =
        reply.content_type.rfind("video/", 0) == 0 || reply.content_type.rfind("audio/", 0) == 0;
    if (media && reply.status == 200) {
      response->set(http::field::accept_ranges, "bytes");
      const std::size_t size = reply.body.size();
      const ByteRange range = ParseByteRange(std::string(request[http::field::range]), size);
      if (range.kind != ByteRange::Kind::kWhole) {
        response->set(http::field::content_range, range.ContentRange(size));
        if (range.kind == ByteRange::Kind::kUnsatisfiable) {
          response->result(http::status::range_not_satisfiable);
          reply.body.clear();
        } else {
          response->result(http::status::partial_content);
          reply.body = reply.body.substr(range.first, range.last - range.first + 1);
        }
      }
    }
    if (request.method() != http::verb::head) response->body() = std::move(reply.body);
    response->prepare_payload();
    http::async_write(stream_, *response,
                      [self = shared_from_this(), response](beast::error_code ec, std::size_t) {
                        if (ec || !response->keep_alive()) return self->Shutdown();
                        self->Read();
                      });
  }

  void Shutdown() {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
  }

  WebServer::Impl* server_;
  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};

}  // namespace

void WebServer::Impl::Accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (ec) {
      if (ec == asio::error::operation_aborted || !acceptor.is_open()) return;
      std::fprintf(stderr, "odori: accept failed: %s\n", ec.message().c_str());
    } else {
      socket.set_option(tcp::no_delay(true), ec);
      std::make_shared<HttpSession>(this, std::move(socket))->Read();
    }
    Accept();
  });
}

void WebServer::Impl::BeginShutdown() {
  if (shutting_down) return;
  shutting_down = true;
  beast::error_code ignored;
  acceptor.close(ignored);
  signals.cancel(ignored);
  // Everything submitted becomes durable; its replies are posted before the closes below.
  service->Flush();
  asio::post(io, [this] { CloseAll(); });
}

void WebServer::Impl::CloseAll() {
  for (auto& [id, weak] : connections)
    if (auto c = weak.lock()) c->Close(1001, "server shutting down");
  WaitForConnections(0.0);
}

void WebServer::Impl::WaitForConnections(double waited) {
  if (connections.empty() || waited >= options.shutdown_grace_s) {
    io.stop();
    return;
  }
  grace.emplace(io, std::chrono::milliseconds(50));
  grace->async_wait([this, waited](beast::error_code) { WaitForConnections(waited + 0.05); });
}

WebServer::WebServer(Options options) : impl_(std::make_unique<Impl>(std::move(options))) {}
WebServer::~WebServer() = default;

service::ChoreographyService::Post WebServer::poster() {
  return [io = &impl_->io](std::function<void()> task) { asio::post(*io, std::move(task)); };
}

Result<std::uint16_t> WebServer::Listen() {
  const std::string where = impl_->options.host + ":" + std::to_string(impl_->options.port);
  beast::error_code ec;
  const auto address = asio::ip::make_address(impl_->options.host, ec);
  if (ec) return Fail("--host " + impl_->options.host, "is not an IP address");
  const tcp::endpoint endpoint(address, impl_->options.port);
  impl_->acceptor.open(endpoint.protocol(), ec);
  if (!ec) impl_->acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) impl_->acceptor.bind(endpoint, ec);
  if (!ec) impl_->acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) return Fail(where, "cannot listen: " + ec.message());
  return impl_->acceptor.local_endpoint().port();
}

void WebServer::Run(service::ChoreographyService* service) {
  impl_->service = service;
  impl_->signals.async_wait([this](beast::error_code e, int) {
    if (!e) impl_->BeginShutdown();
  });
  impl_->Accept();
  impl_->io.run();
}

void WebServer::Stop() {
  asio::post(impl_->io, [impl = impl_.get()] { impl->BeginShutdown(); });
}

}  // namespace odori::net

#include "clients/cli/ws_transport.h"

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <optional>

namespace odori::client {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

}  // namespace

Result<WsAddress> ParseWsUrl(const std::string& url) {
  const std::string scheme = "ws://";
  if (url.rfind(scheme, 0) != 0)
    return Error{"url", "'" + url + "' is not a ws:// URL (wss:// is not supported)"};
  std::string rest = url.substr(scheme.size());
  WsAddress a;
  const std::size_t slash = rest.find('/');
  a.path = slash == std::string::npos ? "/ws" : rest.substr(slash);
  rest = rest.substr(0, slash);
  const std::size_t colon = rest.rfind(':');
  a.host = colon == std::string::npos ? rest : rest.substr(0, colon);
  a.port = colon == std::string::npos ? "80" : rest.substr(colon + 1);
  if (a.host.empty() || a.port.empty() ||
      a.port.find_first_not_of("0123456789") != std::string::npos)
    return Error{"url", "'" + url + "' has no host and port"};
  return a;
}

struct WsTransport::Impl {
  asio::io_context io;
  websocket::stream<beast::tcp_stream> ws{io};
  beast::flat_buffer buffer;
};

WsTransport::WsTransport(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
WsTransport::~WsTransport() { Close(); }

Result<std::unique_ptr<WsTransport>> WsTransport::Connect(const WsAddress& address) {
  auto impl = std::make_unique<Impl>();
  const std::string where = address.host + ":" + address.port;
  beast::error_code ec;
  tcp::resolver resolver(impl->io);
  const auto endpoints = resolver.resolve(address.host, address.port, ec);
  if (ec) return Error{where, "cannot resolve: " + ec.message()};
  beast::get_lowest_layer(impl->ws).expires_after(std::chrono::seconds(10));
  beast::get_lowest_layer(impl->ws).connect(endpoints, ec);
  if (ec) return Error{where, "cannot connect: " + ec.message()};
  // The deadline was for connecting; reads have their own (Receive's timeout).
  beast::get_lowest_layer(impl->ws).expires_never();
  beast::get_lowest_layer(impl->ws).socket().set_option(tcp::no_delay(true), ec);
  impl->ws.set_option(websocket::stream_base::decorator([](websocket::request_type& r) {
    r.set(beast::http::field::user_agent, "odori client");
  }));
  impl->ws.read_message_max(16u << 20);
  impl->ws.handshake(address.host + ":" + address.port, address.path, ec);
  if (ec) return Error{where + address.path, "WebSocket handshake failed: " + ec.message()};
  impl->ws.text(true);
  return std::unique_ptr<WsTransport>(new WsTransport(std::move(impl)));
}

Result<void> WsTransport::Send(const std::string& text) {
  beast::error_code ec;
  impl_->ws.write(asio::buffer(text), ec);
  if (ec) return Error{"connection", "cannot send: " + ec.message()};
  return {};
}

Result<std::string> WsTransport::Receive(std::chrono::milliseconds timeout) {
  // Blocking reads cannot time out in Asio, so the read runs asynchronously on this thread's
  // io_context, bounded by the deadline.
  impl_->buffer.clear();
  std::optional<beast::error_code> done;
  impl_->ws.async_read(impl_->buffer, [&](beast::error_code ec, std::size_t) { done = ec; });
  impl_->io.restart();
  impl_->io.run_for(timeout);
  if (!done) {
    // Cancel the read and let its handler run before the buffer goes away.
    beast::get_lowest_layer(impl_->ws).cancel();
    impl_->io.restart();
    impl_->io.run();
    return Error{"connection", "nothing from the server for " +
                                   std::to_string(timeout.count() / 1000.0).substr(0, 5) + " s"};
  }
  if (*done) {
    const websocket::close_reason& reason = impl_->ws.reason();
    if (*done == websocket::error::closed)
      return Error{"connection", "closed by the server (" + std::to_string(reason.code) +
                                     (reason.reason.empty() ? "" : ": " + std::string(reason.reason.data(), reason.reason.size())) +
                                     ")"};
    return Error{"connection", done->message()};
  }
  return beast::buffers_to_string(impl_->buffer.data());
}

void WsTransport::Close() {
  if (!impl_ || !impl_->ws.is_open()) return;
  beast::error_code ignored;
  beast::get_lowest_layer(impl_->ws).expires_after(std::chrono::seconds(2));
  impl_->ws.close(websocket::close_code::normal, ignored);
}

}  // namespace odori::client

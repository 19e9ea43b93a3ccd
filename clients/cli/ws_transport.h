#pragma once

#include <chrono>
#include <memory>
#include <string>

#include "common/result.h"

namespace odori::client {

/// Where a WebSocket endpoint is: ws://host[:port][/path] (port 80 and path /ws by default).
struct WsAddress {
  std::string host;
  std::string port;
  std::string path;
};
/// Error naming the URL when it is not a ws:// URL.
Result<WsAddress> ParseWsUrl(const std::string& url);

/// A blocking WebSocket client connection (text frames). The only file of the clients that
/// includes Boost.Beast, which is slow to compile. Not thread-safe: one thread per connection.
class WsTransport {
 public:
  /// Connects and does the opening handshake; error naming the address when it cannot.
  static Result<std::unique_ptr<WsTransport>> Connect(const WsAddress& address);
  ~WsTransport();
  WsTransport(const WsTransport&) = delete;
  WsTransport& operator=(const WsTransport&) = delete;

  Result<void> Send(const std::string& text);
  /// The next frame. Answers the server's pings while it waits. Error when the connection
  /// closes (naming the close code and reason), or when nothing arrives for `timeout`.
  Result<std::string> Receive(std::chrono::milliseconds timeout);
  /// Closes cleanly (code 1000); harmless when already closed.
  void Close();

 private:
  struct Impl;
  explicit WsTransport(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace odori::client

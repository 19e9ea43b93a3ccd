#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>

#include "clients/cli/ws_transport.h"
#include "common/result.h"

namespace odori::client {

/// A client of the scoring protocol (docs/PROTOCOL.md) over one connection: says hello,
/// numbers requests, matches replies to them and keeps the events that arrive meanwhile, in
/// order, for NextEvent. Blocking; one thread per client.
class ProtocolClient {
 public:
  struct Options {
    std::string url = "ws://127.0.0.1:8080/ws";
    std::string token;
    std::string client_name = "odori client";
    /// How long to wait for any one frame before giving up on the server.
    std::chrono::milliseconds timeout{30000};
  };

  /// Connects and says hello. Error naming the address, or the server's refusal of the token.
  static Result<std::unique_ptr<ProtocolClient>> Connect(const Options& options);

  /// The server's welcome: role, session (evaluators), limits.
  [[nodiscard]] const nlohmann::json& welcome() const { return welcome_; }

  /// Sends `fields` as a request of `type` and returns the reply: a `result` or an `error`
  /// message, as the server sent it. Error only when the connection fails.
  Result<nlohmann::json> Call(const std::string& type, nlohmann::json fields = nlohmann::json::object());
  /// Call, then the `result` object; a protocol error becomes an Error naming its code.
  Result<nlohmann::json> Request(const std::string& type,
                                 nlohmann::json fields = nlohmann::json::object());
  /// Receives a session's events after `after_seq` (events.resume until `more` is false); they
  /// and every later one come out of NextEvent.
  Result<void> Follow(const std::string& session, std::int64_t after_seq);
  /// The next event, waiting up to `timeout` for one.
  Result<nlohmann::json> NextEvent(std::chrono::milliseconds timeout);
  /// An event already received, if there is one; never waits.
  std::optional<nlohmann::json> TakeEvent();
  /// Sends a frame as it is (scripts that build their own requests).
  Result<void> SendRaw(const std::string& text) { return transport_->Send(text); }
  /// The next frame of any kind.
  Result<nlohmann::json> ReceiveAny(std::chrono::milliseconds timeout);

  void Close() { transport_->Close(); }

 private:
  ProtocolClient(std::unique_ptr<WsTransport> transport, Options options);

  std::unique_ptr<WsTransport> transport_;
  Options options_;
  nlohmann::json welcome_;
  std::deque<nlohmann::json> events_;
  std::uint64_t next_id_ = 1;
};

}  // namespace odori::client

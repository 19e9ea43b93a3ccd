#include "clients/cli/protocol_client.h"

namespace odori::client {

using nlohmann::json;

ProtocolClient::ProtocolClient(std::unique_ptr<WsTransport> transport, Options options)
    : transport_(std::move(transport)), options_(std::move(options)) {}

Result<std::unique_ptr<ProtocolClient>> ProtocolClient::Connect(const Options& options) {
  ODORI_ASSIGN_OR_RETURN(address, ParseWsUrl(options.url));
  ODORI_ASSIGN_OR_RETURN(transport, WsTransport::Connect(address));
  std::unique_ptr<ProtocolClient> client(new ProtocolClient(std::move(transport), options));
  ODORI_ASSIGN_OR_RETURN(
      welcome, client->Call("hello", {{"protocol", 1},
                                      {"token", options.token},
                                      {"client", options.client_name}}));
  if (welcome.value("type", "") != "welcome")
    return Error{"hello", welcome.value("code", "error") + ": " + welcome.value("message", "")};
  client->welcome_ = std::move(welcome);
  return client;
}

Result<json> ProtocolClient::ReceiveAny(std::chrono::milliseconds timeout) {
  ODORI_ASSIGN_OR_RETURN(text, transport_->Receive(timeout));
  json m = json::parse(text, nullptr, false);
  if (!m.is_object()) return Error{"server", "sent a frame that is not a JSON object: " + text};
  return m;
}

Result<json> ProtocolClient::Call(const std::string& type, json fields) {
  if (!fields.is_object()) return Error{type, "the request's fields must be a JSON object"};
  const std::string id = "c" + std::to_string(next_id_++);
  fields["type"] = type;
  fields["id"] = id;
  ODORI_TRY(transport_->Send(fields.dump()));
  for (;;) {
    ODORI_ASSIGN_OR_RETURN(m, ReceiveAny(options_.timeout));
    if (m.value("type", "") == "event") {
      events_.push_back(std::move(m));
      continue;
    }
    const json& reply_id = m["id"];
    // An error with a null id is about a frame the server could not read: ours.
    if ((reply_id.is_string() && reply_id.get<std::string>() == id) || reply_id.is_null())
      return m;
  }
}

Result<json> ProtocolClient::Request(const std::string& type, json fields) {
  ODORI_ASSIGN_OR_RETURN(reply, Call(type, std::move(fields)));
  if (reply.value("type", "") == "error")
    return Error{type, reply.value("code", "error") + ": " + reply.value("message", "")};
  return reply.contains("result") ? reply["result"] : reply;
}

Result<void> ProtocolClient::Follow(const std::string& session, std::int64_t after_seq) {
  for (;;) {
    ODORI_ASSIGN_OR_RETURN(r, Request("events.resume", {{"session", session},
                                                         {"after_seq", after_seq}}));
    if (!r.value("more", false)) return {};
    after_seq = r.value("through", after_seq);
  }
}

std::optional<json> ProtocolClient::TakeEvent() {
  if (events_.empty()) return std::nullopt;
  json e = std::move(events_.front());
  events_.pop_front();
  return e;
}

Result<json> ProtocolClient::NextEvent(std::chrono::milliseconds timeout) {
  while (events_.empty()) {
    ODORI_ASSIGN_OR_RETURN(m, ReceiveAny(timeout));
    if (m.value("type", "") == "event") events_.push_back(std::move(m));
  }
  json e = std::move(events_.front());
  events_.pop_front();
  return e;
}

}  // namespace odori::client

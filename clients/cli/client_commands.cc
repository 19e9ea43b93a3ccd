// `odori client`: every request of the protocol from a terminal or a script. Replies and
// events are printed as JSON, one message per line, so that jq and scripts can read them.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "clients/cli/commands.h"
#include "clients/cli/protocol_client.h"

namespace odori::client {
namespace {

using nlohmann::json;

// Exit codes: 0 the server answered with a result, 3 it answered with an error, 1 no answer.
constexpr int kProtocolError = 3;

struct ClientArgs {
  std::string url;
  std::string token;
  double timeout_s = 30;
  bool pretty = false;
  // call
  std::string type;
  std::string fields = "{}";
  // watch
  std::string session;
  std::int64_t after = 0;
  bool until_over = false;
  // script
  std::string script = "-";
};

std::string FromEnvironment(const char* a, const char* b = nullptr) {
  if (const char* v = std::getenv(a); v && *v) return v;
  if (b)
    if (const char* v = std::getenv(b); v && *v) return v;
  return "";
}

int Fail(const Error& e) {
  std::fprintf(stderr, "odori: error: %s\n", e.ToString().c_str());
  return 1;
}

void Print(const ClientArgs& a, const json& m) {
  std::cout << (a.pretty ? m.dump(2) : m.dump()) << "\n" << std::flush;
}

Result<std::unique_ptr<ProtocolClient>> Open(const ClientArgs& a) {
  ProtocolClient::Options o;
  o.url = a.url.empty() ? "ws://127.0.0.1:8080/ws" : a.url;
  o.token = a.token;
  o.timeout = std::chrono::milliseconds(static_cast<long long>(a.timeout_s * 1000));
  if (o.token.empty())
    return Error{"token", "none given: pass --token, or set ODORI_TOKEN or ODORI_OPERATOR_TOKEN"};
  return ProtocolClient::Connect(o);
}

// Prints the reply; the exit code says whether it was a result.
int Answer(const ClientArgs& a, const json& reply) {
  Print(a, reply);
  if (reply.value("type", "") != "error") return 0;
  std::fprintf(stderr, "odori: %s: %s\n", reply.value("code", "error").c_str(),
               reply.value("message", "").c_str());
  return kProtocolError;
}

int Call(const ClientArgs& a) {
  json fields = json::parse(a.fields, nullptr, false);
  if (!fields.is_object())
    return Fail({"fields", "must be a JSON object, e.g. '{\"session\": \"s1\"}'"});
  auto c = Open(a);
  if (!c.ok()) return Fail(c.error());
  auto reply = (*c)->Call(a.type, std::move(fields));
  if (!reply.ok()) return Fail(reply.error());
  const int code = Answer(a, *reply);
  (*c)->Close();
  return code;
}

int Watch(const ClientArgs& a) {
  auto c = Open(a);
  if (!c.ok()) return Fail(c.error());
  if (auto f = (*c)->Follow(a.session, a.after); !f.ok()) return Fail(f.error());
  for (;;) {
    auto e = (*c)->NextEvent(std::chrono::hours(24 * 365));
    if (!e.ok()) return Fail(e.error());
    Print(a, *e);
    const std::string name = e->value("name", "");
    if (a.until_over && (name == "session.finished" || name == "session.closed")) break;
  }
  (*c)->Close();
  return 0;
}

// One request per line: {"type": ..., fields...}; blank lines and lines starting with # are
// skipped. Stops at the first line that is not a JSON object; the exit code is 3 if any
// request got an error.
int Script(const ClientArgs& a) {
  std::ifstream file;
  if (a.script != "-") {
    file.open(a.script);
    if (!file) return Fail({a.script, "cannot be read"});
  }
  std::istream& in = a.script == "-" ? std::cin : file;
  auto c = Open(a);
  if (!c.ok()) return Fail(c.error());
  int code = 0, line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    json request = json::parse(line, nullptr, false);
    const std::string where = a.script + ":" + std::to_string(line_number);
    if (!request.is_object() || !request["type"].is_string())
      return Fail({where, "is not a JSON object with a type"});
    const std::string type = request["type"].get<std::string>();
    request.erase("type");
    request.erase("id");
    auto reply = (*c)->Call(type, std::move(request));
    if (!reply.ok()) return Fail(reply.error());
    if (Answer(a, *reply) != 0) code = kProtocolError;
    while (auto e = (*c)->TakeEvent()) Print(a, *e);
  }
  (*c)->Close();
  return code;
}

}  // namespace

void AddClientCommands(CLI::App& app, Action* action) {
  auto args = std::make_shared<ClientArgs>();
  args->url = FromEnvironment("ODORI_URL");
  args->token = FromEnvironment("ODORI_TOKEN", "ODORI_OPERATOR_TOKEN");
  CLI::App* cmd = app.add_subcommand(
      "client", "speak the scoring protocol: requests, events and scripts, as JSON lines");
  cmd->require_subcommand(1);
  cmd->add_option("--url", args->url, "the server's WebSocket (default $ODORI_URL, then ws://127.0.0.1:8080/ws)");
  cmd->add_option("--token", args->token, "operator or invitation token (default $ODORI_TOKEN, then $ODORI_OPERATOR_TOKEN)");
  cmd->add_option("--timeout", args->timeout_s, "seconds to wait for a reply")->check(CLI::PositiveNumber);
  cmd->add_flag("--pretty", args->pretty, "indent the JSON");

  CLI::App* call = cmd->add_subcommand("call", "send one request and print its reply (exit 3 on an error reply)");
  call->add_option("type", args->type, "the request's type, e.g. session.list, session.create")->required();
  call->add_option("fields", args->fields, "its fields as a JSON object (default {})");
  call->callback([args, action] { *action = [args] { return Call(*args); }; });

  CLI::App* watch = cmd->add_subcommand("watch", "print a session's events as they happen");
  watch->add_option("session", args->session, "the session")->required();
  watch->add_option("--after", args->after, "the last seq already seen (default 0: all)");
  watch->add_flag("--until-over", args->until_over, "stop when the session finishes or closes");
  watch->callback([args, action] { *action = [args] { return Watch(*args); }; });

  CLI::App* script = cmd->add_subcommand("script", "send one request per line of FILE (or stdin) and print every reply");
  script->add_option("file", args->script, "the file (default -: stdin)");
  script->callback([args, action] { *action = [args] { return Script(*args); }; });
  for (CLI::App* sub : {call, watch, script}) sub->add_flag("--pretty", args->pretty, "indent the JSON");
}

}  // namespace odori::client

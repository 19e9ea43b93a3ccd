#include "clients/bots/bot_panel.h"

#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "clients/cli/protocol_client.h"

namespace odori::bots {
namespace {

using client::ProtocolClient;
using nlohmann::json;

// One bot's life: join, catch up on the session's events, then score every candidate it is
// given, generation after generation.
class Bot {
 public:
  Bot(const BotOptions& options, std::string token, SimulatedEvaluator evaluator, BotReport* report)
      : options_(options), token_(std::move(token)), evaluator_(std::move(evaluator)), report_(report) {}

  /// Says hello, which joins the panel. The bots join one after another, so that each is
  /// given the same order of candidates on every run with the same seeds.
  Result<void> Join() {
    ProtocolClient::Options o;
    o.url = options_.url;
    o.token = token_;
    o.client_name = "odori bots";
    o.timeout = options_.timeout;
    ODORI_ASSIGN_OR_RETURN(c, ProtocolClient::Connect(o));
    client_ = std::move(c);
    return {};
  }

  void Run() {
    if (auto done = Serve(); !done.ok()) report_->error = done.error().ToString();
    client_.reset();
  }

 private:
  Result<void> Serve() {
    ProtocolClient* c = client_.get();
    session_ = c->welcome().value("session", "");
    ODORI_TRY(c->Follow(session_, 0));
    // Look at the session again whenever something happened; otherwise wait for an event.
    bool look = true;
    for (;;) {
      while (auto e = c->TakeEvent()) {
        Handle(*e);
        look = true;
      }
      if (over_) break;
      if (!look) {
        ODORI_ASSIGN_OR_RETURN(e, c->NextEvent(options_.timeout));
        Handle(e);
        look = true;
        continue;
      }
      ODORI_ASSIGN_OR_RETURN(scored, ScoreWhatIsOpen(*c));
      look = scored;
    }
    c->Close();
    return {};
  }

  void Handle(const json& e) {
    const std::string name = e.value("name", "");
    const json& data = e["data"];
    if (name == "generation.started" || name == "generation.grown") {
      // A posture's elements, or a routine's postures' (its steps).
      for (const json& c : data["candidates"])
        genomes_[c["candidate"].get<std::string>()] =
            c.contains("steps") ? c["steps"].get<std::vector<std::vector<std::int64_t>>>()
                                : std::vector<std::vector<std::int64_t>>{
                                      c["elements"].get<std::vector<std::int64_t>>()};
    } else if (name == "candidates.assigned" && data.contains("elements")) {
      // Hidden items (references, repeats) come with their genomes here.
      for (std::size_t i = 0; i < data["order"].size(); ++i)
        genomes_[data["order"][i].get<std::string>()] = {
            data["elements"][i].get<std::vector<std::int64_t>>()};
    } else if (name == "session.finished" || name == "session.closed") {
      over_ = true;
    }
  }

  // Scores the candidates of this generation it has not scored; returns whether it did any.
  // A request, sent again after a pause while the server says the bot is too quick (a bot
  // scores far faster than the per-connection limit meant for people).
  static Result<json> Polite(ProtocolClient& c, const std::string& type, json fields) {
    for (;;) {
      ODORI_ASSIGN_OR_RETURN(reply, c.Call(type, fields));
      if (reply.value("type", "") != "error" || reply.value("code", "") != "rate_limited")
        return reply;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }

  Result<bool> ScoreWhatIsOpen(ProtocolClient& c) {
    ODORI_ASSIGN_OR_RETURN(got, Polite(c, "session.get", {{"session", session_}}));
    if (got.value("type", "") == "error")
      return Error{"session.get", got.value("code", "") + ": " + got.value("message", "")};
    const json& s = got["result"];
    const std::string phase = s.value("phase", "");
    if (phase == "finished" || phase == "closed") {
      over_ = true;
      return false;
    }
    if (phase != "running") return false;
    bool any = false;
    const int generation = s.value("generation", 0);
    for (const json& item : s["candidates"]) {
      if (item.value("scored", false)) continue;
      const std::string candidate = item["candidate"].get<std::string>();
      const auto genome = genomes_.find(candidate);
      // session.get can show a generation whose generation.started event is still on its way
      // (events leave once durable): wait for the event.
      if (genome == genomes_.end()) break;
      json scores = json::object();
      std::size_t k = 0;
      for (const json& criterion : s["criteria"])
        scores[criterion["name"].get<std::string>()] =
            evaluator_.ScoreRoutine(k++, criterion["min"].get<int>(), criterion["max"].get<int>(),
                                    genome->second);
      if (options_.think.count() > 0) std::this_thread::sleep_for(options_.think);
      ODORI_ASSIGN_OR_RETURN(reply, Polite(c, "score.submit", {{"session", session_},
                                                           {"candidate", candidate},
                                                           {"score_id", ScoreId(candidate)},
                                                           {"scores", scores}}));
      if (reply.value("type", "") == "error") {
        // Paused or moved on meanwhile: look again after the next event.
        if (reply.value("code", "") == "conflict" || reply.value("code", "") == "forbidden") break;
        return Error{candidate, reply.value("code", "") + ": " + reply.value("message", "")};
      }
      ++report_->scores;
      any = true;
    }
    if (any && generations_.insert(generation).second) ++report_->generations;
    return any;
  }

  // Stable per bot and candidate: a resend after a lost reply is the same score.
  std::string ScoreId(const std::string& candidate) const {
    std::string id = report_->name + "-" + candidate;
    for (char& ch : id)
      if (ch == ' ') ch = '-';
    return id;
  }

  const BotOptions& options_;
  std::string token_;
  SimulatedEvaluator evaluator_;
  BotReport* report_;
  std::unique_ptr<ProtocolClient> client_;
  std::string session_;
  std::map<std::string, std::vector<std::vector<std::int64_t>>> genomes_;  ///< postures per candidate
  std::set<int> generations_;
  bool over_ = false;
};

}  // namespace

Result<std::vector<BotReport>> RunBots(const BotOptions& options) {
  std::vector<std::string> tokens = options.evaluator_tokens;
  std::vector<BotReport> reports;
  if (tokens.empty()) {
    if (options.count < 1 || options.count > 1000)
      return Error{"count", "must be from 1 to 1000"};
    ProtocolClient::Options o;
    o.url = options.url;
    o.token = options.operator_token;
    o.client_name = "odori bots (operator)";
    ODORI_ASSIGN_OR_RETURN(op, ProtocolClient::Connect(o));
    if (op->welcome().value("role", "") != "operator")
      return Error{"token", "is not the operator's: only an operator can invite the bots"};
    for (int i = 0; i < options.count; ++i) {
      const std::string name = "bot " + std::to_string(i + 1);
      ODORI_ASSIGN_OR_RETURN(invite, op->Request("invite.create", {{"session", options.session},
                                                                    {"name", name}}));
      tokens.push_back(invite["token"].get<std::string>());
      BotReport report;
      report.name = name;
      report.evaluator = invite["invite"].get<std::string>();
      reports.push_back(report);
    }
    op->Close();
  } else {
    for (std::size_t i = 0; i < tokens.size(); ++i) {
      BotReport report;
      report.name = "bot " + std::to_string(i + 1);
      reports.push_back(report);
    }
  }
  std::vector<SimulatedEvaluator> panel = SimulatedPanel(
      static_cast<int>(tokens.size()), options.seed, options.profile, options.bias_spread,
      options.coordinates);
  std::vector<std::thread> threads;
  std::vector<std::unique_ptr<Bot>> bots;
  for (std::size_t i = 0; i < tokens.size(); ++i)
    bots.push_back(std::make_unique<Bot>(options, tokens[i], panel[i], &reports[i]));
  for (std::size_t i = 0; i < bots.size(); ++i)
    if (auto joined = bots[i]->Join(); !joined.ok()) reports[i].error = joined.error().ToString();
  for (std::size_t i = 0; i < bots.size(); ++i)
    if (reports[i].error.empty()) threads.emplace_back([&bot = bots[i]] { bot->Run(); });
  for (std::thread& t : threads) t.join();
  return reports;
}

}  // namespace odori::bots

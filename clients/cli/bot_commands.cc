// `odori bots`: a panel of simulated evaluators that join a session over the protocol and
// score it to the end; prints what each did as JSON.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "clients/bots/bot_panel.h"
#include "clients/bots/space_coordinates.h"
#include "clients/cli/commands.h"
#include "server/space/sqlite_store.h"

namespace odori::client {
namespace {

// The elements of the space the session evolves, from the server's database (read only), so
// that the bots judge postures by their joint values: retention by closeness to what dancers
// showed. `space` may be empty when the database holds one space.
Result<std::shared_ptr<const bots::ElementCoordinates>> CoordinatesFrom(const std::string& db,
                                                                        std::string space) {
  if (!std::filesystem::exists(db)) return Error{"--db", "no database at " + db};
  ODORI_ASSIGN_OR_RETURN(store, space::OpenSqliteStore(std::filesystem::path(db)));
  if (space.empty()) {
    ODORI_ASSIGN_OR_RETURN(names, store->ListSpaces());
    if (names.size() != 1)
      return Error{"--space", names.empty() ? "the database " + db + " holds no space"
                                            : "the database holds " + std::to_string(names.size()) +
                                                  " spaces: name one"};
    space = names.front();
  }
  ODORI_ASSIGN_OR_RETURN(loaded, store->LoadSpace(space));
  return bots::CoordinatesOf(loaded);
}

}  // namespace

void AddBotCommands(CLI::App& app, Action* action) {
  auto o = std::make_shared<bots::BotOptions>();
  auto think_ms = std::make_shared<int>(0);
  auto db = std::make_shared<std::string>();
  auto space = std::make_shared<std::string>();
  if (const char* v = std::getenv("ODORI_URL"); v && *v) o->url = v;
  if (const char* v = std::getenv("ODORI_OPERATOR_TOKEN"); v && *v) o->operator_token = v;
  CLI::App* cmd = app.add_subcommand(
      "bots", "simulated evaluators that join a session and score it to the end");
  cmd->add_option("--url", o->url, "the server's WebSocket (default $ODORI_URL, then ws://127.0.0.1:8080/ws)");
  cmd->add_option("--session", o->session, "the session to join (the bots are invited to it)");
  cmd->add_option("--token", o->operator_token, "the operator's token, to invite them (default $ODORI_OPERATOR_TOKEN)");
  cmd->add_option("--invitation", o->evaluator_tokens, "use these invitation tokens instead (repeatable)");
  cmd->add_option("--count", o->count, "how many bots to invite")->check(CLI::Range(1, 1000));
  cmd->add_option("--seed", o->seed, "the panel's taste and each bot's noise follow from it");
  cmd->add_option("--agreement", o->profile.agreement, "weight of the shared taste in [0, 1]")->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--noise", o->profile.noise, "a score's standard deviation, as a fraction of the range")->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--fatigue", o->profile.fatigue, "how much the noise grows with each rating")->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--bias-spread", o->bias_spread, "biases spread evenly over [-x, x]")->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--think-ms", *think_ms, "pause before each score")->check(CLI::Range(0, 600000));
  cmd->add_option("--db", *db, "the server's SQLite file: the bots then judge postures by their joint values (retention by closeness to the learned elements)");
  cmd->add_option("--space", *space, "with --db: the session's space (default: the database's only one)");
  cmd->callback([o, think_ms, db, space, action] {
    *action = [o, think_ms, db, space] {
      o->think = std::chrono::milliseconds(*think_ms);
      if (o->evaluator_tokens.empty() && o->session.empty()) {
        std::fprintf(stderr, "odori: error: --session: name the session to join (or pass --invitation tokens)\n");
        return 2;
      }
      if (!db->empty()) {
        auto coordinates = CoordinatesFrom(*db, *space);
        if (!coordinates.ok()) {
          std::fprintf(stderr, "odori: error: %s\n", coordinates.error().ToString().c_str());
          return 2;
        }
        o->coordinates = std::move(*coordinates);
      } else if (!space->empty()) {
        std::fprintf(stderr, "odori: error: --space: needs --db, the database to read it from\n");
        return 2;
      }
      auto reports = bots::RunBots(*o);
      if (!reports.ok()) {
        std::fprintf(stderr, "odori: error: %s\n", reports.error().ToString().c_str());
        return 1;
      }
      nlohmann::json out = nlohmann::json::array();
      int failed = 0, scores = 0;
      for (const bots::BotReport& r : *reports) {
        out.push_back({{"bot", r.name}, {"evaluator", r.evaluator}, {"scores", r.scores},
                       {"generations", r.generations}, {"error", r.error.empty() ? nlohmann::json() : nlohmann::json(r.error)}});
        failed += r.error.empty() ? 0 : 1;
        scores += r.scores;
      }
      std::cout << nlohmann::json{{"session", o->session}, {"bots", out}, {"scores", scores}}.dump(2) << "\n";
      for (const bots::BotReport& r : *reports)
        if (!r.error.empty()) std::fprintf(stderr, "odori: %s stopped: %s\n", r.name.c_str(), r.error.c_str());
      return failed ? 1 : 0;
    };
  });
}

}  // namespace odori::client

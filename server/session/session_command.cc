#include "server/session/session_command.h"

#include <nlohmann/json.hpp>

#include "common/json_writer.h"

namespace odori::session {
namespace {

using nlohmann::json;

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

// [[criterion, score], ...], in the order sent (the engine compares score lists as sent).
void WriteScores(JsonWriter& w, const std::vector<std::pair<std::string, int>>& scores) {
  w.BeginArray();
  for (const auto& [name, value] : scores) w.BeginArray().String(name).Int(value).EndArray();
  w.EndArray();
}

Result<std::vector<std::pair<std::string, int>>> ScoresOf(const json& j) {
  if (!j.is_array()) return Error{"scores", "are not a list of [criterion, score] pairs"};
  std::vector<std::pair<std::string, int>> out;
  for (const json& p : j) {
    if (!p.is_array() || p.size() != 2 || !p[0].is_string() || !p[1].is_number_integer())
      return Error{"scores", "hold something that is not a [criterion, score] pair: " + p.dump()};
    out.emplace_back(p[0].get<std::string>(), p[1].get<int>());
  }
  return out;
}

}  // namespace

std::string CommandToJson(const Command& command) {
  return std::visit(
      Overloaded{
          [](const StartCommand&) {
            return json{{"op", "start"}}.dump();
          },
          [](const PauseCommand&) {
            return json{{"op", "pause"}}.dump();
          },
          [](const ResumeCommand&) {
            return json{{"op", "resume"}}.dump();
          },
          [](const CloseCommand&) {
            return json{{"op", "close"}}.dump();
          },
          [](const JoinCommand& c) {
            return json{{"op", "join"}, {"evaluator", c.evaluator}}.dump();
          },
          [](const RevokeCommand& c) {
            return json{{"op", "revoke"}, {"evaluator", c.evaluator}}.dump();
          },
          [](const ScoreCommand& c) {
            // The one journaled per score: written directly, the same text as dump() gives.
            JsonWriter w;
            w.BeginObject()
                .Key("candidate").String(c.score.candidate)
                .Key("comment").String(c.score.comment)
                .Key("evaluator").String(c.evaluator)
                .Key("op").String("score");
            // Only on revisions: journals written before them read back the same.
            if (!c.score.revises.empty()) w.Key("revises").String(c.score.revises);
            w.Key("score_id").String(c.score.score_id)
                .Key("scores");
            WriteScores(w, c.score.scores);
            return w.EndObject().Take();
          },
          [](const RoutinesCheckedCommand& c) {
            json checks = json::array();
            for (const RoutineCheck& k : c.checks) {
              json check{
                  {"candidate", k.candidate}, {"fell", k.fell}, {"at", k.at}, {"reason", k.reason}};
              // Only when measured: journals written before them read back the same.
              if (k.beat_alignment) check["beat_alignment"] = *k.beat_alignment;
              if (k.foot_skating) check["foot_skating"] = *k.foot_skating;
              checks.push_back(std::move(check));
            }
            return json{{"op", "routines_checked"},
                        {"generation", c.generation},
                        {"checks", checks}}
                .dump();
          },
          [](const MachineLearnedCommand& c) {
            return json{{"op", "machine_learned"}, {"generation", c.generation}}.dump();
          },
      },
      command);
}

Result<Command> CommandFromJson(const std::string& text) {
  const json j = json::parse(text, nullptr, false);
  if (!j.is_object() || !j.contains("op") || !j["op"].is_string())
    return Error{"journal command", "is not an object with an op: " + text};
  const std::string op = j["op"];
  try {
    if (op == "start") return Command{StartCommand{}};
    if (op == "pause") return Command{PauseCommand{}};
    if (op == "resume") return Command{ResumeCommand{}};
    if (op == "close") return Command{CloseCommand{}};
    if (op == "join") return Command{JoinCommand{j.at("evaluator").get<std::string>()}};
    if (op == "revoke") return Command{RevokeCommand{j.at("evaluator").get<std::string>()}};
    if (op == "score") {
      ScoreCommand c;
      c.evaluator = j.at("evaluator").get<std::string>();
      c.score.session = "";
      c.score.candidate = j.at("candidate").get<std::string>();
      c.score.score_id = j.at("score_id").get<std::string>();
      c.score.comment = j.at("comment").get<std::string>();
      c.score.revises = j.value("revises", std::string());
      auto scores = ScoresOf(j.at("scores"));
      if (!scores.ok()) return Error{"journal command score", scores.error().message};
      c.score.scores = std::move(*scores);
      return Command{std::move(c)};
    }
    if (op == "routines_checked") {
      RoutinesCheckedCommand c;
      c.generation = j.at("generation").get<int>();
      for (const json& k : j.at("checks")) {
        RoutineCheck check{k.at("candidate").get<std::string>(),
                           k.at("fell").get<bool>(),
                           k.at("at").get<double>(),
                           k.at("reason").get<std::string>(),
                           {},
                           {}};
        if (k.contains("beat_alignment"))
          check.beat_alignment = k.at("beat_alignment").get<double>();
        if (k.contains("foot_skating")) check.foot_skating = k.at("foot_skating").get<double>();
        c.checks.push_back(std::move(check));
      }
      return Command{std::move(c)};
    }
    if (op == "machine_learned")
      return Command{MachineLearnedCommand{j.at("generation").get<int>(), nullptr}};
  } catch (const json::exception& e) {
    return Error{"journal command " + op, std::string("is unreadable: ") + e.what()};
  }
  return Error{"journal command", "unknown op '" + op + "'"};
}

std::variant<std::vector<SessionEvent>, Refusal> Apply(SessionEngine& engine,
                                                       const Command& command) {
  return std::visit(Overloaded{
                        [&](const StartCommand&) { return engine.Start(); },
                        [&](const PauseCommand&) { return engine.Pause(); },
                        [&](const ResumeCommand&) { return engine.Resume(); },
                        [&](const CloseCommand&) { return engine.Close(); },
                        [&](const JoinCommand& c) { return engine.Join(c.evaluator); },
                        [&](const RevokeCommand& c) { return engine.Revoke(c.evaluator); },
                        [&](const ScoreCommand& c) { return engine.Score(c.evaluator, c.score); },
                        [&](const RoutinesCheckedCommand& c) {
                          return engine.RoutinesChecked(c.generation, c.checks);
                        },
                        [&](const MachineLearnedCommand& c) {
                          return engine.MachineLearned(c.generation, c.lesson);
                        },
                    },
                    command);
}

std::string ConfigToJson(const SessionConfig& c) {
  json criteria = json::array();
  for (const protocol::Criterion& k : c.criteria)
    criteria.push_back({{"name", k.name}, {"min", k.min}, {"max", k.max}});
  json out{{"limbs", c.limbs}, {"population", c.population}, {"generations", c.generations},
              {"seed", c.seed},   {"criteria", criteria},       {"panel", c.panel},
              {"base", c.base},   {"below_id", c.below_id}, {"practice", c.practice},
              {"balance_check", c.balance_check},
              {"reference", c.reference},
              {"repeats", c.repeats},
              {"machine", {{"enabled", c.machine.enabled},
                           {"threshold", c.machine.threshold},
                           {"min_share", c.machine.min_share},
                           {"pool", c.machine.pool},
                           {"ahead", c.machine.ahead},
                           {"wait_for_learning", c.machine.wait_for_learning},
                           {"trust", c.machine.trust_like_a_rater ? "like_a_rater" : "threshold"}}}};
  if (c.machine.vary_when_indistinct)
    out["machine"]["indistinct"] = c.machine.distinct_floor ? "vary_and_floor" : "vary";
  if (c.machine.trust_items > 0) out["machine"]["trust_items"] = c.machine.trust_items;
  if (c.machine.elite_by_people) out["machine"]["elite"] = "people";
  if (c.machine.screen > 0) out["machine"]["screen"] = c.machine.screen;
  if (c.machine.trust_on_fitness) out["machine"]["trust_on"] = "fitness";
  if (c.machine.vary_first) out["machine"]["vary_first"] = true;
  if (c.machine.full_when_trusted) out["machine"]["full_when_trusted"] = true;
  if (c.routines.enabled) {
    const RoutineRoundsConfig& r = c.routines;
    out["routines"] = {{"length", r.length},
                       {"tau", r.tau},
                       {"alpha", r.alpha},
                       {"gamma", r.gamma},
                       {"step", r.step},
                       {"smoothness", r.smoothness},
                       {"warmup", r.warmup},
                       {"check", r.check},
                       {"fall_penalty", r.fall_penalty},
                       {"show_as_checked", r.show_as_checked},
                       {"repeat_cost", r.repeat_cost},
                       {"repeat_window", r.repeat_window}};
    if (!r.music.empty()) {
      out["routines"]["music"] = r.music;
      out["routines"]["beats"] = r.beats;
    }
  }
  return out.dump();
}

Result<SessionConfig> ConfigFromJson(const std::string& text) {
  const json j = json::parse(text, nullptr, false);
  if (!j.is_object()) return Error{"session config", "is not a JSON object"};
  try {
    SessionConfig c;
    c.limbs = j.at("limbs").get<std::vector<int>>();
    c.population = j.at("population").get<int>();
    c.generations = j.at("generations").get<int>();
    c.seed = j.at("seed").get<std::uint64_t>();
    for (const json& k : j.at("criteria"))
      c.criteria.push_back(
          {k.at("name").get<std::string>(), k.at("min").get<int>(), k.at("max").get<int>()});
    c.panel = j.at("panel").get<int>();
    c.base = j.at("base").get<space::PostureId>();
    c.below_id = j.at("below_id").get<std::int64_t>();
    c.practice = j.value("practice", 0);  // journals written before practice rounds existed
    c.balance_check = j.value("balance_check", false);  // or before the balance screen
    c.reference = j.value("reference", false);          // or before hidden items
    c.repeats = j.value("repeats", 0);
    if (j.contains("machine")) {  // or before the machine evaluator
      const json& m = j.at("machine");
      c.machine.enabled = m.at("enabled").get<bool>();
      c.machine.threshold = m.at("threshold").get<double>();
      c.machine.min_share = m.at("min_share").get<double>();
      c.machine.pool = m.value("pool", 1);  // or before the machine chose from a pool
      c.machine.ahead = m.value("ahead", 0);  // or before it bred ahead
      c.machine.wait_for_learning = m.value("wait_for_learning", false);  // or learned at once
      c.machine.trust_like_a_rater = m.value("trust", "threshold") == "like_a_rater";
      const std::string indistinct = m.value("indistinct", "");  // absent: journaled before
      c.machine.vary_when_indistinct = indistinct == "vary" || indistinct == "vary_and_floor";
      c.machine.distinct_floor = indistinct == "vary_and_floor";
      c.machine.trust_items = m.value("trust_items", 0);             // or pooled six generations
      c.machine.elite_by_people = m.value("elite", "") == "people";  // or the fittest scored
      c.machine.screen = m.value("screen", 0);  // or far children shown as bred
      c.machine.trust_on_fitness = m.value("trust_on", "") == "fitness";  // or on each criterion
      c.machine.vary_first = m.value("vary_first", false);  // or the first bred shown in full
      c.machine.full_when_trusted = m.value("full_when_trusted", false);  // or always half
    }
    if (j.contains("routines")) {  // or before routine sessions
      const json& r = j.at("routines");
      c.routines.enabled = true;
      c.routines.length = r.at("length").get<int>();
      c.routines.tau = r.at("tau").get<double>();
      c.routines.alpha = r.at("alpha").get<double>();
      c.routines.gamma = r.at("gamma").get<double>();
      c.routines.step = r.at("step").get<double>();
      c.routines.smoothness = r.at("smoothness").get<double>();
      c.routines.warmup = r.at("warmup").get<int>();
      c.routines.check = r.value("check", false);  // or before routines were danced first
      c.routines.fall_penalty = r.value("fall_penalty", 1.0);
      c.routines.show_as_checked = r.value("show_as_checked", false);  // or shown all at once
      c.routines.repeat_cost = r.value("repeat_cost", 0.0);  // or before repeat costs
      c.routines.repeat_window = r.value("repeat_window", 4);
      c.routines.music = r.value("music", "");  // or before routines on music
      c.routines.beats = r.value("beats", std::vector<double>{});
    }
    return c;
  } catch (const json::exception& e) {
    return Error{"session config", std::string("is unreadable: ") + e.what()};
  }
}

}  // namespace odori::session

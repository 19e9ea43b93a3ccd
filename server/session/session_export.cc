#include "server/session/session_export.h"

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string_view>

namespace odori::session {
namespace {

using nlohmann::json;

json AgreementJson(const AgreementStatistics& s) {
  auto maybe = [](const std::optional<double>& x) { return x ? json(*x) : json(nullptr); };
  return {{"alpha", maybe(s.alpha)},
          {"alpha_ordinal", maybe(s.alpha_ordinal)},
          {"icc_single", maybe(s.icc_single)},
          {"icc_average", maybe(s.icc_average)},
          {"icc_candidates", s.icc_candidates}};
}

// RFC 4180: a field with a comma, a quote or a line break is quoted, its quotes doubled.
std::string Quoted(const std::string& field, bool always = false) {
  if (!always && field.find_first_of(",\"\n\r") == std::string::npos) return field;
  std::string out = "\"";
  for (char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

// A text cell. One that starts as a formula would (=, +, -, @, a tab or a carriage return) is
// written with an apostrophe before it and quoted, so that a spreadsheet opening the export
// shows it as text instead of running it (CSV injection). One that starts with an apostrophe
// gets another, so that readers undo it exactly (docs/FORMATS.md).
std::string TextCell(const std::string& field) {
  constexpr std::string_view kFormulaStarts = "=+-@\t\r'";
  if (!field.empty() && kFormulaStarts.find(field.front()) != std::string_view::npos)
    return Quoted("'" + field, true);
  return Quoted(field);
}

// Candidates of every finished generation in creation order ("g1c10" after "g1c9").
std::vector<const CandidateResult*> InCreationOrder(const std::vector<CandidateResult>& results) {
  std::vector<const CandidateResult*> out;
  for (const CandidateResult& r : results) out.push_back(&r);
  auto index = [](const std::string& id) { return std::stoi(id.substr(id.find('c') + 1)); };
  std::sort(out.begin(), out.end(), [&](const CandidateResult* a, const CandidateResult* b) {
    return index(a->candidate) < index(b->candidate);
  });
  return out;
}

// Every revised score, each with all its versions in the order they came: which was sent when,
// and which one counts (the latest). Scores never revised are not listed: scores.csv has them.
json RevisionsJson(const StoredSession& stored) {
  struct Version {
    const ScoreCommand* score;
    const std::string* at;
  };
  // Versions chain by score_id; a chain is named by its evaluator and its first score_id.
  std::map<std::pair<std::string, std::string>, std::string> first_of;  // (evaluator, id) -> first
  std::map<std::pair<std::string, std::string>, std::vector<Version>> chains;
  for (const JournalEntry& e : stored.commands) {
    const auto* score = std::get_if<ScoreCommand>(&e.command);
    if (!score) continue;
    const std::string& evaluator = score->evaluator;
    std::string first = score->score.score_id;
    if (auto it = first_of.find({evaluator, score->score.revises});
        !score->score.revises.empty() && it != first_of.end())
      first = it->second;
    first_of[{evaluator, score->score.score_id}] = first;
    chains[{evaluator, first}].push_back({score, &e.at});
  }
  json out = json::array();
  for (const auto& [key, versions] : chains) {
    if (versions.size() < 2) continue;
    json list = json::array();
    for (std::size_t v = 0; v < versions.size(); ++v) {
      const protocol::ScoreSubmit& s = versions[v].score->score;
      json values = json::object();
      for (const auto& [name, value] : s.scores) values[name] = value;
      list.push_back({{"score_id", s.score_id},
                      {"scores", values},
                      {"comment", s.comment},
                      {"stored_at", *versions[v].at},
                      {"counts", v + 1 == versions.size()}});
    }
    const std::string& candidate = versions.front().score->score.candidate;
    out.push_back({{"evaluator", key.first},
                   {"candidate", candidate},
                   {"generation", GenerationOfCandidate(candidate).value_or(-1)},
                   {"versions", list}});
  }
  return out;
}

}  // namespace

std::string ScoresCsv(const std::vector<protocol::Criterion>& criteria,
                      const std::vector<RawScore>& scores,
                      const std::vector<Invitation>& invitations) {
  std::map<std::string, std::string> names;
  for (const Invitation& i : invitations) names[i.id] = i.name;
  // A version some later score revised is kept, and does not count.
  std::set<std::pair<std::string, std::string>> revised;  // (evaluator, score_id)
  for (const RawScore& s : scores)
    if (!s.revises.empty()) revised.emplace(s.evaluator, s.revises);
  std::string out = "generation,candidate,evaluator,evaluator_name,score_id";
  for (const protocol::Criterion& c : criteria) out += "," + TextCell(c.name);
  out += ",comment,stored_at,revises,latest\n";
  for (const RawScore& s : scores) {
    out += std::to_string(s.generation) + "," + TextCell(s.candidate) + "," +
           TextCell(s.evaluator) + "," + TextCell(names[s.evaluator]) + "," + TextCell(s.score_id);
    for (const protocol::Criterion& c : criteria) {
      auto it = std::find_if(s.scores.begin(), s.scores.end(),
                             [&](const auto& p) { return p.first == c.name; });
      out += "," + (it == s.scores.end() ? std::string() : std::to_string(it->second));
    }
    out += "," + TextCell(s.comment) + "," + TextCell(s.at) + "," + TextCell(s.revises) + "," +
           (revised.count({s.evaluator, s.score_id}) ? "0" : "1") + "\n";
  }
  return out;
}

std::string ReportJson(const StoredSession& stored, const SessionEngine& engine) {
  json criteria = json::array();
  for (const protocol::Criterion& c : engine.criteria())
    criteria.push_back({{"name", c.name}, {"min", c.min}, {"max", c.max}});
  json generations = json::array();
  for (std::size_t g = 0; g < engine.history().size(); ++g) {
    json candidates = json::array();
    for (const CandidateResult* r : InCreationOrder(engine.history()[g])) {
      json per = json::object();
      for (std::size_t c = 0; c < engine.criteria().size(); ++c)
        per[engine.criteria()[c].name] = {{"final", r->criteria[c].final},
                                          {"count", r->criteria[c].count},
                                          {"spread", r->criteria[c].spread}};
      json candidate{{"candidate", r->candidate},
                     {engine.routine_rounds() ? "postures" : "elements", r->genome},
                     {"criteria", per},
                     {"fitness", r->fitness}};
      // A routine's fit to its rhythm, measured in physics: beside the panel's scores.
      if (auto it = engine.rhythms().find(r->candidate); it != engine.rhythms().end()) {
        if (it->second.beat_alignment) candidate["beat_alignment"] = *it->second.beat_alignment;
        if (it->second.foot_skating) candidate["foot_skating"] = *it->second.foot_skating;
      }
      candidates.push_back(std::move(candidate));
    }
    const CandidateResult& best = engine.history()[g].front();
    generations.push_back({{"generation", g},
                           {"best", {{"candidate", best.candidate}, {"fitness", best.fitness}}},
                           {"candidates", candidates}});
  }
  json limbs = json::array();
  for (const LimbScores& l : NewElementScores(engine)) {
    json mean = json::object();
    for (std::size_t c = 0; c < l.mean.size(); ++c) mean[engine.criteria()[c].name] = l.mean[c];
    limbs.push_back({{"limb", l.limb},
                     {"title", l.title},
                     {"candidates", l.candidates},
                     {"human_ratings", l.human_ratings},
                     {"machine_candidates", l.machine_candidates},
                     {"mean", mean}});
  }
  json agreement = json::object();
  for (std::size_t c = 0; c < engine.criteria().size(); ++c)
    agreement[engine.criteria()[c].name] = AgreementJson(AgreementOf(SessionRatings(engine, c)));
  const SessionConfig& config = engine.config();
  return json{{"session", stored.id},
              {"new_elements", limbs},
              {"panel_agreement", agreement},
              {"space", stored.space},
              {"created_at", stored.created_at},
              {"phase", PhaseName(engine.phase())},
              {"seed", config.seed},
              {"population", config.population},
              {"generations_planned", config.generations},
              {"panel", engine.panel()},
              {"revoked", engine.revoked()},
              {"criteria", criteria},
              {"revisions", RevisionsJson(stored)},
              {"commands", stored.commands.size()},
              {"final_digest", DigestText(engine.Digest())},
              {"generations", generations}}
      .dump(2);
}

AgreementStatistics AgreementOf(const RatingTable& ratings) {
  AgreementStatistics s;
  s.alpha = KrippendorffAlpha(ratings, AlphaMetric::kInterval);
  s.alpha_ordinal = KrippendorffAlpha(ratings, AlphaMetric::kOrdinal);
  if (auto icc = IntraclassCorrelationOfCompleteRows(ratings)) {
    s.icc_single = icc->icc.single;
    s.icc_average = icc->icc.average;
    s.icc_candidates = icc->targets;
  }
  return s;
}

RatingTable SessionRatings(const SessionEngine& engine, std::size_t criterion) {
  RatingTable all;
  for (int g = 0; g <= engine.generation(); ++g) {
    RatingTable t = engine.Ratings(g, criterion);
    all.insert(all.end(), std::make_move_iterator(t.begin()), std::make_move_iterator(t.end()));
  }
  return all;
}

std::vector<LimbScores> NewElementScores(const SessionEngine& engine) {
  const space::DanceSpace& space = engine.space();
  std::vector<LimbScores> out;
  for (int l : engine.config().limbs) {
    const space::Limb& limb = space.limbs()[static_cast<std::size_t>(l)];
    const space::ElementTable& table = space.elements(l);
    LimbScores s{limb.name, limb.title, 0, 0, 0, {}};
    std::vector<double> sum(engine.criteria().size(), 0.0);
    for (const auto& generation : engine.history())
      for (const CandidateResult& r : generation) {
        const std::int64_t row = table.FindRow(r.genome[static_cast<std::size_t>(l)]);
        if (row < 0 || table.origin(static_cast<std::size_t>(row)) != space::Origin::kImagined)
          continue;
        if (r.machine) {
          ++s.machine_candidates;
          continue;
        }
        ++s.candidates;
        s.human_ratings += r.criteria.front().count;  // a score rates every criterion at once
        for (std::size_t c = 0; c < sum.size(); ++c) sum[c] += r.criteria[c].final;
      }
    if (s.candidates > 0)
      for (double x : sum) s.mean.push_back(x / s.candidates);
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<CriterionSeries> ScoreSeries(const SessionEngine& engine) {
  std::vector<CriterionSeries> out;
  for (const protocol::Criterion& c : engine.criteria()) out.push_back({c.name, {}, {}});
  double x = 0.0;
  for (const auto& generation : engine.history())
    for (const CandidateResult* r : InCreationOrder(generation)) {
      x += 1.0;
      for (std::size_t c = 0; c < out.size(); ++c) {
        out[c].x.push_back(x);
        out[c].y.push_back(r->criteria[c].final);
      }
    }
  return out;
}

}  // namespace odori::session

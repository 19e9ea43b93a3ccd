#include "server/service/session_views.h"

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "server/service/candidate_images.h"
#include "server/session/panel_agreement.h"
#include "server/session/session_command.h"
#include "server/session/session_export.h"

namespace odori::service {
namespace {

using nlohmann::json;

json Maybe(const std::optional<double>& x) { return x ? json(*x) : json(nullptr); }

// The agreement statistics of one table of ratings, null while undefined (fewer than two
// evaluators on a candidate, or no spread at all).
json AgreementOf(const session::RatingTable& t) {
  const session::AgreementStatistics s = session::AgreementOf(t);
  return {{"alpha", Maybe(s.alpha)},
          {"alpha_ordinal", Maybe(s.alpha_ordinal)},
          {"icc_single", Maybe(s.icc_single)},
          {"icc_average", Maybe(s.icc_average)},
          {"icc_candidates", s.icc_candidates}};
}

// The panel's agreement per generation and criterion (alpha keeps its plain interval value for
// the charts; `statistics` has all of them).
json AgreementJson(const session::SessionEngine& e) {
  json agreement = json::array();
  for (int g = 0; g <= e.generation(); ++g) {
    json alpha = json::object(), statistics = json::object();
    for (std::size_t c = 0; c < e.criteria().size(); ++c) {
      const json s = AgreementOf(e.Ratings(g, c));
      alpha[e.criteria()[c].name] = s["alpha"];
      statistics[e.criteria()[c].name] = s;
    }
    agreement.push_back({{"generation", g}, {"alpha", alpha}, {"statistics", statistics}});
  }
  return agreement;
}

// The same over the whole session: every generation's candidates as rows of one table.
json SessionAgreementJson(const session::SessionEngine& e) {
  json out = json::object();
  for (std::size_t c = 0; c < e.criteria().size(); ++c)
    out[e.criteria()[c].name] = AgreementOf(session::SessionRatings(e, c));
  return out;
}

// What the machine evaluator did, generation by generation: whether it was trusted to score
// alone, how the candidates were shared out, and how well it predicted the panel.
json MachineJson(const session::SessionEngine& e) {
  json generations = json::array();
  for (const session::MachineGeneration& m : e.machine_log()) {
    generations.push_back({{"generation", m.generation},
                           {"trusted", m.trusted},
                           {"share", m.share},
                           {"human", m.human},
                           {"machine", m.machine},
                           {"agreement", Maybe(m.agreement)},
                           {"rmse", Maybe(m.rmse)},
                           {"held_out", m.held_out}});
    if (e.config().machine.trust_like_a_rater)
      generations.back().update(session::TrustMeasuresJson(m, e.config().machine));
    if (e.config().machine.vary_when_indistinct) generations.back()["varied"] = m.varied;
  }
  std::size_t ratings = 0;
  for (const std::string& evaluator : e.panel()) ratings += e.ScoresBy(evaluator);
  json out{{"trust", e.config().machine.trust_like_a_rater ? "like_a_rater" : "threshold"},
           {"threshold", e.config().machine.threshold},
           {"min_share", e.config().machine.min_share},
           {"pool", e.config().machine.pool},
           {"ahead", e.config().machine.ahead},
           {"learning", e.learning()},
           {"human_ratings", ratings},
           {"generations", generations}};
  if (e.config().machine.vary_when_indistinct)
    out["indistinct"] = e.config().machine.distinct_floor ? "vary_and_floor" : "vary";
  if (e.config().machine.trust_items > 0) out["trust_items"] = e.config().machine.trust_items;
  if (e.config().machine.elite_by_people) out["elite"] = "people";
  if (e.config().machine.screen > 0) out["screen"] = e.config().machine.screen;
  if (e.config().machine.trust_on_fitness) out["trust_on"] = "fitness";
  if (e.config().machine.vary_first) out["vary_first"] = true;
  if (e.config().machine.full_when_trusted) out["full_when_trusted"] = true;
  return out;
}

// Each evaluator of the panel: its name, how far it is in this generation, its scores in all.
json EvaluatorsJson(const LiveSession& s, const Invitations& invitations) {
  const std::map<std::string, std::string> names = invitations.NamesIn(s.id);
  const session::SessionEngine& e = *s.engine;
  json evaluators = json::array();
  for (const std::string& evaluator : e.panel()) {
    const auto order = e.OrderOf(evaluator);
    const auto name = names.find(evaluator);
    evaluators.push_back({{"evaluator", evaluator},
                          {"name", name == names.end() ? "" : name->second},
                          {"revoked", invitations.IsRevoked(evaluator)},
                          {"done", e.DoneBy(evaluator)},
                          {"of", order ? order->size() : 0},
                          {"scores", e.ScoresBy(evaluator)}});
    // A revoked evaluator's scores from this generation on stay in the record, uncounted.
    if (auto revoked = e.revoked().find(evaluator); revoked != e.revoked().end())
      evaluators.back()["not_counted_from"] = revoked->second;
    if (e.config().reference || e.config().repeats > 0) {
      const session::EvaluatorChecks c = e.ChecksOf(evaluator);
      evaluators.back()["checks"] = {{"reference_shown", c.reference_shown},
                                     {"reference_low", c.reference_low},
                                     {"repeats", c.repeats},
                                     {"repeat_difference", c.repeat_difference},
                                     {"flags", c.flags}};
    }
  }
  return evaluators;
}

// A posture candidate made of imagined elements also names the picture of the learned
// elements they came from ("basic feature retention" is judged against them too).
void AddParentImage(const LiveSession& s, const std::string& candidate, json* out) {
  if (s.engine->routine_rounds()) return;
  const session::Genome* genome = s.engine->GenomeOf(candidate);
  if (genome && LearnedParents(*s.space->space, *genome))
    (*out)["parent_image"] = ImageUrl(s.id, "parent-" + candidate, CandidateMedia::kPicture);
}

// Evaluators invited (and not revoked) who have not joined yet: the server keeps the list, so
// that every operator's dashboard shows it.
json InvitedJson(const LiveSession& s, const Invitations& invitations) {
  const std::vector<std::string>& panel = s.engine->panel();
  json invited = json::array();
  for (const session::Invitation* i : invitations.OpenIn(s.id))
    if (std::find(panel.begin(), panel.end(), i->id) == panel.end())
      invited.push_back({{"invite", i->id}, {"name", i->name}, {"invited_at", i->created_at}});
  return invited;
}

}  // namespace

std::string SessionJson(const LiveSession& s, const Principal& who,
                        const Invitations& invitations) {
  const session::SessionEngine& e = *s.engine;
  const space::DanceSpace& ds = *s.space->space;
  const bool routines = e.routine_rounds() != nullptr;
  const CandidateMedia media = MediaOf(e.config());
  json criteria = json::array();
  for (const protocol::Criterion& c : e.criteria()) {
    criteria.push_back({{"name", c.name}, {"min", c.min}, {"max", c.max}});
    if (!c.description.empty()) criteria.back()["description"] = c.description;
  }
  json limbs = json::array();
  for (int l : e.config().limbs) limbs.push_back(ds.limbs()[static_cast<std::size_t>(l)].name);
  json out{{"session", s.id},
           {"space", s.space_name},
           {"phase", session::PhaseName(e.phase())},
           {"generation", e.generation()},
           {"generations", e.config().generations},
           {"population", e.config().population},
           {"limbs", limbs},
           {"criteria", criteria},
           {"seed", e.config().seed},
           {"base", e.config().base},
           {"views", e.routine_rounds() ? json{"motion"} : json{"three-quarter", "front", "side"}},
           {"last_seq", s.durable_seq}};
  // A checked routine session's routines still being danced in physics: nobody sees them yet.
  if (e.routine_rounds() && e.config().routines.check) {
    out["checking"] = e.Unchecked().size();
    out["fallen"] = e.fallen();
  }
  json practice = json::array();
  int k = 0;
  for (const space::Posture* p : PracticePostures(ds, e.config()))
    practice.push_back(
        {{"item", p->id}, {"image", ImageUrl(s.id, "practice-" + std::to_string(++k), media)}});
  out["practice"] = practice;
  // What "basic feature retention" is judged against, drawn like the candidates.
  if (!routines) out["base_image"] = ImageUrl(s.id, "base", CandidateMedia::kPicture);
  json candidates = json::array();
  if (who.role == Role::kEvaluator) {
    // Its own candidates, in its own order, and which it has scored: with the score as it
    // stands, so that the page can show it again and send a revision of it.
    if (auto order = e.OrderOf(who.evaluator))
      for (const std::string& c : *order) {
        const session::StoredScore* score = e.ScoreOf(who.evaluator, c);
        candidates.push_back({{"candidate", c},
                              {"image", ImageUrl(s.id, c, media)},
                              {"scored", score != nullptr}});
        AddParentImage(s, c, &candidates.back());
        if (!score) continue;
        json values = json::object();
        for (const auto& [name, value] : score->scores) values[name] = value;
        candidates.back()["score"] = {
            {"score_id", score->score_id}, {"scores", values}, {"comment", score->comment}};
      }
  } else {
    for (const auto& [c, genome] : e.candidates()) {
      candidates.push_back({{"candidate", c},
                            {e.routine_rounds() ? "postures" : "elements", genome},
                            {"image", ImageUrl(s.id, c, media)}});
      AddParentImage(s, c, &candidates.back());
      if (e.config().machine.enabled)
        candidates.back()["scored_by"] = e.MachineScores(c) ? "machine" : "panel";
    }
    out["panel"] = e.panel();
    if (e.config().machine.enabled) out["machine"] = MachineJson(e);
    json best = json::array();
    for (std::size_t g = 0; g < e.history().size(); ++g)
      if (!e.history()[g].empty())
        best.push_back({{"generation", g},
                        {"candidate", e.history()[g].front().candidate},
                        {"fitness", e.history()[g].front().fitness}});
    out["best"] = best;
    out["evaluators"] = EvaluatorsJson(s, invitations);
    out["invited"] = InvitedJson(s, invitations);
    out["agreement"] = AgreementJson(e);
    out["panel_agreement"] = SessionAgreementJson(e);
  }
  out["candidates"] = candidates;
  // A routine session's settings, as its journal keeps them.
  if (e.routine_rounds()) {
    out["routines"] = json::parse(session::ConfigToJson(e.config()))["routines"];
    // The song's name and how many beats were tracked in it; the journal keeps their times.
    if (out["routines"].contains("beats"))
      out["routines"]["beats"] = out["routines"]["beats"].size();
  }
  return out.dump();
}

std::string SessionListJson(const SessionHost& host) {
  json list = json::array();
  for (const auto& [id, s] : host.sessions())
    list.push_back({{"session", id},
                    {"space", s->space_name},
                    {"phase", session::PhaseName(s->engine->phase())},
                    {"generation", s->engine->generation()},
                    {"generations", s->engine->config().generations},
                    {"panel", s->engine->panel().size()},
                    {"last_seq", s->durable_seq}});
  return json{{"sessions", list}}.dump();
}

Result<std::string> SpaceListJson(LoadedSpaces& spaces) {
  ODORI_ASSIGN_OR_RETURN(names, spaces.Names());
  json list = json::array();
  for (const std::string& name : names) {
    ODORI_ASSIGN_OR_RETURN(loaded, spaces.Named(name));
    const space::DanceSpace& ds = *loaded->space;
    json limbs = json::array();
    for (std::size_t l = 0; l < ds.limbs().size(); ++l) {
      const space::Limb& limb = ds.limbs()[l];
      limbs.push_back({{"limb", limb.name},
                       {"free", limb.constraint == space::Constraint::kFree},
                       {"elements", ds.elements(static_cast<int>(l)).size()}});
    }
    json postures = json::array();
    for (const space::Posture& p : ds.postures())
      if (p.demonstration != 0) postures.push_back(p.id);
    json routines = json::array();
    for (const space::Routine& routine : ds.routines())
      routines.push_back({{"routine", routine.name},
                          {"steps", routine.steps.size()},
                          {"seconds", routine.steps.empty() ? 0.0 : routine.steps.back().time}});
    list.push_back({{"space", name},
                    {"limbs", limbs},
                    {"learned_postures", postures},
                    {"routines", routines}});
  }
  return json{{"spaces", list}}.dump();
}

}  // namespace odori::service

#include "server/session/session_engine.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <utility>

#include "common/json_writer.h"
#include "server/session/breeding.h"

namespace odori::session {
namespace {

using nlohmann::json;
using protocol::ErrorCode;

using Outcome = std::variant<std::vector<SessionEvent>, Refusal>;

Refusal Refuse(ErrorCode code, std::string message, std::string field = {}) {
  return Refusal{code, std::move(message), std::move(field)};
}

// The first paper's two criteria, described as its evaluators were asked to judge them.
std::vector<protocol::Criterion> PaperCriteria() {
  return {{"basic feature retention", 1, 10,
           "How much of the base posture's character the candidate keeps: its shape, the lines "
           "of its limbs, its balance. 10: the base posture's style is plain to see."},
          {"innovation", 1, 10,
           "How new and interesting the candidate is as a dance posture, beside the base "
           "posture: a fresh shape worth dancing. 10: striking and still dance-like."}};
}

}  // namespace

json TrustMeasuresJson(const MachineGeneration& m, const MachineConfig& config) {
  auto maybe = [](const std::optional<double>& x) { return x ? json(*x) : json(nullptr); };
  json out{{"typical_rater", maybe(m.typical_rater)},
           {"confidence", m.confidence},
           {"pooled", m.pooled},
           {"panel_indistinct", m.panel_indistinct}};
  if (config.trust_on_fitness)
    out["fitness"] = {{"agreement", maybe(m.fitness_agreement)},
                      {"typical_rater", maybe(m.fitness_typical_rater)}};
  return out;
}

std::string_view PhaseName(Phase phase) {
  switch (phase) {
    case Phase::kCreated:
      return "created";
    case Phase::kRunning:
      return "running";
    case Phase::kPaused:
      return "paused";
    case Phase::kClosed:
      return "closed";
    case Phase::kFinished:
      return "finished";
  }
  return "created";
}

SessionEngine::SessionEngine(std::string id, const space::DanceSpace& space, SessionConfig config,
                             EvolutionSettings settings, space::Posture base)
    : id_(std::move(id)),
      space_(&space),
      config_(std::move(config)),
      settings_(std::move(settings)),
      base_(std::move(base)),
      random_(config_.seed) {}

Result<SessionEngine> SessionEngine::Create(std::string id, const space::DanceSpace& space,
                                            SessionConfig config, CandidateScreen screen,
                                            std::shared_ptr<MachineScorer> scorer) {
  if (config.generations < 1 || config.generations > 1000)
    return Error{"generations", "must be from 1 to 1000"};
  if (config.repeats < 0 || config.repeats > 5) return Error{"repeats", "must be from 0 to 5"};
  if (config.criteria.empty()) config.criteria = PaperCriteria();
  // The paper's criteria, named without a description, are described as by default.
  for (protocol::Criterion& c : config.criteria)
    for (const protocol::Criterion& paper : PaperCriteria())
      if (c.description.empty() && c.name == paper.name) c.description = paper.description;
  if (config.machine.enabled) {
    if (!scorer) return Error{"machine", "needs a machine evaluator"};
    if (!(config.machine.threshold > 0.0 && config.machine.threshold <= 1.0))
      return Error{"machine.threshold", "must be above 0 and at most 1"};
    if (!(config.machine.min_share >= 0.0 && config.machine.min_share <= 1.0))
      return Error{"machine.min_share", "must be from 0 to 1"};
    if (config.machine.pool < 1 || config.machine.pool > 50)
      return Error{"machine.pool", "must be from 1 to 50"};
    if (config.machine.ahead < 0 || config.machine.ahead > 50)
      return Error{"machine.ahead", "must be from 0 to 50"};
  }
  std::set<std::string> names;
  for (const protocol::Criterion& c : config.criteria) {
    if (c.name.empty() || !names.insert(c.name).second)
      return Error{"criteria", "names must be distinct and not empty"};
    if (c.min >= c.max) return Error{"criteria " + c.name, "min must be below max"};
  }
  const space::Posture* base = space.FindPosture(config.base);
  if (!base)
    return Error{"base posture", "the space has no posture " + std::to_string(config.base)};
  if (config.routines.enabled) {
    // People score whole routines: nothing hidden, no practice postures, no machine.
    if (config.machine.enabled) return Error{"machine", "routine sessions are scored by people only"};
    if (config.reference || config.repeats > 0)
      return Error{"reference", "routine sessions have no hidden items"};
    if (config.practice > 0) return Error{"practice", "routine sessions have no practice round"};
    if (config.population < 2) return Error{"population", "must be at least 2"};
    ODORI_ASSIGN_OR_RETURN(rounds, RoutineRounds::Create(space, *base, config.routines,
                                                          config.below_id, config.seed));
    EvolutionSettings settings;
    settings.population = config.population;
    SessionEngine engine(std::move(id), space, std::move(config), std::move(settings), *base);
    engine.rounds_ = std::move(rounds);
    return engine;
  }
  EvolutionSettings settings;
  settings.evolving = config.limbs;
  settings.population = config.population;
  settings.below_id = config.below_id;
  settings.elite = std::max(1, config.population / 10);
  if (settings.elite >= settings.population) settings.elite = settings.population - 1;
  settings.neighbours_known = std::make_shared<NeighbourCache>();
  ODORI_TRY(ValidateSettings(space, *base, settings));
  auto rejected = std::make_shared<int>(0);
  if (config.balance_check) {
    if (!screen) return Error{"balance check", "needs the robot's balance screen"};
    if (!screen(base->elements))
      return Error{"base posture", "posture " + std::to_string(base->id) +
                                       " cannot stand, even with its legs compensated"};
    settings.admissible = [screen = std::move(screen), rejected](const Genome& g) {
      const bool ok = screen(g);
      if (!ok) ++*rejected;
      return ok;
    };
  }
  SessionEngine engine(std::move(id), space, std::move(config), std::move(settings), *base);
  engine.rejected_ = std::move(rejected);
  if (engine.config_.machine.enabled) engine.machine_.emplace(std::move(scorer), engine.config_.machine);
  return engine;
}

void SessionEngine::Fold(std::string_view text) {
  // FNV-1a, 64 bits, with a separator so that ("ab","c") and ("a","bc") differ.
  for (unsigned char c : text) {
    history_hash_ ^= c;
    history_hash_ *= 0x100000001b3ull;
  }
  history_hash_ ^= 0xff;
  history_hash_ *= 0x100000001b3ull;
}

SessionEvent SessionEngine::Emit(std::string name, std::string data_json, std::string evaluator) {
  Fold(name);
  Fold(data_json);
  Fold(evaluator);
  return SessionEvent{++seq_, std::move(name), std::move(data_json), std::move(evaluator)};
}

Outcome SessionEngine::Start() {
  if (phase_ != Phase::kCreated)
    return Refuse(ErrorCode::kConflict, "the session is " + std::string(PhaseName(phase_)) +
                                            ", only a created session starts");
  std::vector<SessionEvent> events;
  phase_ = Phase::kRunning;
  events.push_back(Emit(
      "session.started",
      json({{"generations", config_.generations}, {"population", config_.population}}).dump()));
  BeginGeneration(rounds_ ? rounds_->Compose(config_.population, &random_)
                          : InitialPopulation(*space_, base_, settings_, &random_),
                  &events);
  return events;
}

Outcome SessionEngine::Pause() {
  if (phase_ != Phase::kRunning)
    return Refuse(ErrorCode::kConflict, "the session is " + std::string(PhaseName(phase_)) +
                                            ", only a running one pauses");
  phase_ = Phase::kPaused;
  return std::vector<SessionEvent>{Emit("session.paused", "{}")};
}

Outcome SessionEngine::Resume() {
  if (phase_ != Phase::kPaused)
    return Refuse(ErrorCode::kConflict, "the session is " + std::string(PhaseName(phase_)) +
                                            ", only a paused one resumes");
  phase_ = Phase::kRunning;
  std::vector<SessionEvent> events{Emit("session.resumed", "{}")};
  // A revocation, or a routine left out, while paused may have left the generation with
  // nobody to wait for.
  if ((!revoked_.empty() || ShowsAsChecked()) && !learning_) FinishGenerationIfComplete(&events);
  return events;
}

Outcome SessionEngine::Close() {
  if (phase_ == Phase::kClosed || phase_ == Phase::kFinished)
    return Refuse(ErrorCode::kConflict, "the session is already " + std::string(PhaseName(phase_)));
  phase_ = Phase::kClosed;
  learning_ = false;  // a closed session learns nothing more
  return std::vector<SessionEvent>{
      Emit("session.closed", json({{"generation", generation_}}).dump())};
}

Outcome SessionEngine::Join(const std::string& evaluator) {
  if (phase_ == Phase::kClosed || phase_ == Phase::kFinished)
    return Refuse(ErrorCode::kConflict, "the session is " + std::string(PhaseName(phase_)));
  if (revoked_.count(evaluator))
    return Refuse(ErrorCode::kForbidden, "this evaluator's invitation was revoked");
  if (std::find(panel_.begin(), panel_.end(), evaluator) != panel_.end())
    return std::vector<SessionEvent>{};  // reconnecting: nothing new
  panel_.push_back(evaluator);
  std::vector<SessionEvent> events;
  events.push_back(Emit("panel.joined", json({{"evaluator", evaluator}}).dump()));
  if (generation_ >= 0 && open_ && !learning_) Assign(evaluator, &events);
  return events;
}

Outcome SessionEngine::Revoke(const std::string& evaluator) {
  if (phase_ == Phase::kClosed || phase_ == Phase::kFinished)
    return Refuse(ErrorCode::kConflict, "the session is " + std::string(PhaseName(phase_)));
  if (revoked_.count(evaluator))
    return Refuse(ErrorCode::kConflict, "evaluator " + evaluator + " was revoked already",
                  "invite");
  // The generation in progress sets aside what the evaluator scored in it; one already
  // completed (waiting for the machine to learn) has counted it.
  const bool in_progress =
      generation_ >= 0 && history_.size() <= static_cast<std::size_t>(generation_);
  revoked_[evaluator] = in_progress ? generation_ : generation_ + 1;
  std::size_t set_aside = 0;
  if (auto order = orders_.find(evaluator); order != orders_.end() && in_progress) {
    set_aside = scores_.DoneBy(evaluator);
    scores_.Release(order->second.size() - set_aside);
    orders_.erase(order);
  }
  std::vector<SessionEvent> events;
  events.push_back(Emit("evaluator.revoked", JsonWriter()
                                                 .BeginObject()
                                                 .Key("evaluator")
                                                 .String(evaluator)
                                                 .Key("generation")
                                                 .Int(generation_)
                                                 .Key("set_aside")
                                                 .Int(static_cast<std::int64_t>(set_aside))
                                                 .EndObject()
                                                 .Take()));
  // The rest of the panel may have scored everything already.
  if (in_progress && phase_ == Phase::kRunning && !learning_) FinishGenerationIfComplete(&events);
  return events;
}

void SessionEngine::BeginGeneration(std::vector<Genome> genomes,
                                    std::vector<SessionEvent>* events) {
  ++generation_;
  candidates_.clear();
  orders_.clear();
  scores_.BeginGeneration();
  candidate_index_.clear();
  hidden_.BeginGeneration();
  unchecked_.clear();
  open_ = false;
  shown_.clear();
  for (std::size_t i = 0; i < genomes.size(); ++i) {
    const std::string cid = CandidateId(generation_, i);
    candidate_index_[cid] = i;
    candidates_.emplace_back(cid, std::move(genomes[i]));
  }
  if (rounds_ && config_.routines.check) {
    // Nobody sees a routine before it has been danced in physics (RoutinesChecked).
    next_candidate_ = candidates_.size();
    falls_.clear();
    json routines = json::array();
    for (const auto& [cid, genome] : candidates_) {
      unchecked_.insert(cid);
      routines.push_back({{"candidate", cid}, {"postures", genome}});
    }
    events->push_back(Emit("routines.checking",
                           json({{"generation", generation_}, {"candidates", routines}}).dump()));
    return;
  }
  ShowGeneration(events);
}

json SessionEngine::CandidateJson(const std::string& cid, const Genome& genome) const {
  json item{{"candidate", cid}};
  if (rounds_) {
    // A routine: its postures, and each one's elements for clients that judge them.
    json steps = json::array();
    for (space::PostureId p : genome) steps.push_back(space_->FindPosture(p)->elements);
    item["postures"] = genome;
    item["steps"] = steps;
  } else {
    item["elements"] = genome;
  }
  if (machine_) {
    item["scored_by"] = machine_->ScoresAlone(cid) ? "machine" : "panel";
    if (const MachineEstimate* e = machine_->EstimateOf(cid))
      item["predicted"] = {{"mean", e->mean}, {"spread", e->spread}};
  }
  return item;
}

void SessionEngine::ShowGeneration(std::vector<SessionEvent>* events) {
  if (machine_) machine_->Route(generation_, candidates_);
  json ids = json::array();
  for (const auto& [cid, genome] : candidates_) {
    if (unchecked_.count(cid)) continue;  // shown once it has stood (show_as_checked)
    shown_.insert(cid);
    ids.push_back(CandidateJson(cid, genome));
  }
  open_ = true;
  json data{{"generation", generation_}, {"candidates", ids}};
  if (ShowsAsChecked()) data["checking"] = unchecked_.size();
  if (config_.balance_check) data["unbalanced_redrawn"] = *rejected_;
  if (machine_) {
    const MachineGeneration& m = machine_->log().back();
    const std::optional<double> agreement = machine_->agreement();
    data["machine"] = {{"trusted", m.trusted},
                       {"share", m.share},
                       {"human", m.human},
                       {"machine", m.machine},
                       {"agreement", agreement ? json(*agreement) : json(nullptr)}};
    if (config_.machine.vary_when_indistinct) data["machine"]["varied"] = m.varied;
  }
  *rejected_ = 0;
  events->push_back(Emit("generation.started", data.dump()));
  for (const std::string& evaluator : panel_)
    if (!revoked_.count(evaluator)) Assign(evaluator, events);
}

std::vector<std::pair<std::string, Genome>> SessionEngine::Unchecked() const {
  std::vector<std::pair<std::string, Genome>> out;
  if (unchecked_.empty()) return out;  // asked after every published event
  for (const auto& c : candidates_)
    if (unchecked_.count(c.first)) out.push_back(c);
  return out;
}

Outcome SessionEngine::RoutinesChecked(int generation, const std::vector<RoutineCheck>& checks) {
  constexpr int kFallsInOnePlace = 3;
  if (!rounds_ || !config_.routines.check)
    return Refuse(ErrorCode::kBadRequest, "the session does not check routines in physics");
  if (phase_ == Phase::kClosed || phase_ == Phase::kFinished)
    return Refuse(ErrorCode::kConflict, "the session is " + std::string(PhaseName(phase_)));
  if (generation != generation_)
    return Refuse(ErrorCode::kConflict, "the checks are of generation " +
                                            std::to_string(generation) + ", the session is in " +
                                            std::to_string(generation_));
  std::set<std::string> named;
  for (const RoutineCheck& c : checks) {
    if (!unchecked_.count(c.candidate))
      return Refuse(ErrorCode::kConflict, "routine " + c.candidate + " is not awaiting its check",
                    "candidate");
    if (!named.insert(c.candidate).second)
      return Refuse(ErrorCode::kBadRequest, "routine " + c.candidate + " is checked twice",
                    "candidate");
    if (c.fell && !(c.at >= 0.0 && std::isfinite(c.at)))
      return Refuse(ErrorCode::kBadRequest, "a fall's time must be a time in the dance", "at");
  }
  std::set<Genome> seen;
  for (const auto& [cid, genome] : candidates_) seen.insert(genome);
  for (const auto& [cid, genome] : fallen_) seen.insert(genome);
  json stood = json::array(), fell = json::array();
  std::set<std::string> dropped;
  for (const RoutineCheck& c : checks) {
    unchecked_.erase(c.candidate);
    if (!c.fell) {
      stood.push_back(c.candidate);
      if (c.beat_alignment || c.foot_skating)
        rhythms_[c.candidate] = {c.beat_alignment, c.foot_skating};
      continue;
    }
    const std::size_t place = candidate_index_.at(c.candidate);
    Genome& routine = candidates_[place].second;
    rounds_->LearnFall(routine, c.at);
    fallen_[c.candidate] = routine;
    json item{{"candidate", c.candidate}, {"at", c.at}, {"reason", c.reason}};
    const int falls = falls_[c.candidate] + 1;
    if (falls < kFallsInOnePlace) {
      Genome next = rounds_->ComposeOne(seen, &random_);
      seen.insert(next);
      const std::string cid = CandidateId(generation_, next_candidate_++);
      candidate_index_.erase(c.candidate);
      candidate_index_[cid] = place;
      candidates_[place] = {cid, std::move(next)};
      falls_[cid] = falls;
      unchecked_.insert(cid);
      item["replaced_by"] = cid;
    } else {
      dropped.insert(c.candidate);
      item["replaced_by"] = nullptr;
    }
    fell.push_back(std::move(item));
  }
  if (!dropped.empty()) {
    std::erase_if(candidates_, [&](const auto& c) { return dropped.count(c.first) > 0; });
    candidate_index_.clear();
    for (std::size_t i = 0; i < candidates_.size(); ++i) candidate_index_[candidates_[i].first] = i;
  }
  std::vector<SessionEvent> events;
  events.push_back(Emit(
      "routines.checked",
      json({{"generation", generation_}, {"stood", stood}, {"fell", fell}}).dump()));
  if (ShowsAsChecked()) {
    // What stood and nobody has been given yet, in creation order: it opens the generation or
    // joins it.
    std::vector<std::size_t> ready;
    for (std::size_t i = 0; i < candidates_.size(); ++i)
      if (!unchecked_.count(candidates_[i].first) && !shown_.count(candidates_[i].first))
        ready.push_back(i);
    if (!ready.empty()) {
      if (open_)
        GrowGeneration(ready, &events);
      else
        ShowGeneration(&events);
      return events;
    }
    // A place left out may have been all the panel was waiting for (in a paused session,
    // the generation completes when it resumes).
    if (open_) {
      if (phase_ == Phase::kRunning) FinishGenerationIfComplete(&events);
      return events;
    }
  }
  if (!unchecked_.empty()) return events;
  if (candidates_.empty()) {
    phase_ = Phase::kClosed;
    events.push_back(Emit("session.closed",
                          json({{"generation", generation_},
                                {"reason", "every routine composed for this generation fell in "
                                           "physics, three times in each place"}})
                              .dump()));
    return events;
  }
  ShowGeneration(&events);
  return events;
}

void SessionEngine::GrowGeneration(const std::vector<std::size_t>& ready,
                                   std::vector<SessionEvent>* events) {
  json ids = json::array();
  for (std::size_t i : ready) {
    shown_.insert(candidates_[i].first);
    ids.push_back(CandidateJson(candidates_[i].first, candidates_[i].second));
  }
  events->push_back(
      Emit("generation.grown",
           json({{"generation", generation_}, {"candidates", ids}, {"checking", unchecked_.size()}})
               .dump()));
  // Routine sessions have no hidden items and no machine: an evaluator's order is the
  // generation's shown candidates, those that joined last at its end.
  for (const std::string& evaluator : panel_) {
    if (revoked_.count(evaluator)) continue;
    auto order = orders_.find(evaluator);
    if (order == orders_.end()) {
      Assign(evaluator, events);
      continue;
    }
    for (std::size_t k : ShuffledOrder(ready.size(), &random_))
      order->second.push_back(candidates_[ready[k]].first);
    scores_.Give(ready.size());
    events->push_back(
        Emit("candidates.assigned",
             json({{"evaluator", evaluator}, {"generation", generation_}, {"order", order->second}})
                 .dump(),
             evaluator));
  }
}

void SessionEngine::Assign(const std::string& evaluator, std::vector<SessionEvent>* events) {
  std::vector<std::string> order;
  if (!machine_ || machine_->scored_alone().empty()) {
    // What has been shown: the whole generation, but for routines still being checked.
    std::vector<std::size_t> pool;
    for (std::size_t i = 0; i < candidates_.size(); ++i)
      if (shown_.count(candidates_[i].first)) pool.push_back(i);
    for (std::size_t i : ShuffledOrder(pool.size(), &random_))
      order.push_back(candidates_[pool[i]].first);
  } else {
    std::vector<std::string> human;
    for (const auto& [cid, genome] : candidates_)
      if (!machine_->ScoresAlone(cid)) human.push_back(cid);
    for (std::size_t i : ShuffledOrder(human.size(), &random_)) order.push_back(human[i]);
  }
  json data{{"evaluator", evaluator}, {"generation", generation_}};
  if (config_.reference || config_.repeats > 0) {
    hidden_.HideIn(&order, evaluator, generation_, candidates_.size(),
                   config_.reference ? &base_.elements : nullptr, config_.repeats, scores_,
                   history_, &random_);
    // Hidden items are not in generation.started: the evaluator learns what each item is here.
    json elements = json::array();
    for (const std::string& c : order) elements.push_back(*GenomeOf(c));
    data["elements"] = elements;
  }
  data["order"] = order;
  events->push_back(Emit("candidates.assigned", data.dump(), evaluator));
  scores_.Give(order.size());
  orders_[evaluator] = std::move(order);
}

std::unique_ptr<MachineScorer::Lesson> SessionEngine::LessonToLearn() {
  if (!learning_) return nullptr;
  return machine_->LessonToLearn();
}

Outcome SessionEngine::MachineLearned(int generation,
                                      const std::shared_ptr<MachineScorer::Lesson>& lesson) {
  if (!machine_ || !config_.machine.wait_for_learning)
    return Refuse(ErrorCode::kBadRequest, "the session does not wait for its machine to learn");
  if (phase_ == Phase::kClosed || phase_ == Phase::kFinished)
    return Refuse(ErrorCode::kConflict, "the session is " + std::string(PhaseName(phase_)));
  if (!learning_ || generation != generation_)
    return Refuse(ErrorCode::kConflict, "generation " + std::to_string(generation) +
                                            " is not waiting for the machine to learn");
  if (lesson)
    machine_->Adopt(*lesson);
  else
    machine_->Learn();
  learning_ = false;
  std::vector<SessionEvent> events;
  BeginNextOrFinish(std::exchange(learning_scored_, {}), &events);
  return events;
}

const Genome* SessionEngine::GenomeOf(const std::string& candidate) const {
  if (auto it = candidate_index_.find(candidate); it != candidate_index_.end())
    return &candidates_[it->second].second;
  if (const HiddenItem* hidden = hidden_.Find(candidate)) return &hidden->genome;
  if (auto it = fallen_.find(candidate); it != fallen_.end()) return &it->second;
  for (const auto& generation : history_)
    for (const CandidateResult& r : generation)
      if (r.candidate == candidate) return &r.genome;
  return nullptr;
}

EvaluatorChecks SessionEngine::ChecksOf(const std::string& evaluator) const {
  return hidden_.ChecksOf(evaluator, scores_, config_.criteria);
}

std::optional<std::vector<std::string>> SessionEngine::OrderOf(const std::string& evaluator) const {
  auto it = orders_.find(evaluator);
  if (it == orders_.end()) return std::nullopt;
  return it->second;
}

Outcome SessionEngine::Score(const std::string& evaluator, const protocol::ScoreSubmit& s) {
  if (revoked_.count(evaluator))
    return Refuse(ErrorCode::kForbidden, "this evaluator's invitation was revoked");
  // A score_id is the evaluator's own: only its own earlier scores can collide with it.
  if (const StoredScore* used = scores_.Find(evaluator, s.score_id)) {
    const StoredScore& prior = *used;
    if (prior.candidate == s.candidate && prior.scores == s.scores && prior.comment == s.comment &&
        prior.revises == s.revises)
      return std::vector<SessionEvent>{};  // the same score again: already counted
    return Refuse(ErrorCode::kConflict,
                  "score_id " + s.score_id + " was used for another of this evaluator's scores",
                  "score_id");
  }
  // A revision names the evaluator's own latest score of the candidate, while its generation
  // is open: once a generation has completed, what was decided from it stays decided.
  if (!s.revises.empty()) {
    const StoredScore* revised = scores_.Find(evaluator, s.revises);
    if (!revised)
      return Refuse(ErrorCode::kNotFound, "this evaluator has no score " + s.revises, "revises");
    if (revised->candidate != s.candidate)
      return Refuse(
          ErrorCode::kBadRequest,
          "score " + s.revises + " is of candidate " + revised->candidate + ", not " + s.candidate,
          "candidate");
    // A closed session's generation is over too, completed or not.
    if (revised->generation != generation_ ||
        history_.size() > static_cast<std::size_t>(generation_) || phase_ == Phase::kClosed)
      return Refuse(ErrorCode::kGenerationClosed,
                    "score " + s.revises + " is of generation " +
                        std::to_string(revised->generation) +
                        ", which is over: its scores can no longer be revised",
                    "revises");
    if (!revised->superseded_by.empty())
      return Refuse(ErrorCode::kConflict,
                    "score " + s.revises + " was revised already, by " + revised->superseded_by +
                        ": a revision names the latest version",
                    "revises");
  }
  if (phase_ == Phase::kPaused) return Refuse(ErrorCode::kConflict, "the session is paused");
  if (phase_ != Phase::kRunning)
    return Refuse(ErrorCode::kConflict, "the session is " + std::string(PhaseName(phase_)));
  const auto order = orders_.find(evaluator);
  if (order == orders_.end())
    return Refuse(ErrorCode::kForbidden, "this evaluator has no candidates in this generation");
  const HiddenItem* hidden = hidden_.Find(s.candidate);
  const bool is_hidden = hidden && hidden->generation == generation_;
  if (is_hidden && hidden->evaluator != evaluator)
    return Refuse(ErrorCode::kForbidden,
                  "candidate " + s.candidate + " was not given to this evaluator", "candidate");
  if (!is_hidden && !candidate_index_.count(s.candidate))
    return Refuse(
        ErrorCode::kNotFound,
        "candidate " + s.candidate + " is not in generation " + std::to_string(generation_),
        "candidate");
  // Every order is a permutation of the whole generation today; the check stays for panels
  // that are given parts of it.
  if (order->second.size() != candidates_.size() &&
      std::find(order->second.begin(), order->second.end(), s.candidate) == order->second.end())
    return Refuse(ErrorCode::kForbidden,
                  "candidate " + s.candidate + " was not given to this evaluator", "candidate");
  std::string pair = ScoreSheet::PairKey(evaluator, s.candidate);
  if (s.revises.empty() && scores_.HasScored(pair))
    return Refuse(ErrorCode::kConflict, "candidate " + s.candidate + " is already scored",
                  "candidate");
  // Exactly the session's criteria, each within its range.
  for (const auto& [name, value] : s.scores) {
    auto c = std::find_if(config_.criteria.begin(), config_.criteria.end(),
                          [&](const protocol::Criterion& cr) { return cr.name == name; });
    if (c == config_.criteria.end())
      return Refuse(ErrorCode::kBadRequest, "the session has no criterion '" + name + "'",
                    "scores." + name);
    if (value < c->min || value > c->max)
      return Refuse(ErrorCode::kBadRequest,
                    "scores." + name + ": must be from " + std::to_string(c->min) + " to " +
                        std::to_string(c->max),
                    "scores." + name);
  }
  for (const protocol::Criterion& c : config_.criteria)
    if (std::none_of(s.scores.begin(), s.scores.end(),
                     [&](const auto& p) { return p.first == c.name; }))
      return Refuse(ErrorCode::kBadRequest, "scores." + c.name + ": is missing",
                    "scores." + c.name);

  // A revision replaces the pair's score; it scores nothing new, so the count stays.
  std::size_t done = 0;
  if (s.revises.empty()) {
    done = scores_.Record(std::move(pair), evaluator, s, generation_);
  } else {
    scores_.Revise(pair, evaluator, s, generation_);
    done = scores_.DoneBy(evaluator);
  }
  for (const auto& [name, value] : s.scores) Fold(name + "=" + std::to_string(value));
  Fold(s.comment);
  if (!s.revises.empty()) Fold(s.revises);  // journals before revisions keep their digests
  std::vector<SessionEvent> events;
  // Only the evaluator and operators learn how far one evaluator has got.
  JsonWriter accepted;
  accepted.BeginObject()
      .Key("candidate").String(s.candidate)
      .Key("done").Int(static_cast<std::int64_t>(done))
      .Key("evaluator").String(evaluator)
      .Key("generation").Int(generation_)
      .Key("of").Int(static_cast<std::int64_t>(order->second.size()));
  if (!s.revises.empty()) accepted.Key("revises").String(s.revises);
  accepted.Key("score_id").String(s.score_id).EndObject();
  events.push_back(Emit("score.accepted", accepted.Take(), evaluator));
  if (s.revises.empty()) FinishGenerationIfComplete(&events);
  return events;
}

void SessionEngine::FinishGenerationIfComplete(std::vector<SessionEvent>* events) {
  // A generation waits for every routine being checked, for the expected panel, then for
  // everyone who was given it.
  if (!unchecked_.empty() || orders_.empty() || scores_.unscored() > 0 ||
      static_cast<int>(orders_.size()) < config_.panel)
    return;

  std::vector<CandidateResult> results;
  std::vector<Scored> scored;
  for (const auto& [cid, genome] : candidates_) {
    CandidateResult r{cid, genome, {}, 0.0, machine_ && machine_->ScoresAlone(cid)};
    if (r.machine) {
      r.criteria = machine_->ScoresOf(cid, config_.criteria);
      for (const PanelScore& p : r.criteria)
        r.fitness += p.final / static_cast<double>(config_.criteria.size());
      scored.push_back({genome, r.fitness});
      results.push_back(std::move(r));
      continue;
    }
    for (const protocol::Criterion& c : config_.criteria) {
      std::vector<int> values;
      for (const auto& [evaluator, order] : orders_) {
        const StoredScore* score = scores_.ScoreOf(ScoreSheet::PairKey(evaluator, cid));
        if (!score) continue;
        for (const auto& [name, value] : score->scores)
          if (name == c.name) values.push_back(value);
      }
      r.criteria.push_back(Aggregate(values));
      r.fitness += r.criteria.back().final / static_cast<double>(config_.criteria.size());
    }
    scored.push_back({genome, r.fitness});
    results.push_back(std::move(r));
  }
  std::stable_sort(
      results.begin(), results.end(),
      [](const CandidateResult& a, const CandidateResult& b) { return a.fitness > b.fitness; });
  json out = json::array();
  for (const CandidateResult& r : results) {
    json criteria = json::object();
    for (std::size_t c = 0; c < config_.criteria.size(); ++c)
      criteria[config_.criteria[c].name] = {{"final", r.criteria[c].final},
                                            {"count", r.criteria[c].count},
                                            {"spread", r.criteria[c].spread}};
    out.push_back({{"candidate", r.candidate}, {"fitness", r.fitness}, {"criteria", criteria}});
    if (machine_) out.back()["scored_by"] = r.machine ? "machine" : "panel";
  }
  json completed{{"generation", generation_}, {"results", out}};
  if (machine_) {
    // Each panel member's own ratings, by candidate and criterion: the machine is measured
    // against the members as well as against the panel's final scores.
    MachineRouting::MembersRatings members;
    for (std::size_t c = 0; c < config_.criteria.size(); ++c) {
      const RatingTable table = Ratings(generation_, c);
      for (std::size_t row = 0; row < table.size() && row < candidates_.size(); ++row) {
        auto& of = members[candidates_[row].first];
        of.resize(config_.criteria.size());
        of[c] = table[row];
      }
    }
    machine_->MeasureAndKeepSamples(results, config_.criteria.size(), members);
    const MachineGeneration& m = machine_->log().back();
    auto maybe = [](const std::optional<double>& x) { return x ? json(*x) : json(nullptr); };
    completed["machine"] = {{"agreement", maybe(m.agreement)},
                            {"rmse", maybe(m.rmse)},
                            {"held_out", m.held_out},
                            {"samples", machine_->samples()}};
    if (config_.machine.trust_like_a_rater)
      completed["machine"].update(TrustMeasuresJson(m, config_.machine));
  }
  history_.push_back(results);
  events->push_back(Emit("generation.completed", completed.dump()));
  if (rounds_) {
    // The round's scores are Sarsa rewards, on the criteria's own scale.
    double low = 0.0, high = 0.0;
    for (const protocol::Criterion& c : config_.criteria) {
      low += c.min / static_cast<double>(config_.criteria.size());
      high += c.max / static_cast<double>(config_.criteria.size());
    }
    rounds_->Learn(scored, low, high);
  }
  // The machine learns from two samples on; a server that trains it on another thread has the
  // generation wait for it.
  if (machine_ && machine_->samples() >= 2) {
    if (config_.machine.wait_for_learning) {
      learning_ = true;
      learning_scored_ = std::move(scored);
      return;
    }
    machine_->Learn();
  }
  BeginNextOrFinish(scored, events);
}

void SessionEngine::BeginNextOrFinish(const std::vector<Scored>& scored,
                                      std::vector<SessionEvent>* events) {
  if (generation_ + 1 < config_.generations) {
    BeginGeneration(rounds_ ? rounds_->Compose(config_.population, &random_)
                            : BreedNextGeneration(*space_, scored, settings_,
                                                  machine_ ? &*machine_ : nullptr, &random_),
                    events);
    return;
  }
  phase_ = Phase::kFinished;
  const std::vector<CandidateResult>& results = history_.back();  // best first
  json best = json::array();
  for (std::size_t i = 0; i < std::min<std::size_t>(3, results.size()); ++i)
    best.push_back({{"candidate", results[i].candidate}, {"fitness", results[i].fitness}});
  events->push_back(Emit("session.finished", json({{"best", best}}).dump()));
}

const std::vector<MachineGeneration>& SessionEngine::machine_log() const {
  static const std::vector<MachineGeneration> kNone;
  return machine_ ? machine_->log() : kNone;
}

std::uint64_t SessionEngine::Digest() const {
  // The position of the session, and the running hash of everything that happened to it: every
  // event (candidates, orders, results) and every score's values.
  // Taken after every command: concatenated, not streamed (the same text, cheaper).
  std::string text = id_;
  for (const std::string& part :
       {std::string(PhaseName(phase_)), std::to_string(generation_), std::to_string(seq_),
        std::to_string(random_.state()), std::to_string(panel_.size()), std::to_string(scores_.unscored()),
        std::to_string(scores_.size()), std::to_string(history_hash_)}) {
    text += '|';
    text += part;
  }
  std::uint64_t hash = 0xcbf29ce484222325ull;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 0x100000001b3ull;
  }
  return hash;
}

}  // namespace odori::session

namespace odori::session {

RatingTable SessionEngine::Ratings(int generation, std::size_t criterion) const {
  if (generation < 0 || criterion >= config_.criteria.size()) return {};
  // Rows in creation order: the finished generations keep their results best first, so their
  // candidates are put back in order by id number.
  std::vector<std::string> rows;
  if (generation == generation_ && static_cast<std::size_t>(generation) >= history_.size()) {
    for (const auto& [c, genome] : candidates_) rows.push_back(c);
  } else if (static_cast<std::size_t>(generation) < history_.size()) {
    for (const CandidateResult& r : history_[static_cast<std::size_t>(generation)])
      rows.push_back(r.candidate);
    std::sort(rows.begin(), rows.end(), [](const std::string& a, const std::string& b) {
      return a.size() != b.size() ? a.size() < b.size() : a < b;
    });
  }
  RatingTable table = scores_.Ratings(generation, config_.criteria[criterion].name, rows, panel_);
  // Scores that do not count (a revoked evaluator's) are not the panel's either; the column
  // stays, so that every generation's table has the same raters.
  for (std::size_t column = 0; column < panel_.size(); ++column)
    if (!Counts(panel_[column], generation))
      for (auto& row : table) row[column].reset();
  return table;
}

}  // namespace odori::session

#include "server/service/server_work.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "protocol/messages.h"

namespace odori::service {
namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

void ServerWork::AfterChange(LiveSession& s, bool generation_started) {
  if (generation_started) pictures_.Prerender(s);
  CheckRoutines(s);
  TeachMachine(s);
}

void ServerWork::ResumeAll() {
  for (const auto& [id, live] : host_.sessions()) AfterChange(*live, false);
}

ServerWork::Underway& ServerWork::UnderwayFor(const LiveSession& s) {
  Underway& u = underway_[s.id];
  if (u.session != s.poisoned) u = Underway{s.poisoned, {}, {}, -1};
  return u;
}

void ServerWork::Journal(LiveSession& s, session::Command command, const char* type) {
  const double started = Now();
  auto failed = [this, type, started](protocol::ErrorCode code) {
    metrics_.ErrorReply(std::string(protocol::ErrorCodeName(code)));
    metrics_.RequestLatency(type, Now() - started);
  };
  auto refusal =
      host_.Execute(s, std::move(command), [this, id = s.id, failed](Result<Durable> durable) {
        if (!durable.ok()) {
          failed(protocol::ErrorCode::kInternal);
          if (LiveSession* rebuilt = host_.Find(id)) AfterChange(*rebuilt, false);
          return;
        }
        if (durable->session) AfterChange(*durable->session, durable->generation_started);
      });
  if (refusal) failed(refusal->code);
}

void ServerWork::TeachMachine(LiveSession& s) {
  if (!s.engine->learning()) return;
  Underway& u = UnderwayFor(s);
  if (u.teaching == s.engine->generation()) return;
  u.teaching = s.engine->generation();
  // The samples' features are taken here (they read the space); only training leaves.
  std::shared_ptr<session::MachineScorer::Lesson> lesson = s.engine->LessonToLearn();
  learner_.Post([this, id = s.id, generation = u.teaching, lesson, same = s.poisoned] {
    const double started = Now();
    lesson->Run();
    metrics_.MachineLearned(Now() - started);
    completions_.Add(
        [this, id, generation, lesson, same] { MachineTaught(id, generation, lesson, same); });
  });
}

void ServerWork::MachineTaught(const std::string& id, int generation,
                               std::shared_ptr<session::MachineScorer::Lesson> lesson,
                               const std::shared_ptr<std::atomic<bool>>& taught) {
  LiveSession* s = host_.Find(id);
  // A session rebuilt meanwhile (after a failed write) has a machine of its own, taught anew.
  if (!s || s->poisoned != taught) return;
  Underway& u = UnderwayFor(*s);
  if (u.teaching != generation || !s->engine->learning() || s->engine->generation() != generation)
    return;
  u.teaching = -1;
  Journal(*s, session::MachineLearnedCommand{generation, std::move(lesson)}, "machine.learn");
}

void ServerWork::CheckRoutines(LiveSession& s) {
  if (!s.engine->routine_rounds() || !s.engine->config().routines.check) return;
  const session::Phase phase = s.engine->phase();
  if (phase == session::Phase::kClosed || phase == session::Phase::kFinished) return;
  const int generation = s.engine->generation();
  Underway& u = UnderwayFor(s);
  for (const auto& [cid, routine] : s.engine->Unchecked()) {
    if (!u.checking.insert(cid).second) continue;
    auto job = pictures_.RoutineJob(s, cid, routine);
    if (!job.ok()) {
      RoutineDanced(s.id, generation, {cid, true, 0.0, job.error().ToString(), {}, {}});
      continue;
    }
    showcase_.Submit(
        std::move(*job),
        [this, id = s.id, generation, cid](const Result<RoutineShowing>& shown) {
          if (!shown.ok() && shown.error().message == RoutineShowcase::kStopping) return;
          session::RoutineCheck check{cid, true, 0.0, {}, {}, {}};
          if (shown.ok()) {
            check.fell = shown->fell;
            check.at = shown->fell ? shown->fall_time : 0.0;
            check.reason = shown->fall_reason;
            if (std::isfinite(shown->beat_alignment)) check.beat_alignment = shown->beat_alignment;
            if (std::isfinite(shown->foot_skating)) check.foot_skating = shown->foot_skating;
          } else {
            // A routine that cannot be danced is not shown.
            check.reason = shown.error().ToString();
          }
          completions_.Add([this, id, generation, check] { RoutineDanced(id, generation, check); });
        },
        RoutineShowcase::Wanted::kDance);  // its video follows while the next one is danced
  }
}

void ServerWork::RoutineDanced(const std::string& id, int generation, session::RoutineCheck check) {
  LiveSession* s = host_.Find(id);
  if (!s || s->engine->generation() != generation) return;
  const session::Phase phase = s->engine->phase();
  if (phase == session::Phase::kClosed || phase == session::Phase::kFinished) return;
  Underway& u = UnderwayFor(*s);
  if (s->engine->config().routines.show_as_checked) {
    // Each check is journaled as it comes: a routine that stood is shown at once.
    const auto unchecked = s->engine->Unchecked();
    if (std::none_of(unchecked.begin(), unchecked.end(),
                     [&](const auto& c) { return c.first == check.candidate; }))
      return;
    Journal(*s, session::RoutinesCheckedCommand{generation, {std::move(check)}}, "routines.check");
    return;
  }
  u.checked[check.candidate] = std::move(check);
  session::RoutinesCheckedCommand command{generation, {}};
  for (const auto& [cid, routine] : s->engine->Unchecked()) {
    auto it = u.checked.find(cid);
    if (it == u.checked.end()) return;  // more to come
    command.checks.push_back(it->second);
  }
  u.checked.clear();
  Journal(*s, std::move(command), "routines.check");
}

}  // namespace odori::service

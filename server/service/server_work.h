#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <set>
#include <string>

#include "server/service/candidate_pictures.h"
#include "server/service/completion_queue.h"
#include "server/service/metrics.h"
#include "server/service/routine_showcase.h"
#include "server/service/session_host.h"
#include "server/service/task_thread.h"
#include "server/session/machine_scorer.h"
#include "server/session/session_engine.h"

namespace odori::service {

/// What the server does of its own accord once a change to a session is durable, away from the
/// service thread, and journals as the session's own commands: a new generation's candidates
/// drawn before anyone asks, a checked routine session's unchecked routines danced in physics
/// (RoutinesChecked as each comes in, or once all are in), and a semi-interactive session's machine
/// evaluator taught on the learning thread at a generation's end (MachineLearned), so that training
/// never holds up other clients' replies. Each is started once per session (rebuilt sessions start
/// anew). Service thread only.
class ServerWork {
 public:
  ServerWork(SessionHost& host, CandidatePictures& pictures, RoutineShowcase& showcase,
             TaskThread& learner, CompletionQueue& completions, Metrics& metrics)
      : host_(host),
        pictures_(pictures),
        showcase_(showcase),
        learner_(learner),
        completions_(completions),
        metrics_(metrics) {}

  /// After a change to `session` became durable (or its session was rebuilt): starts what it
  /// now waits for the server to do; prerenders when a generation started.
  void AfterChange(LiveSession& session, bool generation_started);
  /// At start: what every recovered session waits for.
  void ResumeAll();

 private:
  /// The work under way for one live session (a rebuilt session's starts empty).
  struct Underway {
    std::shared_ptr<std::atomic<bool>> session;            ///< the live session's `poisoned` flag
    std::set<std::string> checking;                        ///< routines sent to be danced
    std::map<std::string, session::RoutineCheck> checked;  ///< what came back, still unjournaled
    int teaching = -1;  ///< the generation the machine is being taught on
  };
  Underway& UnderwayFor(const LiveSession& session);
  /// Has the showcase dance the session's unchecked routines (each once); what it sees comes
  /// back to RoutineDanced.
  void CheckRoutines(LiveSession& session);
  /// Journals what was seen: at once where routines are shown as they are checked, otherwise
  /// once every unchecked routine of the generation has been danced.
  void RoutineDanced(const std::string& id, int generation, session::RoutineCheck check);
  /// Has the learning thread train the session's machine evaluator when the finished
  /// generation waits for it (once); the lesson comes back to MachineTaught.
  void TeachMachine(LiveSession& session);
  /// Journals that the machine has learned `generation`, which begins the next one, unless
  /// the session was rebuilt since the lesson began (`taught` is the session's `poisoned` flag).
  void MachineTaught(const std::string& id, int generation,
                     std::shared_ptr<session::MachineScorer::Lesson> lesson,
                     const std::shared_ptr<std::atomic<bool>>& taught);
  /// Carries out the server's own command on the session; nobody waits for its reply, but a
  /// refusal or a failure is counted as one to a request of `type` would be.
  void Journal(LiveSession& session, session::Command command, const char* type);

  SessionHost& host_;
  CandidatePictures& pictures_;
  RoutineShowcase& showcase_;
  TaskThread& learner_;  ///< trains machine evaluators, one lesson at a time
  CompletionQueue& completions_;
  Metrics& metrics_;
  std::map<std::string, Underway> underway_;  ///< by session id
};

}  // namespace odori::service

#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "common/result.h"
#include "protocol/messages.h"
#include "server/service/client_link.h"
#include "server/service/completion_queue.h"
#include "server/service/http_reply.h"
#include "server/service/invitations.h"
#include "server/service/loaded_spaces.h"
#include "server/service/metrics.h"
#include "server/service/routine_showcase.h"
#include "server/service/task_thread.h"
#include "server/session/session_engine.h"
#include "server/session/session_journal.h"
#include "server/space/space_config.h"
#include "server/space/space_store.h"
#include "server/store/commit_queue.h"

namespace odori::renders {
class RenderService;
enum class View;
}

namespace odori::service {

/// The choreography server without its transport: it keeps the memory dance spaces and the
/// sessions, authenticates tokens, carries out protocol requests (docs/PROTOCOL.md), journals
/// every change through the group commit and replies only once the change is durable, fans
/// events out to subscribed connections, and renders candidates. Everything runs on one thread
/// (the "service thread"); work that finishes elsewhere (commits, renders) comes back through
/// `post`.
class ChoreographyService {
 public:
  struct Options {
    std::filesystem::path db;
    std::string operator_token;  ///< required; only its hash is kept
    protocol::Limits limits;
    std::string server_name = "odori 0.1.0";
    std::string public_url = "http://127.0.0.1:8080";  ///< evaluator URLs start with it
    int render_workers = 1;                            ///< 0: no rendering (images answer 503)
    int image_width = 480, image_height = 480;
    std::string image_view = "three-quarter";
  };
  /// Runs a task on the service thread.
  using Post = CompletionQueue::Post;

  /// Opens the database, rebuilds every stored session from its journal (checking each
  /// command's digest) and starts the writer and the renderers.
  static Result<std::unique_ptr<ChoreographyService>> Start(Options options, Post post);
  ~ChoreographyService();
  ChoreographyService(const ChoreographyService&) = delete;
  ChoreographyService& operator=(const ChoreographyService&) = delete;

  // Connections (service thread).
  void OnOpen(const std::shared_ptr<ClientLink>& link);
  void OnFrame(const std::shared_ptr<ClientLink>& link, std::string_view frame);
  void OnBinaryFrame(const std::shared_ptr<ClientLink>& link);
  /// A frame larger than the transport would read: answered, then the connection is closed.
  void OnOversizeFrame(const std::shared_ptr<ClientLink>& link);
  void OnClose(const std::shared_ptr<ClientLink>& link);

  // HTTP (service thread).
  /// GET /renders/<session>.<candidate>.png?view=<view> for `token` (operator, or an evaluator
  /// of that session); <candidate> may also be practice-<k>, the session's k-th practice posture;
  /// an empty view is the server's default. A routine session's candidates are `.webp`: the
  /// routine planned, danced in Bullet and rendered (and, for operators, `.json`: its playback
  /// report). `done` may run later, on the service thread.
  void GetRender(std::string_view token, std::string_view id, std::string_view format,
                 std::string_view view, std::function<void(HttpReply)> done);
  /// GET /routines/<space>/<routine>.webp|.json for the operator: the routine planned, danced
  /// in Bullet and rendered (once, then kept): its video, or its balance report. `done` runs
  /// later, on the service thread.
  void GetRoutine(std::string_view token, std::string_view space, std::string_view routine,
                  std::string_view file, std::function<void(HttpReply)> done);
  /// GET /sessions/<session>/<file> for the operator: scores.csv (every raw score) or
  /// report.json (configuration and every finished generation's results). `done` runs on the
  /// service thread: at once, or once the exporting thread has read every score (a long
  /// session's are too many to read while scores wait).
  void GetExport(std::string_view token, std::string_view session, std::string_view file,
                 std::function<void(HttpReply)> done);
  [[nodiscard]] HttpReply Health() const;
  [[nodiscard]] HttpReply MetricsPage() const;

  /// An invitation for the first session (created on the first space if there is none), made
  /// for demonstrations; returns the evaluator's URL. Service thread, before serving.
  Result<std::string> PrepareDemo(const std::string& evaluator_name);
  /// Blocks until everything submitted is durable (the caller then runs what was posted).
  void Flush();

  [[nodiscard]] Metrics& metrics() { return metrics_; }
  [[nodiscard]] const protocol::Limits& limits() const { return options_.limits; }
  [[nodiscard]] std::size_t session_count() const { return sessions_.size(); }
  /// The stored sessions that could not be rebuilt, with why (they are not served).
  [[nodiscard]] const std::vector<Error>& recovery_problems() const { return problems_; }

 private:
  struct LiveSession;
  class Request;

  ChoreographyService(Options options, Post post, std::string operator_hash);
  Result<void> Recover();
  Result<std::unique_ptr<LiveSession>> Rebuild(const session::StoredSession& stored);

  void Dispatch(const std::shared_ptr<ClientLink>& link, const protocol::ClientMessage& message,
                double arrived);
  void OnHello(const std::shared_ptr<Request>& r, const protocol::Hello& m);
  void OnSessionCreate(const std::shared_ptr<Request>& r, const protocol::SessionCreate& m);
  void OnSessionControl(const std::shared_ptr<Request>& r, const protocol::SessionControl& m);
  void OnSessionGet(const std::shared_ptr<Request>& r, const protocol::SessionGet& m);
  void OnSessionList(const std::shared_ptr<Request>& r);
  void OnSpaceList(const std::shared_ptr<Request>& r);
  void OnInviteCreate(const std::shared_ptr<Request>& r, const protocol::InviteCreate& m);
  void OnInviteRevoke(const std::shared_ptr<Request>& r, const protocol::InviteRevoke& m);
  void OnScoreSubmit(const std::shared_ptr<Request>& r, const protocol::ScoreSubmit& m);
  void OnEventsResume(const std::shared_ptr<Request>& r, const protocol::EventsResume& m);

  /// Applies a command; on success journals it and runs `then` once durable, on the service
  /// thread. Refusals and failures reply to `r`.
  void Execute(std::shared_ptr<Request> r, LiveSession& s, session::Command command,
               std::function<void(Request&)> then);
  void Publish(LiveSession& s, std::int64_t through);
  /// Has the showcase dance the session's unchecked routines (each once); what it sees comes
  /// back to RoutineDanced.
  void CheckRoutines(LiveSession& s);
  /// Once every unchecked routine of the generation has been danced, journals what was seen.
  void RoutineDanced(const std::string& id, int generation, session::RoutineCheck check);
  /// Has the learning thread train the session's machine evaluator when the finished
  /// generation waits for it (once); the lesson comes back to MachineTaught.
  void TeachMachine(LiveSession& s);
  /// Journals that the machine has learned `generation`, which begins the next one, unless
  /// the session was rebuilt since the lesson began (`taught` is the live session's `poisoned`
  /// flag then).
  void MachineTaught(const std::string& id, int generation,
                     std::shared_ptr<session::MachineScorer::Lesson> lesson,
                     const std::shared_ptr<std::atomic<bool>>& taught);
  /// Starts what the session waits for the server to do: routines danced, the machine taught.
  void StartServerWork(LiveSession& s);
  void Prerender(LiveSession& s);
  /// Draws one candidate (from the cache when it was drawn before); `done` runs on the service
  /// thread.
  void RenderCandidate(const LiveSession& s, const session::Genome& genome, renders::View view,
                       bool highlight, double started, std::function<void(HttpReply)> done);
  /// A routine session's candidate, danced in Bullet and rendered by the showcase (kept once
  /// drawn): its video, or its playback report; `done` runs on the service thread.
  /// The showcase's job for a routine session's candidate (one key, so that checking it and
  /// showing it share one dance).
  static Result<RoutineShowcase::Job> CandidateJob(const LiveSession& s,
                                                   const std::string& candidate,
                                                   const session::Genome& routine);
  void RenderRoutineCandidate(const LiveSession& s, const std::string& candidate,
                              const session::Genome& routine, bool video,
                              std::function<void(HttpReply)> done);
  /// Has the showcase dance and draw a routine (once, then kept): its video or its playback
  /// report; `done` runs on the service thread.
  void Show(RoutineShowcase::Job job, bool video, std::function<void(HttpReply)> done);
  LiveSession* Find(const std::string& id);
  std::string SessionJson(const LiveSession& s, const Principal& who) const;
  nlohmann::json EvaluatorsJson(const LiveSession& s) const;
  std::vector<space::Posture> BestPostures(LiveSession& s);
  /// A finished routine session's best routine, for the space's DC.
  std::vector<space::Routine> BestRoutines(LiveSession& s);

  Options options_;
  CompletionQueue completions_;
  Invitations invitations_;
  std::shared_ptr<store::Database> read_db_;  ///< the service thread's connection
  std::unique_ptr<LoadedSpaces> spaces_;      ///< read through the service thread's connection
  std::unique_ptr<session::SessionJournal> read_journal_;
  std::unique_ptr<store::CommitQueue> commits_;             ///< owns the writer's connection
  std::unique_ptr<space::SpaceStore> write_spaces_;         ///< writer thread only
  std::unique_ptr<session::SessionJournal> write_journal_;  ///< writer thread only
  std::unique_ptr<renders::RenderService> renders_;
  std::unique_ptr<RoutineShowcase> showcase_;  ///< after renders_: it draws through them
  std::unique_ptr<TaskThread> learner_;  ///< trains machine evaluators, one lesson at a time
  std::unique_ptr<session::SessionJournal> export_journal_;  ///< exporter thread only
  std::unique_ptr<TaskThread> exporter_;  ///< reads every raw score of a session, for its CSV
  std::map<std::string, std::unique_ptr<LiveSession>> sessions_;
  std::vector<Error> problems_;
  int next_session_ = 1;
  mutable Metrics metrics_;
};

}  // namespace odori::service

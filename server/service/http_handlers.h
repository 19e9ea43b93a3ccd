#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "server/service/candidate_pictures.h"
#include "server/service/completion_queue.h"
#include "server/service/http_reply.h"
#include "server/service/invitations.h"
#include "server/service/loaded_spaces.h"
#include "server/service/metrics.h"
#include "server/service/routine_showcase.h"
#include "server/service/session_host.h"
#include "server/service/task_thread.h"
#include "server/session/session_journal.h"

namespace odori::renders {
class RenderService;
}

namespace odori::service {

/// The server's answers over HTTP: candidates' pictures, the space's routines danced, a
/// session's exports, health and metrics. Service thread; `done` may run later, on the service
/// thread, once what it waits for has been drawn, danced or read elsewhere.
class HttpHandlers {
 public:
  /// What it answers from; each outlives it.
  struct Parts {
    const Invitations& invitations;
    SessionHost& host;
    LoadedSpaces& spaces;
    CandidatePictures& pictures;
    RoutineShowcase& showcase;
    renders::RenderService* renders;  ///< null when rendering is off
    TaskThread& exporter;             ///< reads every raw score of a session, for its CSV
    CompletionQueue& completions;
    Metrics& metrics;
  };
  /// `export_journal` reads on the exporter's own connection (its thread only).
  HttpHandlers(Parts parts, std::unique_ptr<session::SessionJournal> export_journal,
               std::string server_name)
      : parts_(parts),
        export_journal_(std::move(export_journal)),
        server_name_(std::move(server_name)) {}

  /// GET /renders/<session>.<candidate>.png?view=&w=&h= for `token` (operator, or an evaluator
  /// of that session); <candidate> may also be practice-<k>, the session's k-th practice
  /// posture, base (the base posture; with `frame=<candidate>`, framed as that candidate's
  /// pictures are) or parent-<candidate> (the learned elements an imagined candidate came from,
  /// framed like it). An empty view is the server's default, an empty size its default size (see
  /// ParsePictureSize). A routine session's candidates are `.webp`: the routine planned, danced
  /// in Bullet and rendered (and, for operators, `.json`: its playback report).
  void GetRender(std::string_view token, std::string_view id, std::string_view format,
                 const PictureQuery& query, std::function<void(HttpReply)> done);
  /// GET /routines/<space>/<routine>.webp|.json for the operator: the routine planned, danced
  /// in Bullet and rendered (once, then kept): its video, or its balance report.
  void GetRoutine(std::string_view token, std::string_view space, std::string_view routine,
                  std::string_view file, std::function<void(HttpReply)> done);
  /// GET /sessions/<session>/<file> for the operator: scores.csv (every raw score, read on the
  /// exporting thread: a long session's are too many to read while scores wait) or report.json
  /// (configuration and every finished generation's results).
  void GetExport(std::string_view token, std::string_view session, std::string_view file,
                 std::function<void(HttpReply)> done);
  /// GET /healthz: the server's name, sessions and connections.
  [[nodiscard]] HttpReply Health() const;
  /// GET /metrics, in Prometheus text format.
  [[nodiscard]] HttpReply MetricsPage() const;

 private:
  Parts parts_;
  std::unique_ptr<session::SessionJournal> export_journal_;  ///< exporter thread only
  std::string server_name_;
};

}  // namespace odori::service

#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "common/result.h"
#include "protocol/messages.h"
#include "server/service/candidate_pictures.h"
#include "server/service/client_link.h"
#include "server/service/completion_queue.h"
#include "server/service/http_reply.h"
#include "server/service/metrics.h"

namespace odori::renders {
class RenderService;
}

namespace odori::service {

class CandidatePictures;
class HttpHandlers;
class Invitations;
class LoadedSpaces;
class MusicLibrary;
class RequestRouter;
class RoutineShowcase;
class ServerWork;
class SessionHost;
class TaskThread;

/// The choreography server without its transport, as the transport sees it: the one object
/// that opens the database, starts the threads and wires the rooms that do the work (see
/// docs/ARCHITECTURE.md, server/service): protocol requests go to the RequestRouter, HTTP
/// requests to the HttpHandlers; the sessions, their journal and their events live in the
/// SessionHost, and the server's own work (routines danced, machines taught, candidates drawn)
/// in ServerWork and CandidatePictures. Everything runs on one thread (the "service thread");
/// work that finishes elsewhere (commits, renders, lessons, exports) comes back through `post`.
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
    /// Where the spaces' robots find their `package://` and relative meshes, before
    /// $ROS_PACKAGE_PATH (`odori serve --mesh-path`).
    std::vector<std::filesystem::path> mesh_paths;
    /// The sound files routine sessions may name (`routines.music`); empty: none.
    std::filesystem::path music_dir;
  };
  /// Runs a task on the service thread.
  using Post = CompletionQueue::Post;

  /// Opens the database, rebuilds every stored session from its journal (checking each
  /// command's digest) and starts the writer and the renderers. Error naming the token, the
  /// database or the renderers when one cannot be used.
  static Result<std::unique_ptr<ChoreographyService>> Start(Options options, Post post);
  ~ChoreographyService();
  ChoreographyService(const ChoreographyService&) = delete;
  ChoreographyService& operator=(const ChoreographyService&) = delete;

  // Connections (service thread): see RequestRouter.
  void OnOpen(const std::shared_ptr<ClientLink>& link);
  void OnFrame(const std::shared_ptr<ClientLink>& link, std::string_view frame);
  void OnBinaryFrame(const std::shared_ptr<ClientLink>& link);
  /// A frame larger than the transport would read: answered, then the connection is closed.
  void OnOversizeFrame(const std::shared_ptr<ClientLink>& link);
  void OnClose(const std::shared_ptr<ClientLink>& link);

  // HTTP (service thread): see HttpHandlers; `done` may run later, on the service thread.
  void GetRender(std::string_view token, std::string_view id, std::string_view format,
                 const PictureQuery& query, std::function<void(HttpReply)> done);
  void GetRoutine(std::string_view token, std::string_view space, std::string_view routine,
                  std::string_view file, std::function<void(HttpReply)> done);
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
  [[nodiscard]] std::size_t session_count() const;
  /// The stored sessions that could not be rebuilt, with why (they are not served).
  [[nodiscard]] const std::vector<Error>& recovery_problems() const;

 private:
  ChoreographyService(Options options, Post post);

  Options options_;
  Metrics metrics_;
  CompletionQueue completions_;
  // The rooms, each with what it needs from those above it; the destructor stops the threads
  // (and the writer) before any room goes.
  std::unique_ptr<LoadedSpaces> spaces_;
  std::unique_ptr<MusicLibrary> music_;
  std::unique_ptr<Invitations> invitations_;
  std::unique_ptr<SessionHost> host_;
  std::unique_ptr<renders::RenderService> renders_;
  std::unique_ptr<RoutineShowcase> showcase_;  ///< after renders_: it draws through them
  std::unique_ptr<TaskThread> learner_;        ///< trains machine evaluators, one lesson at a time
  std::unique_ptr<TaskThread> exporter_;       ///< reads every raw score of a session, for its CSV
  std::unique_ptr<CandidatePictures> pictures_;
  std::unique_ptr<ServerWork> work_;
  std::unique_ptr<HttpHandlers> http_;
  std::unique_ptr<RequestRouter> router_;
};

}  // namespace odori::service

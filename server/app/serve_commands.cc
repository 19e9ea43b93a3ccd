// `odori serve`: the choreography server on one port.
#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "server/app/commands.h"
#include "server/app/data_paths.h"
#include "server/app/picture_options.h"
#include "server/app/robot_files.h"
#include "server/net/web_server.h"
#include "server/service/choreography_service.h"
#include "server/service/tokens.h"

namespace odori::app {
namespace {

struct ServeArgs {
  std::string db = "odori.sqlite";
  std::string host = "127.0.0.1";
  int port = 8080;
  std::string public_url;
  std::string web;
  std::string operator_token;
  bool demo = false;
  int render_workers = 1;
  std::string image_size = "480x480";
  std::string image_view = "three-quarter";
  std::vector<std::string> mesh_paths;
  std::string music_dir;
  protocol::Limits limits;
};

// Every connection is a descriptor: allow as many as the system lets this process have.
void RaiseDescriptorLimit() {
  rlimit limit{};
  if (getrlimit(RLIMIT_NOFILE, &limit) == 0 && limit.rlim_cur < limit.rlim_max) {
    limit.rlim_cur = limit.rlim_max;
    setrlimit(RLIMIT_NOFILE, &limit);
  }
}

int Serve(ServeArgs a) {
  RaiseDescriptorLimit();
  service::ChoreographyService::Options o;
  o.db = a.db;
  o.limits = a.limits;
  o.render_workers = a.render_workers;
  o.image_view = a.image_view;
  o.mesh_paths.assign(a.mesh_paths.begin(), a.mesh_paths.end());
  // Routine sessions name their music by file name in this folder, never by a path.
  o.music_dir = a.music_dir;
  if (o.music_dir.empty()) {
    const std::filesystem::path data = FindDataDir("");
    if (!data.empty() && std::filesystem::is_directory(data / "music"))
      o.music_dir = data / "music";
  } else if (!std::filesystem::is_directory(o.music_dir)) {
    return ReportError(Fail("--music-dir " + a.music_dir, "is not a folder"));
  }
  auto size = ParseImageSize("--image-size", a.image_size);
  if (!size.ok()) return ReportError(size.error());
  o.image_width = size->first;
  o.image_height = size->second;
  bool generated = false;
  if (a.operator_token.empty()) {
    a.operator_token = service::NewToken();
    generated = true;
  }
  o.operator_token = a.operator_token;
  const std::filesystem::path db(a.db);
  std::error_code ec;
  if (db.has_parent_path()) std::filesystem::create_directories(db.parent_path(), ec);

  net::WebServer::Options w;
  w.host = a.host;
  w.port = static_cast<std::uint16_t>(a.port);
  w.web_root = a.web;
  if (w.web_root.empty()) {
    const std::filesystem::path data = FindDataDir("");
    for (const auto& candidate : {data / ".." / "clients" / "web", data / "web"})
      if (!data.empty() && std::filesystem::exists(candidate / "index.html")) {
        w.web_root = candidate;
        break;
      }
  }
  net::WebServer server(w);
  auto port = server.Listen();
  if (!port.ok()) return ReportError(port.error());
  o.public_url =
      a.public_url.empty() ? "http://" + a.host + ":" + std::to_string(*port) : a.public_url;
  auto service = service::ChoreographyService::Start(o, server.poster());
  if (!service.ok()) return ReportError(service.error());
  for (const Error& problem : (*service)->recovery_problems())
    std::fprintf(stderr, "odori: warning: not serving %s\n", problem.ToString().c_str());

  std::printf("odori: serving on %s (database %s, %zu sessions)\n", o.public_url.c_str(),
              a.db.c_str(), (*service)->session_count());
  std::printf("operator token: %s%s\n", a.operator_token.c_str(),
              generated ? "  (new for this run; set ODORI_OPERATOR_TOKEN to keep one)" : "");
  std::printf("dashboard: %s/operator.html#token=%s\n", o.public_url.c_str(),
              a.operator_token.c_str());
  if (a.demo) {
    auto url = (*service)->PrepareDemo("demo evaluator");
    if (!url.ok()) return ReportError(url.error());
    std::printf("evaluator URL: %s\n", url->c_str());
  }
  std::printf("health: %s/healthz  metrics: %s/metrics  protocol: ws%s/ws\n", o.public_url.c_str(),
              o.public_url.c_str(), o.public_url.substr(4).c_str());
  std::fflush(stdout);
  server.Run(service->get());
  std::printf("odori: stopped; everything acknowledged is stored in %s\n", a.db.c_str());
  return 0;
}

}  // namespace

void AddServeCommands(CLI::App& app, Action* action) {
  auto args = std::make_shared<ServeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "serve", "the choreography server: scoring sessions over WebSocket, images, metrics");
  cmd->add_option("--db", args->db, "SQLite database file")
      ->envname("ODORI_DB")
      ->capture_default_str();
  cmd->add_option("--host", args->host, "address to listen on")->capture_default_str();
  cmd->add_option("--port", args->port, "port (0: any free one)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  cmd->add_option("--public-url", args->public_url,
                  "how clients reach this server (default http://HOST:PORT)");
  cmd->add_option("--web", args->web, "folder of the web client (default: the bundled one)");
  cmd->add_option("--music-dir", args->music_dir,
                  "folder of the sound files routine sessions may dance to, by file name "
                  "(routines.music; default: the data folder's music/)");
  cmd->add_option("--operator-token", args->operator_token,
                  "the operator's token, at least 16 characters (default: a new random one)")
      ->envname("ODORI_OPERATOR_TOKEN");
  cmd->add_flag("--demo", args->demo,
                "make sure a session exists and print an evaluator invitation for it");
  cmd->add_option("--render-workers", args->render_workers,
                  "threads drawing candidates (0: no images)")
      ->check(CLI::Range(0, 16))
      ->capture_default_str();
  cmd->add_option("--image-size", args->image_size,
                  "candidate pictures, WIDTHxHEIGHT (256x256 to 1920x1080)")
      ->capture_default_str();
  cmd->add_option("--image-view", args->image_view, "front, side, three-quarter or top")
      ->check(CLI::IsMember({"front", "side", "three-quarter", "top"}))
      ->capture_default_str();
  AddMeshPathOption(cmd, &args->mesh_paths);
  cmd->add_option("--max-frame-bytes", args->limits.max_frame_bytes, "largest client frame")
      ->check(CLI::Range(1024, 1 << 20))
      ->capture_default_str();
  cmd->add_option("--max-rate", args->limits.max_messages_per_second,
                  "messages per second per connection")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--idle-timeout", args->limits.idle_timeout_s,
                  "seconds of silence before a connection is closed")
      ->check(CLI::Range(2, 3600))
      ->capture_default_str();
  cmd->add_option("--max-queued", args->limits.max_queued_messages,
                  "outgoing messages a connection may leave unread")
      ->check(CLI::Range(8, 100000))
      ->capture_default_str();
  cmd->callback([args, action] { *action = [args] { return Serve(*args); }; });
}

}  // namespace odori::app

// Readiness of a routine round: how long after an operator starts a routine session the first
// and the last of its routines are in front of an evaluator, against the real `odori serve`
// over the protocol (each routine danced in Bullet before anyone is given it, its video drawn
// while the next are danced), and where the time goes (the server's own /metrics: planning and
// dancing, drawing the videos; the CPU time the server and its render workers used). Two moments
// per routine: given to the evaluator (candidates.assigned) and its video in hand (the evaluator's
// GET of it answered, which waits for the drawing). Targets: the first routine within 2 s of the
// round's start, all of them within 5 s.
//
//   routine_round_bench [--routines N] [--length N] [--rounds N]
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/child_process.h"
#include "clients/bots/bot_panel.h"
#include "clients/cli/protocol_client.h"

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

constexpr const char* kOperatorToken = "bench-operator-token-0123456789abcdef";

// GET `target` over plain HTTP/1.0 on loopback: the body, or empty on failure.
std::string HttpGet(int port, const std::string& target) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return {};
  sockaddr_in at{};
  at.sin_family = AF_INET;
  at.sin_port = htons(static_cast<std::uint16_t>(port));
  at.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string reply;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&at), sizeof at) == 0) {
    const std::string request = "GET " + target + " HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n";
    if (::send(fd, request.data(), request.size(), 0) == static_cast<ssize_t>(request.size())) {
      char buffer[8192];
      for (ssize_t n; (n = ::recv(fd, buffer, sizeof buffer, 0)) > 0;) reply.append(buffer, n);
    }
  }
  ::close(fd);
  const auto body = reply.find("\r\n\r\n");
  return body == std::string::npos ? std::string{} : reply.substr(body + 4);
}

// A counter's value off a /metrics page (0 when absent).
double Metric(const std::string& page, const std::string& name) {
  const std::string line = "\n" + name + " ";
  const auto at = page.find(line);
  return at == std::string::npos ? 0.0 : std::atof(page.c_str() + at + line.size());
}

// CPU seconds (user + system) a process and its descendants (the render workers) have used so
// far, from /proc: 0 for what cannot be read.
double TreeCpuSeconds(pid_t pid) {
  double seconds = 0.0;
  {
    std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
    std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto name_end = stat.rfind(')');  // the command's name may hold spaces
    if (name_end == std::string::npos) return 0.0;
    std::istringstream fields(stat.substr(name_end + 2));
    std::string field;
    unsigned long long utime = 0, stime = 0;
    // After the name: state is field 3; utime and stime are fields 14 and 15.
    for (int f = 3; f <= 15 && fields >> field; ++f) {
      if (f == 14) utime = std::stoull(field);
      if (f == 15) stime = std::stoull(field);
    }
    seconds = static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
  }
  std::error_code ignored;
  for (const auto& task :
       fs::directory_iterator("/proc/" + std::to_string(pid) + "/task", ignored)) {
    std::ifstream children(task.path() / "children");
    for (pid_t child; children >> child;) seconds += TreeCpuSeconds(child);
  }
  return seconds;
}

// How long an animated WebP plays: the sum of its frames' durations (ANMF chunks), 0 if it
// is not one.
double WebpSeconds(const std::string& webp) {
  if (webp.size() < 12 || webp.compare(0, 4, "RIFF") != 0 || webp.compare(8, 4, "WEBP") != 0)
    return 0.0;
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(webp[i]); };
  const auto u24 = [&](std::size_t i) { return byte(i) | byte(i + 1) << 8 | byte(i + 2) << 16; };
  double ms = 0.0;
  for (std::size_t at = 12; at + 8 <= webp.size();) {
    const std::size_t size = u24(at + 4) | static_cast<std::size_t>(byte(at + 7)) << 24;
    // ANMF payload: x, y, width - 1, height - 1, duration (3 bytes each), flags.
    if (webp.compare(at, 4, "ANMF") == 0 && at + 8 + 15 <= webp.size()) ms += u24(at + 8 + 12);
    at += 8 + size + (size & 1);
  }
  return ms / 1000.0;
}

// An evaluator who watches each routine's video once through as soon as it is in hand, one
// after the other, and scores in no time: how long it waits for videos after the first.
// `videos`: (in hand at, plays for), in the order given.
double WaitAfterTheFirst(const std::vector<std::pair<double, double>>& videos) {
  double waited = 0.0, free_at = 0.0;
  for (std::size_t k = 0; k < videos.size(); ++k) {
    const auto [ready, plays] = videos[k];
    if (k > 0 && ready > free_at) waited += ready - free_at;
    free_at = std::max(free_at, ready) + plays;
  }
  return waited;
}

struct Round {
  double first = 0.0, last = 0.0;    ///< s from the start to the first and last routine assigned
  double first_video = 0.0, last_video = 0.0;  ///< ... and to the first and last video in hand
  int videos = 0;
  int shown = 0;                     ///< routines in front of the evaluator
  double dance = 0.0, render = 0.0;  ///< the server's wall time over the round's routines
  int danced = 0;
  double cpu = 0.0;  ///< CPU s the server and its render workers used from start to last video
  double plays = 0.0;   ///< s the round's videos play, together
  double waited = 0.0;  ///< see WaitAfterTheFirst
};

std::optional<Round> RunRound(const std::string& url, int port, pid_t server,
                              const std::string& space, int routines, int length,
                              std::uint64_t seed) {
  odori::client::ProtocolClient::Options o;
  o.url = url;
  o.token = kOperatorToken;
  o.client_name = "routine_round_bench";
  auto op = odori::client::ProtocolClient::Connect(o);
  if (!op.ok()) return std::nullopt;
  auto created = (*op)->Request("session.create", {{"space", space},
                                                   {"population", routines},
                                                   {"generations", 1},
                                                   {"seed", seed},
                                                   {"routines", {{"length", length}}}});
  if (!created.ok()) {
    std::fprintf(stderr, "routine_round_bench: %s\n", created.error().ToString().c_str());
    return std::nullopt;
  }
  const std::string session = (*created)["session"].get<std::string>();
  auto invite = (*op)->Request("invite.create", {{"session", session}, {"name", "evaluator"}});
  if (!invite.ok()) return std::nullopt;
  odori::client::ProtocolClient::Options e = o;
  e.token = (*invite)["token"].get<std::string>();
  e.client_name = "routine_round_bench evaluator";
  auto evaluator = odori::client::ProtocolClient::Connect(e);
  if (!evaluator.ok() || !(*evaluator)->Follow(session, 0).ok()) return std::nullopt;
  const std::string before = HttpGet(port, "/metrics");
  const double cpu_before = TreeCpuSeconds(server);
  const auto start = Clock::now();
  if (!(*op)->Request("session.control", {{"session", session}, {"action", "start"}}).ok())
    return std::nullopt;
  Round round;
  std::vector<double> assigned;
  // Each routine's video fetched as the evaluator's page does, as soon as it is given.
  std::mutex fetched_mutex;
  std::vector<double> fetched;
  std::vector<std::pair<double, double>> in_hand;  // by place given: (at, plays for)
  struct Fetchers {  // joined on every way out, before what they write goes
    std::vector<std::thread> threads;
    ~Fetchers() {
      for (std::thread& t : threads)
        if (t.joinable()) t.join();
    }
  } fetchers;
  while (round.shown < routines) {
    auto event = (*evaluator)->NextEvent(std::chrono::seconds(120));
    if (!event.ok()) {
      std::fprintf(stderr, "routine_round_bench: %s\n", event.error().ToString().c_str());
      return std::nullopt;
    }
    if ((*event)["name"] != "candidates.assigned") continue;
    const double at = std::chrono::duration<double>(Clock::now() - start).count();
    const json& data = (*event)["data"];
    const auto order = data["order"].size();
    for (std::size_t k = static_cast<std::size_t>(round.shown); k < order; ++k) {
      assigned.push_back(at);
      {
        std::lock_guard lock(fetched_mutex);  // the fetchers write into it
        in_hand.emplace_back(0.0, 0.0);
      }
      const std::string video = data["images"][k].get<std::string>() + "?token=" + e.token;
      fetchers.threads.emplace_back([&, video, k] {
        const std::string body = HttpGet(port, video);
        const double done = std::chrono::duration<double>(Clock::now() - start).count();
        const double plays = WebpSeconds(body);
        std::lock_guard lock(fetched_mutex);
        if (plays > 0) fetched.push_back(done);  // an animated WebP
        in_hand[k] = {done, plays};
      });
    }
    round.shown = static_cast<int>(std::max<std::size_t>(order, round.shown));
  }
  for (std::thread& t : fetchers.threads) t.join();
  round.cpu = TreeCpuSeconds(server) - cpu_before;
  round.first = assigned.front();
  round.last = assigned.back();
  for (const auto& [at, plays] : in_hand) round.plays += plays;
  round.waited = WaitAfterTheFirst(in_hand);
  std::sort(fetched.begin(), fetched.end());
  round.videos = static_cast<int>(fetched.size());
  if (!fetched.empty()) {
    round.first_video = fetched.front();
    round.last_video = fetched.back();
  }
  const std::string after = HttpGet(port, "/metrics");
  round.dance = Metric(after, "odori_routine_dance_seconds_total") -
                Metric(before, "odori_routine_dance_seconds_total");
  round.render = Metric(after, "odori_routine_render_seconds_total") -
                 Metric(before, "odori_routine_render_seconds_total");
  round.danced = static_cast<int>(Metric(after, "odori_routines_danced_total") -
                                  Metric(before, "odori_routines_danced_total"));
  // Closed so that the next round starts on a quiet server; a refusal changes nothing measured.
  (void)(*op)->Request("session.control", {{"session", session}, {"action", "close"}});
  (*evaluator)->Close();
  (*op)->Close();
  return round;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int routines = 8, length = 6, rounds = 3;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    const int v = std::atoi(argv[i + 1]);
    if (flag == "--routines")
      routines = v;
    else if (flag == "--length")
      length = v;
    else if (flag == "--rounds")
      rounds = v;
    else {
      std::fprintf(stderr, "usage: routine_round_bench [--routines N] [--length N] [--rounds N]\n");
      return 2;
    }
  }
  const fs::path dir =
      fs::temp_directory_path() / ("odori-routine-round-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string db = (dir / "odori.sqlite").string();
  if (std::system(
          (std::string(ODORI_BENCH_ODORI) + " space demo --db " + db + " >/dev/null").c_str()) !=
      0) {
    std::fprintf(stderr, "routine_round_bench: odori space demo failed\n");
    return 1;
  }
  const odori::bench::Child server = odori::bench::Spawn(
      {ODORI_BENCH_ODORI, "serve", "--db", db, "--port", "0", "--operator-token", kOperatorToken},
      "odori: serving on http://127.0.0.1:");
  const std::string url = "ws://127.0.0.1:" + std::to_string(server.port) + "/ws";
  // Routines are composed from scored postures: a posture session scored by simulated
  // evaluators leaves them.
  std::string space;
  {
    odori::client::ProtocolClient::Options o;
    o.url = url;
    o.token = kOperatorToken;
    auto op = odori::client::ProtocolClient::Connect(o);
    json limbs = json::array();
    if (op.ok())
      if (auto spaces = (*op)->Request("space.list"); spaces.ok() && !(*spaces)["spaces"].empty()) {
        space = (*spaces)["spaces"][0]["space"].get<std::string>();
        for (const json& l : (*spaces)["spaces"][0]["limbs"])
          if (l.value("free", false) && l.value("elements", 0) > 1) limbs.push_back(l["limb"]);
      }
    std::string session;
    if (!space.empty() && !limbs.empty())
      if (auto created = (*op)->Request("session.create", {{"space", space},
                                                           {"limbs", limbs},
                                                           {"population", 6},
                                                           {"generations", 1},
                                                           {"seed", 1}});
          created.ok() && (*op)
                              ->Request("session.control",
                                        {{"session", (*created)["session"]}, {"action", "start"}})
                              .ok())
        session = (*created)["session"].get<std::string>();
    odori::bots::BotOptions bots;
    bots.url = url;
    bots.session = session;
    bots.operator_token = kOperatorToken;
    bots.count = 2;
    if (session.empty() || !odori::bots::RunBots(bots).ok()) space.clear();
  }
  if (space.empty()) {
    odori::bench::Stop(server);
    std::fprintf(stderr, "routine_round_bench: no scored postures to compose routines from\n");
    return 1;
  }
  std::printf(
      "routine rounds: %d routines of %d steps, each danced in Bullet before an evaluator is "
      "given it and drawn as a video while the next are danced; %d rounds, %u cores, one "
      "evaluator over the protocol\n",
      routines, length, rounds, std::thread::hardware_concurrency());
  std::vector<double> first, last, first_video, last_video, dance, render, cpu, waited;
  for (int r = 0; r < rounds; ++r) {
    const auto round = RunRound(url, server.port, server.pid, space, routines, length, 100 + r);
    if (!round) {
      odori::bench::Stop(server);
      return 1;
    }
    std::printf(
        "  round %d: first routine given at %.2f s, all %d at %.2f s; first video in hand at "
        "%.2f s, all %d at %.2f s; the server danced %d routines in %.2f s (summed over its "
        "dancers) and drew their videos in %.2f s (the frames on the render workers), using "
        "%.1f CPU s with its render workers; the videos play %.1f s together, and an evaluator "
        "watching each once through as it comes waits %.2f s after the first\n",
        r + 1, round->first, round->shown, round->last, round->first_video, round->videos,
        round->last_video, round->danced, round->dance, round->render, round->cpu, round->plays,
        round->waited);
    first.push_back(round->first);
    last.push_back(round->last);
    first_video.push_back(round->first_video);
    last_video.push_back(round->last_video);
    dance.push_back(round->danced > 0 ? round->dance / round->danced : 0.0);
    render.push_back(round->danced > 0 ? round->render / round->danced : 0.0);
    cpu.push_back(round->cpu);
    waited.push_back(round->waited);
  }
  odori::bench::Stop(server);
  fs::remove_all(dir);
  std::printf(
      "per routine (median over rounds): %.2f s planning and dancing, %.2f s drawing its "
      "video (wall time, sharing the cores); a round used %.1f CPU s (median), so on %u cores "
      "no order of the work brings the last video in before %.1f s\n",
      Median(dance), Median(render), Median(cpu), std::thread::hardware_concurrency(),
      Median(cpu) / std::max(1u, std::thread::hardware_concurrency()));
  std::printf("BM_RoutineRoundFirstShown  %.2f s (median of %d rounds)   target < 2 s\n",
              Median(first), rounds);
  std::printf("BM_RoutineRoundFirstVideo  %.2f s (median of %d rounds)   target < 2 s\n",
              Median(first_video), rounds);
  std::printf("BM_RoutineRoundAllShown    %.2f s (median of %d rounds)   target < 5 s\n",
              Median(last), rounds);
  std::printf("BM_RoutineRoundAllVideos   %.2f s (median of %d rounds)   target < 5 s\n",
              Median(last_video), rounds);
  std::printf(
      "BM_RoutineRoundWatcherWaits %.2f s (median of %d rounds)   waiting for videos after the "
      "first, watching each once through\n",
      Median(waited), rounds);
  return 0;
}

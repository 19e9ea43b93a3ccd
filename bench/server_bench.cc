// The server under load, next to a bare Boost.Beast echo server in the same run: score round
// trips (p50, p99) and scores per second with 200 concurrent scripted evaluators on loopback,
// every score durable before it is acknowledged: closed loop (as fast as replies come: the
// throughput) and paced (a steady 2,000 scores/s in total, ten per evaluator per second: the
// latency a busy panel sees); then the server's memory with 1,000 idle connections. Targets: p99
// under 5 ms, at least 30% of the echo's round trips per second. The closed loops run in rounds,
// echo then odori, and the ratio is the median round's. Both servers are child processes
// with one I/O thread; the clients share this process's one. Also measured: how long the disk
// under the database takes to sync one write, the floor under a durable score's latency; how
// long the server's own commits took during the paced load (from its /metrics); and the paced
// load again while an operator downloads every raw score (scores.csv) of the session.
//
//   server_bench [--evaluators N] [--rounds N] [--scores-each N] [--paced-each N]
//                [--paced-rate R] [--idle N]
//   server_bench --echo-server      (what the bench runs as its echo child)
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/child_process.h"

namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr const char* kOperatorToken = "bench-operator-token-0123456789abcdef";

// --- the echo child ------------------------------------------------------------------------------

class EchoSession : public std::enable_shared_from_this<EchoSession> {
 public:
  explicit EchoSession(tcp::socket s) : ws_(std::move(s)) {}
  void Start() {
    ws_.async_accept([self = shared_from_this()](beast::error_code ec) {
      if (!ec) self->Read();
    });
  }

 private:
  void Read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return;
      self->ws_.text(self->ws_.got_text());
      self->ws_.async_write(self->buffer_.data(), [self](beast::error_code e, std::size_t) {
        if (e) return;
        self->buffer_.consume(self->buffer_.size());
        self->Read();
      });
    });
  }
  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_;
};

int RunEchoServer() {
  asio::io_context io{1};
  tcp::acceptor acceptor(io, tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
  std::printf("echo on %u\n", acceptor.local_endpoint().port());
  std::fflush(stdout);
  std::function<void()> accept = [&] {
    acceptor.async_accept([&](beast::error_code ec, tcp::socket s) {
      if (!ec) {
        s.set_option(tcp::no_delay(true));
        std::make_shared<EchoSession>(std::move(s))->Start();
      }
      accept();
    });
  };
  accept();
  io.run();
  return 0;
}

// --- child processes -----------------------------------------------------------------------------

using odori::bench::Child;
using odori::bench::Spawn;
using odori::bench::Stop;

double RssMiB(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  while (in >> key) {
    if (key == "VmRSS:") {
      double kib = 0;
      in >> kib;
      return kib / 1024.0;
    }
    in.ignore(1 << 12, '\n');
  }
  return 0.0;
}

// CPU seconds (user and system, every thread) a process has used so far.
double CpuSeconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t close = stat.rfind(')');  // the command name may hold spaces
  if (close == std::string::npos) return 0.0;
  std::istringstream fields(stat.substr(close + 2));
  std::string skip;
  for (int i = 3; i < 14; ++i) fields >> skip;  // fields 3-13
  double user = 0, system = 0;
  fields >> user >> system;
  return (user + system) / static_cast<double>(sysconf(_SC_CLK_TCK));
}
double CpuSeconds() { return CpuSeconds(getpid()); }

// --- the disk ------------------------------------------------------------------------------------

// What one durable write costs on the database's file system, measured as SQLite's commit pays
// it (a page written, then fdatasync), for as long as `seconds`: the floor under a durable
// score's latency, and its hiccups, which no server can hide.
struct SyncFigures {
  double p50_us = 0, p99_us = 0, max_us = 0;
  std::size_t samples = 0, over_5ms = 0;
};

SyncFigures MeasureSync(const std::filesystem::path& dir, double seconds) {
  SyncFigures f;
  const std::string file = (dir / "sync-probe").string();
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  if (fd < 0) return f;
  std::vector<double> took;
  const std::string page(4096, 'p');
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  for (off_t at = 0; Clock::now() < end; at = (at + 4096) % (4 << 20)) {
    if (::pwrite(fd, page.data(), page.size(), at) != static_cast<ssize_t>(page.size())) break;
    const auto t0 = Clock::now();
    if (::fdatasync(fd) != 0) break;
    took.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  ::close(fd);
  std::filesystem::remove(file);
  if (took.empty()) return f;
  std::sort(took.begin(), took.end());
  f.samples = took.size();
  f.p50_us = took[took.size() / 2];
  f.p99_us = took[took.size() * 99 / 100];
  f.max_us = took.back();
  f.over_5ms = static_cast<std::size_t>(
      took.end() - std::upper_bound(took.begin(), took.end(), 5000.0));
  return f;
}

// --- the server's own account of its commits ----------------------------------------------------

// A histogram read off GET /metrics: the cumulative count at each bound, "+Inf" last.
struct Histogram {
  std::map<double, double> at_most;  // bound (seconds) -> count
  double count = 0;
  // The change since `before`.
  Histogram Since(const Histogram& before) const {
    Histogram d = *this;
    for (auto& [bound, n] : d.at_most) {
      auto it = before.at_most.find(bound);
      if (it != before.at_most.end()) n -= it->second;
    }
    d.count -= before.count;
    return d;
  }
  // The smallest bound within which `share` of the observations fall (infinity if none).
  double Within(double share) const {
    for (const auto& [bound, n] : at_most)
      if (n >= share * count) return bound;
    return std::numeric_limits<double>::infinity();
  }
  double Over(double bound) const {
    auto it = at_most.find(bound);
    return it == at_most.end() ? count : count - it->second;
  }
};

// The body of GET `target` on the server (empty unless it answers 200).
std::string HttpGet(asio::io_context& io, int port, const std::string& target) {
  namespace http = beast::http;
  beast::tcp_stream stream(io);
  stream.connect(
      tcp::endpoint(asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)));
  http::request<http::empty_body> request(http::verb::get, target, 11);
  request.set(http::field::host, "127.0.0.1");
  http::write(stream, request);
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.body_limit(1u << 30);
  http::read(stream, buffer, parser);
  return parser.get().result() == http::status::ok ? parser.get().body() : std::string();
}

// Reads histogram `name` off a /metrics page.
Histogram ReadHistogram(const std::string& page, const std::string& name) {
  Histogram h;
  std::istringstream lines(page);
  const std::string bucket = name + "_bucket{le=\"", total = name + "_count ";
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(bucket, 0) == 0) {
      const std::size_t quote = line.find('"', bucket.size());
      const std::string bound = line.substr(bucket.size(), quote - bucket.size());
      if (bound != "+Inf")
        h.at_most[std::stod(bound)] = std::stod(line.substr(line.rfind(' ') + 1));
    } else if (line.rfind(total, 0) == 0) {
      h.count = std::stod(line.substr(total.size()));
    }
  }
  return h;
}

std::string Bound(double seconds) {
  if (std::isinf(seconds)) return "over 1 s";
  char text[32];
  std::snprintf(text, sizeof text, "%g ms", seconds * 1000.0);
  return text;
}

// --- clients -------------------------------------------------------------------------------------

using Stream = websocket::stream<beast::tcp_stream>;

std::unique_ptr<Stream> Connect(asio::io_context& io, int port) {
  auto ws = std::make_unique<Stream>(io);
  tcp::resolver resolver(io);
  beast::get_lowest_layer(*ws).connect(
      tcp::endpoint(asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)));
  beast::get_lowest_layer(*ws).socket().set_option(tcp::no_delay(true));
  ws->read_message_max(64u << 20);
  ws->handshake("127.0.0.1", "/ws");
  ws->text(true);
  return ws;
}

// Sends a request and reads frames until its reply; events seen on the way go to `events`.
json Call(Stream& ws, json request, std::vector<json>* events = nullptr) {
  ws.write(asio::buffer(request.dump()));
  for (;;) {
    beast::flat_buffer b;
    ws.read(b);
    json m = json::parse(beast::buffers_to_string(b.data()));
    if (m["type"] == "event") {
      if (events) events->push_back(std::move(m));
      continue;
    }
    if (m.value("id", "") == request["id"]) return m;
  }
}

// One closed-loop client: sends a frame, waits for the frame that answers it, records the
// round trip, repeats.
class LoopClient : public std::enable_shared_from_this<LoopClient> {
 public:
  LoopClient(std::unique_ptr<Stream> ws, std::function<std::string(int)> frame,
             std::function<bool(std::string_view, int)> answers, int warmup,
             std::vector<double>* rtts)
      : ws_(std::move(ws)),
        frame_(std::move(frame)),
        answers_(std::move(answers)),
        warmup_(warmup),
        rtts_(rtts),
        timer_(ws_->get_executor()) {}

  /// Sends `frames` more frames. Closed loop (interval 0): the next as soon as the reply is in.
  /// Paced: the k-th at offset + k * interval, as a panel scoring at a steady rate would. The
  /// first `warmup` of each run are not recorded.
  void Start(int frames, std::chrono::microseconds interval, std::chrono::microseconds offset) {
    interval_ = interval;
    from_ = i_;
    count_ = i_ + frames;
    begin_ = Clock::now() + offset;
    Next();
  }

 private:
  void Next() {
    if (i_ == count_) return;
    if (interval_.count() == 0) return Send();
    timer_.expires_at(begin_ + interval_ * (i_ - from_));
    timer_.async_wait([self = shared_from_this()](beast::error_code ec) {
      if (!ec) self->Send();
    });
  }
  void Send() {
    out_ = frame_(i_);
    sent_ = Clock::now();
    ws_->async_write(asio::buffer(out_),
                     [self = shared_from_this()](beast::error_code ec, std::size_t) {
                       if (!ec) self->Read();
                     });
  }
  void Read() {
    buffer_.clear();
    ws_->async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) {
        std::fprintf(stderr, "server_bench: a client lost its connection: %s\n",
                     ec.message().c_str());
        return;
      }
      const auto d = self->buffer_.cdata();
      if (!self->answers_(std::string_view(static_cast<const char*>(d.data()), d.size()), self->i_))
        return self->Read();  // an event before the reply
      if (self->i_ - self->from_ >= self->warmup_)
        self->rtts_->push_back(std::chrono::duration<double>(Clock::now() - self->sent_).count());
      ++self->i_;
      self->Next();
    });
  }

  std::unique_ptr<Stream> ws_;
  std::function<std::string(int)> frame_;
  std::function<bool(std::string_view, int)> answers_;
  int warmup_, count_ = 0, i_ = 0;
  std::vector<double>* rtts_;
  std::string out_;
  beast::flat_buffer buffer_;
  Clock::time_point sent_, begin_;
  asio::steady_timer timer_;
  std::chrono::microseconds interval_{};
  int from_ = 0;
};

struct Figures {
  double per_second = 0, p50_us = 0, p99_us = 0;
  std::size_t samples = 0;
};

Figures Summarise(std::vector<double> rtts, double seconds) {
  Figures f;
  f.samples = rtts.size();
  std::sort(rtts.begin(), rtts.end());
  if (rtts.empty()) return f;
  f.per_second = static_cast<double>(rtts.size()) / seconds;
  f.p50_us = rtts[rtts.size() / 2] * 1e6;
  f.p99_us = rtts[std::min(rtts.size() - 1, rtts.size() * 99 / 100)] * 1e6;
  return f;
}

std::string ScoreFrame(const std::string& session, const std::string& candidate,
                       const std::string& score_id, int request) {
  return "{\"type\":\"score.submit\",\"id\":\"q" + std::to_string(request) + "\",\"session\":\"" +
         session + "\",\"candidate\":\"" + candidate + "\",\"score_id\":\"" + score_id +
         "\",\"scores\":{\"basic feature retention\":" + std::to_string(1 + request % 10) +
         ",\"innovation\":" + std::to_string(1 + (request * 7) % 10) + "}}";
}

// Runs every client to `until` frames, closed loop (rate 0) or paced at `rate` frames per
// second in total, spread evenly over the clients.
Figures RunLoad(asio::io_context& io, std::vector<std::shared_ptr<LoopClient>>& clients,
                std::vector<double>& rtts, int frames, double rate) {
  rtts.clear();
  const auto start = Clock::now();
  const auto n = static_cast<double>(clients.size());
  const std::chrono::microseconds interval(rate > 0 ? static_cast<long>(1e6 * n / rate) : 0);
  for (std::size_t k = 0; k < clients.size(); ++k)
    clients[k]->Start(frames, interval,
                      std::chrono::microseconds(static_cast<long>(
                          static_cast<double>(interval.count()) * static_cast<double>(k) / n)));
  io.run();
  io.restart();
  return Summarise(rtts, std::chrono::duration<double>(Clock::now() - start).count());
}

// One closed-loop run of a set of clients: its figures and the CPU both sides used.
struct ClosedRun {
  Figures figures;
  double server_cpu = 0, client_cpu = 0;  // seconds
};

ClosedRun RunClosed(asio::io_context& io, std::vector<std::shared_ptr<LoopClient>>& clients,
                    std::vector<double>& rtts, int frames, pid_t server) {
  ClosedRun run;
  const double server0 = CpuSeconds(server), client0 = CpuSeconds();
  run.figures = RunLoad(io, clients, rtts, frames, 0);
  run.server_cpu = CpuSeconds(server) - server0;
  run.client_cpu = CpuSeconds() - client0;
  return run;
}

int RunBench(int evaluators, int rounds, int scores_each, int paced_each, double paced_rate,
             int idle) {
  const std::string self = std::filesystem::canonical("/proc/self/exe").string();
  rlimit nofile{};
  getrlimit(RLIMIT_NOFILE, &nofile);
  nofile.rlim_cur = nofile.rlim_max;
  setrlimit(RLIMIT_NOFILE, &nofile);
  const int warmup = std::min(5, scores_each / 4);
  asio::io_context io{1};

  // 1. The bare echo server, its clients connected.
  Child echo_server = Spawn({self, "--echo-server"}, "echo on ");
  std::vector<double> echo_rtts;
  std::vector<std::shared_ptr<LoopClient>> echo_clients;
  const std::string sample = ScoreFrame("s1", "g0c123", "e0123456789ab-123", 12345);
  for (int e = 0; e < evaluators; ++e)
    echo_clients.push_back(std::make_shared<LoopClient>(
        Connect(io, echo_server.port), [&](int) { return sample; },
        [](std::string_view, int) { return true; }, warmup, &echo_rtts));

  // 2. odori serve on a fresh database with the demo space, its evaluators connected.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("odori-server-bench-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const SyncFigures sync = MeasureSync(dir, 3.0);
  const std::string db = (dir / "odori.sqlite").string();
  const std::string demo =
      std::string(ODORI_BENCH_ODORI) + " space demo --db " + db + " > /dev/null";
  if (std::system(demo.c_str()) != 0) {
    std::fprintf(stderr, "server_bench: %s failed\n", demo.c_str());
    return 1;
  }
  setenv("ODORI_OPERATOR_TOKEN", kOperatorToken, 1);
  Child server = Spawn({ODORI_BENCH_ODORI, "serve", "--db", db, "--port", "0", "--render-workers",
                        "0", "--max-rate", "100000", "--max-queued", "4096"},
                       "serving on http://127.0.0.1:");
  const double rss_start = RssMiB(server.pid);
  std::string session;
  std::vector<std::string> tokens;
  {
    auto op = Connect(io, server.port);
    Call(*op, {{"type", "hello"}, {"id", "h"}, {"protocol", 1}, {"token", kOperatorToken}});
    // A population large enough that no generation ends during the run.
    json limbs = json::array({"L1", "L2"});
    auto created = Call(*op, {{"type", "session.create"},
                              {"id", "c"},
                              {"space", "nao-tibetan-tap"},
                              {"limbs", limbs},
                              {"population", 1000},
                              {"generations", 2},
                              {"seed", 1}});
    if (created["type"] != "result") {
      std::fprintf(stderr, "server_bench: session.create failed: %s\n", created.dump().c_str());
      return 1;
    }
    session = created["result"]["session"];
    for (int e = 0; e < evaluators; ++e) {
      auto invite = Call(*op, {{"type", "invite.create"},
                               {"id", "i" + std::to_string(e)},
                               {"session", session},
                               {"name", "bot " + std::to_string(e)}});
      tokens.push_back(invite["result"]["token"]);
    }
    Call(*op,
         {{"type", "session.control"}, {"id", "s"}, {"session", session}, {"action", "start"}});
    op->close(websocket::close_code::normal);
  }
  std::vector<double> score_rtts;
  std::vector<std::shared_ptr<LoopClient>> clients;
  for (int e = 0; e < evaluators; ++e) {
    auto ws = Connect(io, server.port);
    Call(*ws, {{"type", "hello"}, {"id", "h"}, {"protocol", 1}, {"token", tokens[e]}});
    std::vector<json> events;
    Call(*ws, {{"type", "events.resume"}, {"id", "r"}, {"session", session}, {"after_seq", 0}},
         &events);
    std::vector<std::string> order;
    for (const json& ev : events)
      if (ev["name"] == "candidates.assigned")
        order = ev["data"]["order"].get<std::vector<std::string>>();
    auto frame = [session, order, e](int i) {
      return ScoreFrame(session, order[static_cast<std::size_t>(i)],
                        "b" + std::to_string(e) + "-" + std::to_string(i), i);
    };
    auto answers = [](std::string_view text, int i) {
      return text.find("\"type\":\"result\"") != std::string_view::npos &&
             text.find("\"id\":\"q" + std::to_string(i) + "\"") != std::string_view::npos;
    };
    clients.push_back(
        std::make_shared<LoopClient>(std::move(ws), frame, answers, warmup, &score_rtts));
  }

  // 3. Closed loops, echo and odori in turn, so that both meet the machine in the same state:
  // on a shared machine one run of each alone swings the ratio from 18% to 42%.
  std::vector<ClosedRun> echo_runs, score_runs;
  for (int r = 0; r < rounds; ++r) {
    echo_runs.push_back(RunClosed(io, echo_clients, echo_rtts, scores_each, echo_server.pid));
    score_runs.push_back(RunClosed(io, clients, score_rtts, scores_each, server.pid));
  }
  // 4. Paced, the same way.
  const Figures echo_paced = RunLoad(io, echo_clients, echo_rtts, paced_each, paced_rate);
  const std::string metrics_before = HttpGet(io, server.port, "/metrics");
  const Figures paced = RunLoad(io, clients, score_rtts, paced_each, paced_rate);
  const std::string metrics_after = HttpGet(io, server.port, "/metrics");
  const Histogram commits = ReadHistogram(metrics_after, "odori_commit_seconds")
                                .Since(ReadHistogram(metrics_before, "odori_commit_seconds"));
  const Histogram writer_checkpoints =
      ReadHistogram(metrics_after, "odori_writer_checkpoint_seconds")
          .Since(ReadHistogram(metrics_before, "odori_writer_checkpoint_seconds"));
  const double rss_busy = RssMiB(server.pid);
  echo_clients.clear();
  Stop(echo_server);

  // 5. Memory with many idle connections (each has said hello), the evaluators' still open.
  std::vector<std::unique_ptr<Stream>> idle_links;
  const double rss_before = RssMiB(server.pid);
  for (int i = 0; i < idle; ++i) {
    idle_links.push_back(Connect(io, server.port));
    Call(*idle_links.back(),
         {{"type", "hello"}, {"id", "h"}, {"protocol", 1}, {"token", kOperatorToken}});
  }
  const double rss_after = RssMiB(server.pid);
  idle_links.clear();
  // 6. Scoring goes on, paced as before, while an operator downloads every raw score of the
  // session (after the memory figures: the export's freed buffers would be lent to the idle
  // connections).
  std::string csv;
  double export_ms = 0;
  std::thread exporter([&] {
    asio::io_context own;
    const auto start = Clock::now();
    csv = HttpGet(own, server.port,
                  "/sessions/" + session + "/scores.csv?token=" + kOperatorToken);
    export_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  });
  const Figures during_export = RunLoad(io, clients, score_rtts, paced_each, paced_rate);
  exporter.join();
  clients.clear();
  const auto csv_rows = std::count(csv.begin(), csv.end(), '\n');
  Stop(server);
  std::filesystem::remove_all(dir);

  std::printf(
      "server_bench: %d concurrent clients on loopback; closed loop, %d rounds of %d round trips "
      "per client (%d warm-up not counted), echo then odori in each:\n",
      evaluators, rounds, scores_each, warmup);
  // Both closed loops made this many round trips, warm-up included, as the CPU time is.
  const double trips = static_cast<double>(evaluators) * scores_each;
  std::vector<double> shares;
  for (int r = 0; r < rounds; ++r) {
    const ClosedRun& e = echo_runs[static_cast<std::size_t>(r)];
    const ClosedRun& o = score_runs[static_cast<std::size_t>(r)];
    shares.push_back(e.figures.per_second > 0
                         ? 100.0 * o.figures.per_second / e.figures.per_second
                         : 0.0);
    std::printf("  round %d:\n", r + 1);
    std::printf(
        "    bare Beast echo     %8.0f round trips/s  p50 %7.0f us  p99 %7.0f us  (%zu)  CPU "
        "%3.0f us + its clients %3.0f us\n",
        e.figures.per_second, e.figures.p50_us, e.figures.p99_us, e.figures.samples,
        1e6 * e.server_cpu / trips, 1e6 * e.client_cpu / trips);
    std::printf(
        "    odori score.submit  %8.0f scores/s       p50 %7.0f us  p99 %7.0f us  (%zu)  CPU "
        "%3.0f us + its clients %3.0f us  = %.0f%% of the echo\n",
        o.figures.per_second, o.figures.p50_us, o.figures.p99_us, o.figures.samples,
        1e6 * o.server_cpu / trips, 1e6 * o.client_cpu / trips, shares.back());
  }
  std::printf("  (CPU per round trip, user and system, on 2 cores shared by both sides)\n");
  std::printf("  paced at %.0f/s in total (%d each):\n", paced_rate, paced_each);
  std::printf("  bare Beast echo       %8.0f round trips/s  p50 %7.0f us  p99 %7.0f us  (%zu)\n",
              echo_paced.per_second, echo_paced.p50_us, echo_paced.p99_us, echo_paced.samples);
  std::printf("  odori score.submit    %8.0f scores/s       p50 %7.0f us  p99 %7.0f us  (%zu)\n",
              paced.per_second, paced.p50_us, paced.p99_us, paced.samples);
  std::printf(
      "  the disk under both: a 4 KiB write and fdatasync p50 %.0f us  p99 %.0f us  max %.1f ms  "
      "(%zu in 3 s, %zu over 5 ms)\n",
      sync.p50_us, sync.p99_us, sync.max_us / 1000.0, sync.samples, sync.over_5ms);
  std::printf(
      "  the server's commits during the paced load (its /metrics): %.0f transactions, 99%% "
      "within %s, %.0f over 5 ms, the slowest within %s; the writer's own checkpoint work: %.0f "
      "times, %.0f over 5 ms\n",
      commits.count, Bound(commits.Within(0.99)).c_str(), commits.Over(0.005),
      Bound(commits.Within(1.0)).c_str(), writer_checkpoints.count,
      writer_checkpoints.Over(0.005));
  std::vector<double> sorted = shares;
  std::sort(sorted.begin(), sorted.end());
  std::printf(
      "  durable scores at %.0f%% of the echo's rate, closed loop (median of %d rounds, lowest "
      "%.0f%%; target >= 30%%); paced p99 %.2f ms (target < 5 ms)\n",
      sorted[sorted.size() / 2], rounds, sorted.front(), paced.p99_us / 1000.0);
  std::printf(
      "  the export of every raw score (scores.csv, read on a thread of its own): %ld rows, "
      "%.1f MiB in %.0f ms; meanwhile, paced as above: p50 %.0f us  p99 %.0f us  (%zu)\n",
      static_cast<long>(csv_rows) - 1, csv.size() / 1048576.0, export_ms,
      during_export.p50_us, during_export.p99_us, during_export.samples);
  std::printf(
      "  server memory: %.1f MiB at start, %.1f MiB after the load (a 1,000-candidate "
      "generation, %d evaluators, every score and event kept), %.1f MiB with %d more idle "
      "connections (%.1f KiB per connection)\n",
      rss_start, rss_busy, evaluators, rss_after, idle,
      idle > 0 ? (rss_after - rss_before) * 1024.0 / idle : 0.0);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int evaluators = 200, rounds = 5, scores_each = 100, paced_each = 100, idle = 1000;
  double paced_rate = 2000;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--echo-server") return RunEchoServer();
    if (i + 1 < argc && a == "--evaluators")
      evaluators = std::atoi(argv[++i]);
    else if (i + 1 < argc && a == "--rounds")
      rounds = std::atoi(argv[++i]);
    else if (i + 1 < argc && a == "--scores-each")
      scores_each = std::atoi(argv[++i]);
    else if (i + 1 < argc && a == "--idle")
      idle = std::atoi(argv[++i]);
    else if (i + 1 < argc && a == "--paced-each")
      paced_each = std::atoi(argv[++i]);
    else if (i + 1 < argc && a == "--paced-rate")
      paced_rate = std::atof(argv[++i]);
    else {
      std::fprintf(stderr,
                   "usage: server_bench [--evaluators N] [--rounds N] [--scores-each N] "
                   "[--paced-each N] [--paced-rate PER_S] [--idle N]\n");
      return 2;
    }
  }
  // Each evaluator scores distinct candidates of one 1,000-candidate generation.
  if (evaluators < 1 || rounds < 1 || scores_each < 8 || paced_each < 8 ||
      rounds * scores_each + 2 * paced_each > 1000 || !(paced_rate > 0) || idle < 0) {
    std::fprintf(stderr,
                 "server_bench: evaluators and rounds >= 1, scores-each and paced-each >= 8 with "
                 "rounds x scores-each + 2 x paced-each at most 1000, paced-rate > 0, "
                 "idle >= 0\n");
    return 2;
  }
  return RunBench(evaluators, rounds, scores_each, paced_each, paced_rate, idle);
}

#include "renders/render_process.h"

#include <spawn.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "renders/render_wire.h"

extern char** environ;

namespace odori::renders {
namespace {

// The worker's end of the socket pair is this descriptor in the worker.
constexpr int kWorkerSocketFd = 3;

std::string Describe(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("was killed by ") + strsignal(WTERMSIG(status));
  return "stopped";
}

}  // namespace

std::optional<std::filesystem::path> RenderProcess::WorkerProgram() {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (const char* env = std::getenv("ODORI_RENDER_WORKER"); env && *env) return fs::path(env);
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path beside = self.parent_path() / "odori-render-worker";
    if (fs::is_regular_file(beside, ec)) return beside;
  }
#ifdef ODORI_RENDER_WORKER_BUILD_PATH
  if (const fs::path built = ODORI_RENDER_WORKER_BUILD_PATH; fs::is_regular_file(built, ec))
    return built;
#endif
  return std::nullopt;
}

Result<std::unique_ptr<RenderProcess>> RenderProcess::Start(const Options& options) {
  std::filesystem::path program = options.program;
  if (program.empty()) {
    auto found = WorkerProgram();
    if (!found) return Fail("render worker", "odori-render-worker is not built or not found");
    program = *found;
  }
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0)
    return Fail("render worker", std::string("cannot make a socket pair: ") + std::strerror(errno));

  // The worker sees its end as descriptor 3 (dup2 clears close-on-exec there); everything else
  // of ours stays closed to it.
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], kWorkerSocketFd);
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) env_strings.emplace_back(*e);
  if (options.rasterizer_threads >= 0 && !std::getenv("LP_NUM_THREADS"))
    env_strings.push_back("LP_NUM_THREADS=" + std::to_string(options.rasterizer_threads));
  std::vector<char*> env;
  for (std::string& s : env_strings) env.push_back(s.data());
  env.push_back(nullptr);
  std::string program_string = program.string(), flag = "--socket-fd",
              fd_string = std::to_string(kWorkerSocketFd);
  char* argv[] = {program_string.data(), flag.data(), fd_string.data(), nullptr};
  pid_t pid = -1;
  const int spawned =
      ::posix_spawn(&pid, program_string.c_str(), &actions, nullptr, argv, env.data());
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  if (spawned != 0) {
    ::close(fds[0]);
    return Fail("render worker", "cannot start " + program_string + ": " + std::strerror(spawned));
  }
  // A stuck worker must not hold its caller forever: every wait for it has a deadline.
  const auto ms = std::max<std::chrono::milliseconds::rep>(1, options.answer_timeout.count());
  timeval deadline{static_cast<time_t>(ms / 1000), static_cast<suseconds_t>(ms % 1000 * 1000)};
  ::setsockopt(fds[0], SOL_SOCKET, SO_RCVTIMEO, &deadline, sizeof deadline);
  std::unique_ptr<RenderProcess> process(new RenderProcess(options, pid, fds[0]));
  // The worker's first frame: empty once its context is made, else why it could not.
  auto hello = ReceiveFrame(process->fd_, 1 << 16);
  if (!hello.ok() || !hello->empty()) {
    const std::string why = hello.ok() ? std::string(hello->begin(), hello->end())
                                       : "it stopped before saying it was ready";
    process->Stop();
    return Fail("render worker", program_string + " did not start: " + why);
  }
  return process;
}

RenderProcess::RenderProcess(Options options, pid_t pid, int fd)
    : options_(std::move(options)), pid_(pid), fd_(fd) {}

RenderProcess::~RenderProcess() { Stop(); }

void RenderProcess::Stop() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (pid_ > 0) {
    // A worker leaves at end of input; one that does not within the deadline is killed.
    const auto give_up = std::chrono::steady_clock::now() + options_.answer_timeout;
    int status = 0;
    pid_t done = 0;
    while ((done = ::waitpid(pid_, &status, WNOHANG)) == 0 &&
           std::chrono::steady_clock::now() < give_up)
      ::usleep(1000);
    if (done == 0) {
      ::kill(pid_, SIGKILL);
      while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
      }
    }
  }
  pid_ = -1;
}

Result<Image> RenderProcess::Render(const Scene& scene, const Camera& camera,
                                    const RenderSettings& settings) {
  Result<Image> image = [&]() -> Result<Image> {
    if (fd_ < 0) return Fail("render worker", "is not running");
    ODORI_TRY(SendFrame(fd_, EncodeRenderRequest(scene, camera, settings, &sent_)));
    return ReceiveRenderReply(fd_);
  }();
  if (image.ok()) return image;
  // A request the worker misread leaves what it holds unknown: start over with the next one.
  if (image.error().where == "render request") sent_.Clear();
  if (image.error().where != "render worker") return image;

  // The worker is gone (or talking nonsense): reap it, say how it ended, start another.
  std::string how = "stopped answering";
  if (image.error().message == kReceiveDeadlinePassed)
    how = "answered nothing for " + std::to_string(options_.answer_timeout.count()) + " ms";
  if (pid_ > 0) {
    ::close(fd_);
    fd_ = -1;
    ::kill(pid_, SIGKILL);
    int status = 0;
    if (::waitpid(pid_, &status, 0) == pid_ && how == "stopped answering") how = Describe(status);
    pid_ = -1;
  }
  sent_.Clear();
  auto fresh = Start(options_);
  if (fresh.ok()) {
    std::swap(pid_, (*fresh)->pid_);
    std::swap(fd_, (*fresh)->fd_);
  }
  return Fail("render worker",
              "the worker " + how + " while drawing (" + image.error().message +
                  (fresh.ok() ? "); a new one is ready" : "); none could be restarted"));
}

}  // namespace odori::renders

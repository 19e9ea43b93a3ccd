#pragma once
// Benchmarks that drive the real `odori` binary start it as a child process and read the port
// it reports.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace odori::bench {

struct Child {
  pid_t pid = -1;
  int port = 0;
};

// Starts a program and reads its stdout until a line gives the port after `marker`.
inline Child Spawn(const std::vector<std::string>& args, const std::string& marker) {
  int out[2];
  if (pipe(out) != 0) std::abort();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, out[0]);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  Child c;
  if (posix_spawn(&c.pid, argv[0], &actions, nullptr, argv.data(), environ) != 0) {
    std::fprintf(stderr, "bench: cannot start %s\n", argv[0]);
    std::exit(1);
  }
  close(out[1]);
  FILE* f = fdopen(out[0], "r");
  char line[512];
  while (std::fgets(line, sizeof line, f)) {
    const char* at = std::strstr(line, marker.c_str());
    if (at) {
      c.port = std::atoi(at + marker.size());
      break;
    }
  }
  // Keep draining the child's output so that it never blocks on a full pipe.
  std::thread([f] {
    char sink[512];
    while (std::fgets(sink, sizeof sink, f)) {
    }
    std::fclose(f);
  }).detach();
  if (c.port == 0) {
    std::fprintf(stderr, "bench: %s did not report its port\n", argv[0]);
    std::exit(1);
  }
  return c;
}

inline void Stop(const Child& c) {
  kill(c.pid, SIGTERM);
  int status = 0;
  waitpid(c.pid, &status, 0);
}

}  // namespace odori::bench

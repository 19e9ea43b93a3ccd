#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

namespace odori::internal {

[[noreturn]] inline void CheckFailed(const char* condition, const char* file, int line,
                                     const std::string& message) {
  std::fprintf(stderr, "odori: invariant failed at %s:%d: %s%s%s\n", file, line, condition,
               message.empty() ? "" : ": ", message.c_str());
  std::abort();
}

}  // namespace odori::internal

/// Always-on invariant check: a failure is a bug in odori, so it aborts with file and line.
#define ODORI_CHECK(condition)                                                            \
  do {                                                                                    \
    if (!(condition)) ::odori::internal::CheckFailed(#condition, __FILE__, __LINE__, {}); \
  } while (false)

/// ODORI_CHECK with a message that carries the values involved.
#define ODORI_CHECK_MSG(condition, message)                                                      \
  do {                                                                                           \
    if (!(condition)) ::odori::internal::CheckFailed(#condition, __FILE__, __LINE__, (message)); \
  } while (false)

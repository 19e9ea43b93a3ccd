// What commands that change a space print, and how they save it.
#include "server/app/space_updates.h"

#include <chrono>
#include <cstdio>

namespace odori::app {

void PrintLearnReport(const space::DanceSpace& s, const space::LearnReport& r,
                      const space::Demonstration& demo) {
  if (r.already_learned) {
    std::printf("learned %s: already in the space (same content), nothing added\n",
                demo.source.c_str());
    return;
  }
  std::printf("learned %s (%zu poses):", demo.source.c_str(), demo.poses.size());
  for (std::size_t l = 0; l < s.limbs().size(); ++l)
    std::printf(" %s +%lld", s.limbs()[l].name.c_str(), static_cast<long long>(r.new_elements[l]));
  std::printf(" elements, %lld postures%s\n", static_cast<long long>(r.postures),
              r.routine ? ", 1 routine" : "");
  for (const std::string& w : r.warnings) std::fprintf(stderr, "odori: warning: %s\n", w.c_str());
}

Result<void> Store(OpenedSpace* o, const std::string& db) {
  const auto start = std::chrono::steady_clock::now();
  auto saved = o->store->Save(*o->space);
  if (!saved.ok()) return saved.error();
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "wrote %s: +%lld elements, +%lld postures, +%lld routines, +%lld demonstrations (%.0f ms)\n",
      db.c_str(), static_cast<long long>(saved->elements), static_cast<long long>(saved->postures),
      static_cast<long long>(saved->routines), static_cast<long long>(saved->demonstrations), ms);
  return {};
}

}  // namespace odori::app

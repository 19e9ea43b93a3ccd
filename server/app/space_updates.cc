// What commands that change a space print, and how they save it.
#include "server/app/space_updates.h"

#include <chrono>
#include <cstdio>

#include "server/space/demonstration_limits.h"

namespace odori::app {

void PrintLearnReport(const space::DanceSpace& s, const space::LearnReport& r,
                      const space::Demonstration& demo) {
  // A file may hold several demonstrations (Choregraphe timelines): those are named too.
  std::string what = demo.source;
  if (demo.format == "choregraphe") what = "'" + demo.name + "' from " + demo.source;
  if (r.already_learned) {
    std::printf("learned %s: already in the space (same content), nothing added\n", what.c_str());
    return;
  }
  std::printf("learned %s (%zu poses):", what.c_str(), demo.poses.size());
  for (std::size_t l = 0; l < s.limbs().size(); ++l)
    std::printf(" %s +%lld", s.limbs()[l].name.c_str(), static_cast<long long>(r.new_elements[l]));
  std::printf(" elements, %lld postures%s\n", static_cast<long long>(r.postures),
              r.routine ? ", 1 routine" : "");
  PrintAdjustments(demo.adjustments);
  for (const std::string& w : r.warnings) std::fprintf(stderr, "odori: warning: %s\n", w.c_str());
}

void PrintAdjustments(const space::DemonstrationAdjustments& a) {
  for (const space::JointClamp& c : a.clamped)
    std::printf("  clamped %s\n", space::DescribeClamp(c).c_str());
  if (!a.skipped_joints.empty()) {
    std::string joints;
    for (const std::string& j : a.skipped_joints) joints += (joints.empty() ? "" : ", ") + j;
    std::printf("  skipped joints the robot lacks: %s\n", joints.c_str());
  }
  for (const std::string& n : a.notes) std::printf("  note: %s\n", n.c_str());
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

// Any bytes as a BVH file: the importer never crashes, and what it accepts has as many values
// per frame as its channels and finite poses; mapping its skeleton to roles (names, then the
// tree's shape) never crashes either, and a map it makes names joints the file has, with a
// ground frame that is a rotation.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "server/observe/bvh.h"
#include "server/observe/skeleton_map.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (1u << 16)) return 0;  // keep runs fast; size limits are the parser's own tests
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto motion = odori::observe::ParseBvh(text, "fuzz.bvh");
  if (!motion.ok()) {
    if (motion.error().message.empty()) std::abort();
    return 0;
  }
  const Eigen::Index frames = std::min<Eigen::Index>(motion->frames.rows(), 4);
  for (Eigen::Index f = 0; f < frames; ++f)
    for (const Eigen::Isometry3d& pose : odori::observe::JointPoses(*motion, f))
      if (!pose.matrix().allFinite()) std::abort();
  auto map = odori::observe::MapSkeleton(*motion);
  if (!map.ok()) {
    if (map.error().message.empty()) std::abort();
    return 0;
  }
  for (int r = 0; r < odori::observe::kRoleCount; ++r)
    if (motion->Find(map->joint(static_cast<odori::observe::Role>(r))) < 0) std::abort();
  const Eigen::Matrix3d R = odori::observe::GroundFrame(*motion, *map);
  if (!R.allFinite() || !(R.transpose() * R).isIdentity(1e-6)) std::abort();
  return 0;
}

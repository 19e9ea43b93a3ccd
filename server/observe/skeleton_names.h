#pragma once

#include <array>
#include <string>
#include <vector>

#include "server/observe/bvh.h"
#include "server/observe/skeleton_map.h"

namespace odori::observe {

/// What one naming scheme found in a capture.
struct NamedRoles {
  std::string scheme;                   ///< its name, e.g. "OptiTrack Motive"
  std::array<int, kRoleCount> joint{};  ///< per Role, the joint index, or -1
  int count = 0;                        ///< roles named
  /// Per role it could not fill, the names it looked for (e.g. "LUArm"), for error messages.
  std::array<std::string, kRoleCount> wanted;
};

/// The naming schemes' names, in the order ties between them are broken.
const std::vector<std::string>& NamingSchemes();

/// The naming scheme that names the most roles of `motion`'s skeleton (ties: the earlier in
/// NamingSchemes()). A joint matches a scheme's name ignoring case, the separators _ . - and
/// space, everything up to a last ':' or '|' (a namespace such as "mixamorig:"), and a first
/// word most joints share ("Skeleton_", "Bip01 "); its side is a Left/Right/L/R prefix or
/// suffix. Where several joints match a role, the scheme's preferred name wins, then the joint
/// nearest the root. End sites never match. A scheme that names nothing leaves count 0.
NamedRoles NameRoles(const BvhMotion& motion);

}  // namespace odori::observe

#include "server/observe/skeleton_topology.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <set>
#include <vector>

namespace odori::observe {
namespace {

// The joints as a tree with bone lengths, which no pose changes.
struct Tree {
  explicit Tree(const BvhMotion& m) : motion(m) {
    const std::size_t n = m.joints.size();
    children.resize(n);
    bone.assign(n, 0.0);
    height.assign(n, 0.0);
    for (std::size_t j = 0; j < n; ++j) {
      const int parent = m.joints[j].parent;
      if (parent < 0) continue;
      children[static_cast<std::size_t>(parent)].push_back(static_cast<int>(j));
      bone[j] = m.joints[j].offset.norm();
    }
    // Parents come before their children: one pass from the end gives every height.
    for (std::size_t j = n; j-- > 0;)
      for (int c : children[j]) height[j] = std::max(height[j], Branch(c));
    for (std::size_t j = 0; j < n; ++j) {
      double first = 0.0, second = 0.0;
      for (int c : children[j]) {
        const double b = Branch(c);
        if (b > first) {
          second = first;
          first = b;
        } else if (b > second) {
          second = b;
        }
      }
      diameter = std::max(diameter, first + second);
    }
  }

  // The longest path from j's parent down through j.
  [[nodiscard]] double Branch(int j) const {
    return bone[static_cast<std::size_t>(j)] + height[static_cast<std::size_t>(j)];
  }
  [[nodiscard]] bool EndSite(int j) const {
    return motion.joints[static_cast<std::size_t>(j)].end_site;
  }
  // Whether j is `ancestor` or below it.
  [[nodiscard]] bool Below(int j, int ancestor) const {
    for (; j >= 0; j = motion.joints[static_cast<std::size_t>(j)].parent)
      if (j == ancestor) return true;
    return false;
  }
  // From j down, always into the child with the longest path below it.
  [[nodiscard]] std::vector<int> LongestPath(int j) const {
    std::vector<int> path = {j};
    while (!children[static_cast<std::size_t>(j)].empty()) {
      const auto& c = children[static_cast<std::size_t>(j)];
      j = *std::max_element(c.begin(), c.end(),
                            [&](int a, int b) { return Branch(a) < Branch(b); });
      path.push_back(j);
    }
    return path;
  }

  const BvhMotion& motion;
  std::vector<std::vector<int>> children;
  std::vector<double> bone;    // length from the parent, file units
  std::vector<double> height;  // the longest path down from the joint
  double diameter = 0.0;       // the longest path between any two joints
};

// A place along a limb: the first joint there, and the bone that leads to it.
struct Place {
  int joint = -1;
  double bone = 0.0;
};

// A limb's longest path as places: bones under a tenth of its longest (roll joints, a wrist and
// a hand at one place) merge into the place before.
std::vector<Place> Places(const Tree& t, int first) {
  const std::vector<int> path = t.LongestPath(first);
  double longest = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i)
    longest = std::max(longest, t.bone[static_cast<std::size_t>(path[i])]);
  std::vector<Place> places = {{first, 0.0}};
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double b = t.bone[static_cast<std::size_t>(path[i])];
    if (b >= 0.1 * longest && b > 0.0) places.push_back({path[i], b});
  }
  return places;
}

// A limb's three roles: upper arm, forearm, hand (thigh, shin, foot).
struct Limb {
  int first = -1;  // the chain's first joint, a child of the branch
  int upper = -1, lower = -1, end = -1;
};

// The last bone at least half the limb's longest is the forearm (shin); the one before it the
// upper arm (thigh), which must be a third of it or more.
std::optional<Limb> PickLimb(const Tree& t, int first) {
  const std::vector<Place> places = Places(t, first);
  double longest = 0.0;
  for (const Place& p : places) longest = std::max(longest, p.bone);
  std::size_t k = 0;
  for (std::size_t i = 1; i < places.size(); ++i)
    if (places[i].bone >= 0.5 * longest) k = i;
  if (k < 2 || places[k - 1].bone < places[k].bone / 3.0) return std::nullopt;
  return Limb{first, places[k - 2].joint, places[k - 1].joint, places[k].joint};
}

// Two sibling chains that mirror each other: paths of a similar length whose long bones match.
bool Mirror(const Tree& t, int a, int b) {
  const double ba = t.Branch(a), bb = t.Branch(b);
  if (std::abs(ba - bb) > 0.12 * std::max(ba, bb)) return false;
  if (std::abs(t.bone[static_cast<std::size_t>(a)] - t.bone[static_cast<std::size_t>(b)]) >
      0.2 * std::max(ba, bb))
    return false;
  auto long_bones = [&](int first) {
    const std::vector<Place> places = Places(t, first);
    double longest = 0.0;
    for (const Place& p : places) longest = std::max(longest, p.bone);
    std::vector<double> out;
    for (const Place& p : places)
      if (p.bone >= 0.5 * longest) out.push_back(p.bone);
    return out;
  };
  const std::vector<double> la = long_bones(a), lb = long_bones(b);
  if (la.size() != lb.size()) return false;
  for (std::size_t i = 0; i < la.size(); ++i)
    if (std::abs(la[i] - lb[i]) > 0.2 * std::max(la[i], lb[i]) + 0.02 * t.diameter) return false;
  return true;
}

struct Pair {
  int parent = -1, a = -1, b = -1;
  double length = 0.0;
};

// A body has a handful of long branches at any joint and two pairs of limbs; more than this
// many pairs is not a body this can read (and bounds the work on any file).
constexpr std::size_t kMostLongChildren = 8, kMostPairs = 64;

std::vector<Pair> MirrorPairs(const Tree& t) {
  std::vector<Pair> pairs;
  for (std::size_t p = 0; p < t.children.size(); ++p) {
    std::vector<int> c;
    for (int child : t.children[p])
      if (!t.EndSite(child) && t.Branch(child) >= t.diameter / 6.0) c.push_back(child);
    if (c.size() > kMostLongChildren) continue;
    for (std::size_t i = 0; i < c.size(); ++i)
      for (std::size_t k = i + 1; k < c.size(); ++k)
        if (Mirror(t, c[i], c[k]))
          pairs.push_back({static_cast<int>(p), c[i], c[k], t.Branch(c[i]) + t.Branch(c[k])});
    if (pairs.size() > kMostPairs) break;
  }
  return pairs;
}

// Legs and arms from the pairs: the arms branch at or below the legs' branch (not inside a
// leg), and keep a child for the head. The longest such four limbs win.
struct Body {
  Pair legs, arms;
  int head_chain = -1;  // the child of the arms' branch that leads to the head
};

std::optional<Body> FindBody(const Tree& t, const std::vector<Pair>& pairs) {
  std::optional<Body> best;
  double best_length = 0.0;
  for (const Pair& legs : pairs)
    for (const Pair& arms : pairs) {
      if (&legs == &arms || !t.Below(arms.parent, legs.parent)) continue;
      if (t.Below(arms.parent, legs.a) || t.Below(arms.parent, legs.b)) continue;
      const int limbs[4] = {legs.a, legs.b, arms.a, arms.b};
      if (std::set<int>(limbs, limbs + 4).size() < 4) continue;
      int head = -1;
      for (int c : t.children[static_cast<std::size_t>(arms.parent)])
        if (std::find(limbs, limbs + 4, c) == limbs + 4 &&
            (head < 0 || t.Branch(c) > t.Branch(head)))
          head = c;
      if (head < 0) continue;
      if (!best || legs.length + arms.length > best_length) {
        best = Body{legs, arms, head};
        best_length = legs.length + arms.length;
      }
    }
  return best;
}

std::string Name(const Tree& t, int j) {
  return "'" + t.motion.joints[static_cast<std::size_t>(j)].name + "'";
}

}  // namespace

Eigen::Index StandingPose(const BvhMotion& motion, int hips, int neck,
                          const std::array<int, 2>& thighs, const std::array<int, 2>& feet) {
  for (int j : {hips, neck, thighs[0], thighs[1], feet[0], feet[1]})
    if (j < 0 || j >= static_cast<int>(motion.joints.size())) return -1;
  auto stands = [&](const std::vector<Eigen::Isometry3d>& poses) {
    auto at = [&](int j) { return poses[static_cast<std::size_t>(j)].translation(); };
    const Eigen::Vector3d up = at(neck) - at(hips);
    if (!(up.norm() > 0.0)) return false;
    for (int s = 0; s < 2; ++s) {
      const Eigen::Vector3d leg = at(feet[s]) - at(thighs[s]);
      if (!(leg.norm() > 0.0) ||
          leg.normalized().dot(-up.normalized()) < std::cos(std::numbers::pi / 4))
        return false;
    }
    return true;
  };
  if (stands(RestPoses(motion)) || motion.channels() == 0) return -1;
  const Eigen::Index frames = std::min<Eigen::Index>(motion.frames.rows(), kMostFramesToStand);
  for (Eigen::Index f = 0; f < frames; ++f)
    if (stands(JointPoses(motion, f))) return f;
  return -1;
}

TopologyRoles RolesFromTopology(const BvhMotion& motion, const std::array<int, kRoleCount>& known) {
  TopologyRoles out;
  out.joint.fill(-1);
  if (motion.joints.empty()) {
    out.why_not = "it has no joints";
    return out;
  }
  const Tree t(motion);
  const std::vector<Pair> pairs = MirrorPairs(t);
  if (pairs.size() > kMostPairs) {
    out.why_not = "it has more than " + std::to_string(kMostPairs) +
                  " pairs of mirrored chains, too many to tell the limbs";
    return out;
  }
  if (pairs.size() < 2) {
    out.why_not = pairs.empty() ? "no two sibling chains mirror each other (legs, arms)"
                                : "only one pair of mirrored chains hangs from it (below " +
                                      Name(t, pairs[0].parent) + "), not legs and arms";
    return out;
  }
  std::optional<Body> body = FindBody(t, pairs);
  if (!body) {
    out.why_not =
        "its pairs of mirrored chains are not legs with arms branching above them "
        "and a head beside the arms";
    return out;
  }

  // Each limb's three roles: legs first, then arms.
  std::array<Limb, 4> limbs;
  const int firsts[4] = {body->legs.a, body->legs.b, body->arms.a, body->arms.b};
  for (int i = 0; i < 4; ++i) {
    auto limb = PickLimb(t, firsts[i]);
    if (!limb) {
      out.why_not = "the chain from " + Name(t, firsts[i]) +
                    " has no two long bones in a row (upper and lower limb)";
      return out;
    }
    limbs[static_cast<std::size_t>(i)] = *limb;
  }

  // The neck where the head's chain starts, the head its last joint with a long bone after it.
  const int hips = body->legs.parent;
  int neck = body->arms.parent, head = body->head_chain;
  {
    const std::vector<int> path = t.LongestPath(body->head_chain);
    std::vector<std::size_t> joints;  // positions in the path that are joints, not end sites
    double length = 0.0;
    for (std::size_t i = 0; i < path.size(); ++i) {
      if (!t.EndSite(path[i])) joints.push_back(i);
      if (i > 0) length += t.bone[static_cast<std::size_t>(path[i])];
    }
    if (joints.size() >= 2) {
      neck = path[joints[0]];
      head = path[joints[1]];
      for (std::size_t k = 1; k < joints.size(); ++k) {
        const std::size_t i = joints[k];
        const double after =
            i + 1 < path.size() ? t.bone[static_cast<std::size_t>(path[i + 1])] : 0.0;
        if (after >= 0.25 * length && after > 0.0) head = path[i];
      }
    }
  }

  // Directions come from a pose that stands (the rest pose of most exporters).
  auto reference = [&] {
    const Eigen::Index frame = StandingPose(motion, hips, neck, {limbs[0].upper, limbs[1].upper},
                                            {limbs[0].end, limbs[1].end});
    return frame < 0 ? RestPoses(motion) : JointPoses(motion, frame);
  };
  std::vector<Eigen::Isometry3d> poses = reference();
  auto at = [&](int j) -> Eigen::Vector3d {
    return poses[static_cast<std::size_t>(j)].translation();
  };
  auto centre = [&](const Limb& l) -> Eigen::Vector3d {
    return (at(l.upper) + at(l.lower) + at(l.end)) / 3.0;
  };
  Eigen::Vector3d up = at(neck) - at(hips);

  // All four limbs from one joint: the legs are the pair that reaches down, away from the neck.
  if (body->legs.parent == body->arms.parent && up.norm() > 0.0) {
    const double legs = (centre(limbs[0]) + centre(limbs[1]) - 2.0 * at(hips)).dot(up);
    const double arms = (centre(limbs[2]) + centre(limbs[3]) - 2.0 * at(hips)).dot(up);
    if (arms < legs) {
      std::swap(limbs[0], limbs[2]);
      std::swap(limbs[1], limbs[3]);
      poses = reference();
      up = at(neck) - at(hips);
    }
  }

  out.joint[static_cast<std::size_t>(Role::kHips)] = hips;
  out.joint[static_cast<std::size_t>(Role::kNeck)] = neck;
  out.joint[static_cast<std::size_t>(Role::kHead)] = head;
  if (!(up.norm() > 1e-9 * t.diameter)) {
    out.why_no_sides = "the hips and the neck are at one place, so up is unknown";
    return out;
  }
  up.normalize();
  auto flat = [&](const Eigen::Vector3d& v) -> Eigen::Vector3d { return v - v.dot(up) * up; };

  // Sides named elsewhere: a chain holding a left_* joint is the left one.
  auto vote = [&](const Limb& l) {
    int v = 0;
    for (int r = static_cast<int>(Role::kLeftUpperArm); r < kRoleCount; ++r) {
      const int j = known[static_cast<std::size_t>(r)];
      if (j < 0 || !t.Below(j, l.first)) continue;
      const bool left =
          (r >= static_cast<int>(Role::kLeftUpperArm) && r <= static_cast<int>(Role::kLeftHand)) ||
          (r >= static_cast<int>(Role::kLeftThigh) && r <= static_cast<int>(Role::kLeftFoot));
      v += left ? 1 : -1;
    }
    return v;
  };
  // Per pair (legs 0, arms 1): +1 when its first chain is the left one, -1 right, 0 unknown.
  std::array<int, 2> side = {0, 0};
  for (int p = 0; p < 2; ++p) {
    const int v = vote(limbs[static_cast<std::size_t>(2 * p)]) -
                  vote(limbs[static_cast<std::size_t>(2 * p + 1)]);
    side[static_cast<std::size_t>(p)] = (v > 0) - (v < 0);
  }
  if (side[0] == 0 || side[1] == 0) {
    // Left from a pair whose sides are known, else from up and forward.
    Eigen::Vector3d left = Eigen::Vector3d::Zero();
    for (int p = 0; p < 2; ++p)
      if (side[static_cast<std::size_t>(p)] != 0)
        left = side[static_cast<std::size_t>(p)] *
               flat(centre(limbs[static_cast<std::size_t>(2 * p)]) -
                    centre(limbs[static_cast<std::size_t>(2 * p + 1)]));
    if (!(left.norm() > 0.0)) {
      // Forward: the toes' reach past the ankles, else whatever hangs off the head (a face),
      // else the way the knees bend in the motion.
      Eigen::Vector3d forward = Eigen::Vector3d::Zero();
      double leg_length = 0.0;
      for (int s = 0; s < 2; ++s) {
        const Limb& leg = limbs[static_cast<std::size_t>(s)];
        forward += flat(at(t.LongestPath(leg.end).back()) - at(leg.end));
        leg_length += (at(leg.lower) - at(leg.upper)).norm() + (at(leg.end) - at(leg.lower)).norm();
      }
      if (forward.norm() < 0.05 * leg_length / 2.0) {
        forward.setZero();
        double reach = 0.0;
        for (std::size_t j = static_cast<std::size_t>(head) + 1; j < motion.joints.size(); ++j)
          if (t.Below(static_cast<int>(j), head)) {
            forward += flat(at(static_cast<int>(j)) - at(head));
            reach = std::max(reach, (at(static_cast<int>(j)) - at(head)).norm());
          }
        if (forward.norm() < 0.05 * std::max(reach, 1e-300)) forward.setZero();
      }
      if (!(forward.norm() > 0.0)) {
        // A knee only bends forward: where it leaves the hip-to-ankle line, seen from the thigh
        // (a hinge keeps that direction in the thigh's frame), summed over the capture.
        const Eigen::Index frames = motion.frames.rows();
        const Eigen::Index stride = std::max<Eigen::Index>(1, frames / 2000);
        Eigen::Vector3d bent[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
        double bend = 0.0;
        int samples = 0;
        for (Eigen::Index f = 0; f < frames; f += stride, ++samples) {
          const auto moved = JointPoses(motion, f);
          for (int s = 0; s < 2; ++s) {
            const Limb& leg = limbs[static_cast<std::size_t>(s)];
            auto p = [&](int j) { return moved[static_cast<std::size_t>(j)].translation(); };
            const Eigen::Vector3d along = p(leg.end) - p(leg.upper),
                                  knee = p(leg.lower) - p(leg.upper);
            if (!(along.norm() > 0.0)) continue;
            const Eigen::Vector3d off = knee - knee.dot(along.normalized()) * along.normalized();
            bent[s] += moved[static_cast<std::size_t>(leg.upper)].linear().transpose() * off;
            bend += off.norm();
          }
        }
        for (int s = 0; s < 2; ++s)
          forward += flat(
              poses[static_cast<std::size_t>(limbs[static_cast<std::size_t>(s)].upper)].linear() *
              bent[s]);
        // Knees that bent at all, and mostly the one way.
        if (samples == 0 || bend < 0.002 * leg_length / 2.0 * samples ||
            forward.norm() < 0.5 * bend)
          forward.setZero();
      }
      if (forward.norm() > 0.0) left = up.cross(forward.normalized());
    }
    if (!(left.norm() > 0.0)) {
      out.why_no_sides =
          "left cannot be told from right: no side is named, the toes reach no further forward "
          "than the ankles, nothing on the head shows a face and the knees never bend";
      return out;
    }
    left.normalize();
    for (int p = 0; p < 2; ++p) {
      if (side[static_cast<std::size_t>(p)] != 0) continue;
      const double s = (centre(limbs[static_cast<std::size_t>(2 * p)]) -
                        centre(limbs[static_cast<std::size_t>(2 * p + 1)]))
                           .dot(left);
      if (std::abs(s) < 1e-3 * t.diameter) {
        out.why_no_sides = std::string(p == 0 ? "the legs" : "the arms") +
                           " lie on one line from front to back, so neither is on the left";
        return out;
      }
      side[static_cast<std::size_t>(p)] = s > 0 ? 1 : -1;
    }
  }

  auto put = [&](Role upper, const Limb& l) {
    const auto r = static_cast<std::size_t>(upper);
    out.joint[r] = l.upper;
    out.joint[r + 1] = l.lower;
    out.joint[r + 2] = l.end;
  };
  const bool legs_first_left = side[0] > 0, arms_first_left = side[1] > 0;
  put(Role::kLeftThigh, limbs[legs_first_left ? 0 : 1]);
  put(Role::kRightThigh, limbs[legs_first_left ? 1 : 0]);
  put(Role::kLeftUpperArm, limbs[arms_first_left ? 2 : 3]);
  put(Role::kRightUpperArm, limbs[arms_first_left ? 3 : 2]);
  return out;
}

}  // namespace odori::observe

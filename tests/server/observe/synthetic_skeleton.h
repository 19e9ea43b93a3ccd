#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <functional>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace odori::observe::testing {

/// One joint of a synthetic human: a key the tests name it by, its parent's key, and its offset
/// in centimetres in a T-pose standing y up, facing +z, its left towards +x.
struct SkeletonSlot {
  std::string key, parent;
  Eigen::Vector3d offset;
  bool end_site = false;
};

/// A human with the extras real captures carry: hip joints of zero length (CMU's LHipJoint), three
/// spine joints, two neck joints, eyes, collarbones, an upper-arm roll bone hanging beside the
/// elbow (MotionBuilder's LeftArmRoll), a forearm roll joint 3 mm past the elbow in line with the
/// hand, a thumb and two fingers, toes. Parents come before their children; "l_" keys mirror
/// into "r_" ones. End sites are keyed "<parent>_end".
inline const std::vector<SkeletonSlot>& HumanSlots() {
  static const std::vector<SkeletonSlot> slots = [] {
    std::vector<SkeletonSlot> s = {{"hips", "", {0, 95, 0}}};
    auto add = [&](const std::string& key, const std::string& parent, Eigen::Vector3d offset) {
      s.push_back({key, parent, offset});
    };
    auto end = [&](const std::string& parent, Eigen::Vector3d offset) {
      s.push_back({parent + "_end", parent, offset, true});
    };
    for (const char* side : {"l_", "r_"}) {
      const std::string p = side;
      const double x = p == "l_" ? 1.0 : -1.0;
      add(p + "hipjoint", "hips", {0, 0, 0});
      add(p + "thigh", p + "hipjoint", {9 * x, -3, 0});
      add(p + "shin", p + "thigh", {0, -42, 1});
      add(p + "foot", p + "shin", {0, -41, -2});
      add(p + "toe", p + "foot", {0, -6, 13});
      end(p + "toe", {0, 0, 6});
    }
    add("spine", "hips", {0, 10, -1});
    add("chest", "spine", {0, 13, 0});
    add("chest2", "chest", {0, 13, 1});
    add("neck", "chest2", {0, 11, 0});
    add("upper_neck", "neck", {0, 5, 1});
    add("head", "upper_neck", {0, 5, 1});
    end("head", {0, 17, 0});
    for (const char* side : {"l_", "r_"}) {
      const std::string p = side;
      const double x = p == "l_" ? 1.0 : -1.0;
      add(p + "eye", "head", {3 * x, 7, 9});
      end(p + "eye", {0, 0, 1});
    }
    for (const char* side : {"l_", "r_"}) {
      const std::string p = side;
      const double x = p == "l_" ? 1.0 : -1.0;
      add(p + "clavicle", "chest2", {3 * x, 8, 0});
      add(p + "upper_arm", p + "clavicle", {14 * x, 1, 0});
      add(p + "arm_roll", p + "upper_arm", {14 * x, 0, 0});
      end(p + "arm_roll", {1 * x, 0, 0});
      add(p + "forearm", p + "upper_arm", {28 * x, 0, 0});
      add(p + "forearm_roll", p + "forearm", {0.3 * x, 0, 0});
      add(p + "hand", p + "forearm_roll", {25 * x, 0, 0});
      add(p + "thumb1", p + "hand", {2 * x, -1, 3});
      add(p + "thumb2", p + "thumb1", {3 * x, 0, 2});
      end(p + "thumb2", {2 * x, 0, 1});
      add(p + "index1", p + "hand", {9 * x, 0, 2});
      add(p + "index2", p + "index1", {4 * x, 0, 0});
      end(p + "index2", {3 * x, 0, 0});
      add(p + "middle1", p + "hand", {9 * x, 0, 0});
      add(p + "middle2", p + "middle1", {5 * x, 0, 0});
      end(p + "middle2", {3 * x, 0, 0});
    }
    return s;
  }();
  return slots;
}

/// The slot each role's joint is, in the order of the roles (hips, neck, head, left upper arm,
/// forearm, hand, right ..., left thigh, shin, foot, right ...).
inline const std::vector<std::string>& RoleSlots() {
  static const std::vector<std::string> slots = {
      "hips",   "neck",        "head",      "l_upper_arm", "l_forearm",
      "l_hand", "r_upper_arm", "r_forearm", "r_hand",      "l_thigh",
      "l_shin", "l_foot",      "r_thigh",   "r_shin",      "r_foot"};
  return slots;
}

/// How a test names the joints: the scheme's names for some slots ("l_" ones given as the left
/// name, mirrored by `right`), the rest "Extra<n>", everything behind `prefix`.
struct SlotNames {
  std::map<std::string, std::string> left;  ///< slot key without "l_"/"r_" (or whole) -> name
  std::function<std::string(const std::string&)> right;  ///< left name -> right name
  std::string prefix;

  [[nodiscard]] std::string operator()(const std::string& key, int index) const {
    const bool r = key.rfind("r_", 0) == 0;
    const std::string base = key.rfind("l_", 0) == 0 || r ? key.substr(2) : key;
    auto it = left.find(base);
    if (it == left.end()) return prefix + "Extra" + std::to_string(index);
    return prefix + (r ? right(it->second) : it->second);
  }
};

/// Names "j0", "j1", ... in file order: nothing for a naming scheme to go on.
inline std::string Numbered(const std::string&, int index) { return "j" + std::to_string(index); }

/// A skeleton's slots in file order (joints only), for looking up what a numbered name is.
inline std::vector<std::string> JointOrder() {
  std::vector<std::string> out;
  for (const SkeletonSlot& s : HumanSlots())
    if (!s.end_site) out.push_back(s.key);
  return out;
}

/// Names "j<n>" after the slot's place among all the human's joints, so that a joint keeps its
/// name when others are left out.
inline std::string Stable(const std::string& key, int) {
  const std::vector<std::string> order = JointOrder();
  return "j" + std::to_string(std::find(order.begin(), order.end(), key) - order.begin());
}

/// The name of slot `key` under `name`.
inline std::string NameOf(const std::function<std::string(const std::string&, int)>& name,
                          const std::string& key) {
  const std::vector<std::string> order = JointOrder();
  for (std::size_t i = 0; i < order.size(); ++i)
    if (order[i] == key) return name(key, static_cast<int>(i));
  return "";
}

/// How SkeletonBvh writes the human.
struct SkeletonLayout {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< turns every offset (facing, up axis)
  bool mirror = false;                              ///< x negated first
  std::set<std::string> without;                    ///< slots left out, with all below them
  bool children_reversed = false;                   ///< each joint's children in reverse order
};

/// The human as BVH laid out as asked, two frames of every channel 0. Joints named by
/// `name(key, index)`, index counting the joints written.
inline std::string SkeletonBvh(const std::function<std::string(const std::string&, int)>& name,
                               const SkeletonLayout& layout = {}) {
  const Eigen::Matrix3d& R = layout.R;
  const bool mirror = layout.mirror;
  constexpr int frames = 2;
  std::vector<SkeletonSlot> slots;
  std::set<std::string> dropped = layout.without;
  for (const SkeletonSlot& s : HumanSlots()) {
    if (dropped.count(s.key) || dropped.count(s.parent)) {
      dropped.insert(s.key);
      continue;
    }
    slots.push_back(s);
  }
  std::map<std::string, std::string> names;
  int index = 0;
  for (const SkeletonSlot& s : slots)
    if (!s.end_site) names[s.key] = name(s.key, index++);
  int channels = 0;
  std::ostringstream b;
  b.precision(9);
  std::function<void(const SkeletonSlot&, int)> write = [&](const SkeletonSlot& s, int depth) {
    const std::string pad(static_cast<std::size_t>(depth), ' ');
    Eigen::Vector3d offset = s.offset;
    if (mirror) offset.x() = -offset.x();
    offset = R * offset;
    if (s.end_site) {
      b << pad << "End Site\n" << pad << "{\n";
    } else {
      b << pad << (s.parent.empty() ? "ROOT " : "JOINT ") << names[s.key] << "\n" << pad << "{\n";
    }
    b << pad << " OFFSET " << offset.x() << " " << offset.y() << " " << offset.z() << "\n";
    if (!s.end_site) {
      if (s.parent.empty()) {
        b << pad << " CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n";
        channels += 6;
      } else {
        b << pad << " CHANNELS 3 Zrotation Yrotation Xrotation\n";
        channels += 3;
      }
      std::vector<const SkeletonSlot*> children;
      for (const SkeletonSlot& c : slots)
        if (c.parent == s.key) children.push_back(&c);
      if (layout.children_reversed) std::reverse(children.begin(), children.end());
      for (const SkeletonSlot* c : children) write(*c, depth + 1);
    }
    b << pad << "}\n";
  };
  b << "HIERARCHY\n";
  write(slots.front(), 0);
  b << "MOTION\nFrames: " << frames << "\nFrame Time: 0.01\n";
  for (int f = 0; f < frames; ++f) {
    for (int c = 0; c < channels; ++c) b << (c ? " 0" : "0");
    b << "\n";
  }
  return b.str();
}

/// The human as Rokoko's exports write one: each joint's frame turned so that its x axis points
/// at its first child, every such child's offset along x, so that the rest pose (all channels 0)
/// is a heap of bones along one axis; the channels of frame 0 stand the figure in the T-pose.
/// In frame 1 the neck turns `neck_turn` degrees about the vertical (to its left for > 0).
inline std::string RotatedFramesBvh(const std::function<std::string(const std::string&, int)>& name,
                                    double neck_turn = 0.0) {
  const std::vector<SkeletonSlot>& slots = HumanSlots();
  std::map<std::string, std::string> names;
  std::map<std::string, Eigen::Vector3d> world;  // T-pose positions
  std::map<std::string, Eigen::Matrix3d> frame;  // each joint's frame in the T-pose
  int index = 0;
  for (const SkeletonSlot& s : slots) {
    if (!s.end_site) names[s.key] = name(s.key, index++);
    world[s.key] = s.parent.empty() ? s.offset : world[s.parent] + s.offset;
  }
  for (const SkeletonSlot& s : slots) {
    if (s.end_site) continue;
    frame[s.key] = Eigen::Matrix3d::Identity();
    if (s.parent.empty()) continue;  // the root stays square to the world
    for (const SkeletonSlot& c : slots)
      if (c.parent == s.key && c.offset.norm() > 1e-9) {
        frame[s.key] = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), c.offset)
                           .toRotationMatrix();
        break;
      }
  }
  auto below = [&](std::string key, const std::string& ancestor) {
    for (; !key.empty();) {
      if (key == ancestor) return true;
      std::string parent;
      for (const SkeletonSlot& s : slots)
        if (s.key == key) parent = s.parent;
      key = parent;
    }
    return false;
  };
  std::ostringstream b;
  b.precision(12);
  std::vector<std::string> order;
  std::function<void(const SkeletonSlot&, int)> write = [&](const SkeletonSlot& s, int depth) {
    const std::string pad(static_cast<std::size_t>(depth), ' ');
    const Eigen::Vector3d offset =
        s.parent.empty() ? s.offset : Eigen::Vector3d(frame[s.parent].transpose() * s.offset);
    if (s.end_site) {
      b << pad << "End Site\n" << pad << "{\n";
    } else {
      b << pad << (s.parent.empty() ? "ROOT " : "JOINT ") << names[s.key] << "\n" << pad << "{\n";
      order.push_back(s.key);
    }
    b << pad << " OFFSET " << offset.x() << " " << offset.y() << " " << offset.z() << "\n";
    if (!s.end_site) {
      b << pad
        << (s.parent.empty()
                ? " CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
                : " CHANNELS 3 Zrotation Yrotation Xrotation\n");
      for (const SkeletonSlot& c : slots)
        if (c.parent == s.key) write(c, depth + 1);
    }
    b << pad << "}\n";
  };
  b << "HIERARCHY\n";
  write(slots.front(), 0);
  b << "MOTION\nFrames: 2\nFrame Time: 0.01\n";
  constexpr double kDeg = 180.0 / std::numbers::pi;
  for (int f = 0; f < 2; ++f) {
    const Eigen::Matrix3d turn =
        Eigen::AngleAxisd(f == 1 ? neck_turn / kDeg : 0.0, Eigen::Vector3d::UnitY())
            .toRotationMatrix();
    auto posed = [&](const std::string& key) -> Eigen::Matrix3d {
      return below(key, "neck") ? Eigen::Matrix3d(turn * frame[key]) : frame[key];
    };
    for (const std::string& key : order) {
      std::string parent;
      for (const SkeletonSlot& s : slots)
        if (s.key == key) parent = s.parent;
      if (parent.empty()) b << "0 0 0 ";
      const Eigen::Matrix3d local =
          parent.empty() ? posed(key) : Eigen::Matrix3d(posed(parent).transpose() * posed(key));
      const Eigen::Vector3d zyx = local.eulerAngles(2, 1, 0) * kDeg;
      b << zyx[0] << " " << zyx[1] << " " << zyx[2] << " ";
    }
    b << "\n";
  }
  return b.str();
}

}  // namespace odori::observe::testing

#include "server/observe/skeleton_names.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <string_view>
#include <tuple>

namespace odori::observe {
namespace {

// The nine parts a role is made of: the trunk's three, and per side an arm's and a leg's.
enum Part { kHips, kNeck, kHead, kUpperArm, kForearm, kHand, kThigh, kShin, kFoot, kPartCount };

// Each role's part and side ('L', 'R' or 0).
constexpr std::array<std::pair<Part, char>, kRoleCount> kRoleParts = {{
    {kHips, 0},
    {kNeck, 0},
    {kHead, 0},
    {kUpperArm, 'L'},
    {kForearm, 'L'},
    {kHand, 'L'},
    {kUpperArm, 'R'},
    {kForearm, 'R'},
    {kHand, 'R'},
    {kThigh, 'L'},
    {kShin, 'L'},
    {kFoot, 'L'},
    {kThigh, 'R'},
    {kShin, 'R'},
    {kFoot, 'R'},
}};

// One vendor's or tool's names: per part, the names it uses, preferred first, spelled as its
// files do (for messages) and compared normalised; how it writes a side, for messages only
// (matching takes any side spelling).
struct Scheme {
  std::string name;
  std::array<std::vector<std::string>, kPartCount> names;
  std::string left, right;  // prefixes, or suffixes when they start with '.'
};

// The schemes, each checked against public files or exporters of its source.
const std::vector<Scheme>& Schemes() {
  static const std::vector<Scheme> schemes = {
      // MotionBuilder's HumanIK names: Mixamo ("mixamorig:"), Rokoko's BVH export, Perception
      // Neuron's Axis exports, CMU's MotionBuilder-friendly release. Its LeftShoulder is the
      // collarbone.
      {"MotionBuilder/Mixamo",
       {{{"Hips"},
         {"Neck"},
         {"Head"},
         {"Arm"},
         {"ForeArm"},
         {"Hand"},
         {"UpLeg"},
         {"Leg"},
         {"Foot"}}},
       "Left",
       "Right"},
      // Biovision's names, as in cgspeed's CMU release and 3ds Max Character Studio: joints
      // named after the joint, not the bone (LeftShoulder is the upper arm, LeftHip the thigh).
      {"CMU cgspeed/Biovision",
       {{{"Hips", "Hip"},
         {"lowerneck", "Neck"},
         {"Head"},
         {"Shoulder", "UpArm"},
         {"Elbow", "LowArm"},
         {"Wrist", "Hand"},
         {"Hip", "UpLeg"},
         {"Knee", "LowLeg"},
         {"Ankle", "Foot"}}},
       "Left",
       "Right"},
      // The Acclaim ASF names of CMU's original skeleton, which Vicon's BodyBuilder wrote.
      {"CMU ASF/Acclaim",
       {{{"root", "Hips", "pelvis"},
         {"lowerneck", "neck"},
         {"head"},
         {"humerus"},
         {"radius"},
         {"wrist", "hand"},
         {"femur"},
         {"tibia"},
         {"foot"}}},
       "l",
       "r"},
      // Xsens MVN's segments.
      {"Xsens MVN",
       {{{"Pelvis"},
         {"Neck"},
         {"Head"},
         {"UpperArm"},
         {"ForeArm"},
         {"Hand"},
         {"UpperLeg"},
         {"LowerLeg"},
         {"Foot"}}},
       "Left",
       "Right"},
      // Unity's humanoid bones, which VRM models use too.
      {"Unity/VRM",
       {{{"Hips"},
         {"Neck"},
         {"Head"},
         {"UpperArm"},
         {"LowerArm"},
         {"Hand"},
         {"UpperLeg"},
         {"LowerLeg"},
         {"Foot"}}},
       "Left",
       "Right"},
      // Rokoko Studio's own actor (its live stream and plugins).
      {"Rokoko Studio",
       {{{"hip", "Hips"},
         {"neck"},
         {"head"},
         {"UpperArm"},
         {"LowerArm"},
         {"Hand"},
         {"UpLeg"},
         {"Leg"},
         {"Foot"}}},
       "left",
       "right"},
      // OptiTrack Motive's own names, often behind a "Skeleton_" or take-name prefix.
      {"OptiTrack Motive",
       {{{"Hip"}, {"Neck"}, {"Head"}, {"UArm"}, {"FArm"}, {"Hand"}, {"Thigh"}, {"Shin"}, {"Foot"}}},
       "L",
       "R"},
      // Blender: Rigify's metarig (its "spine" chain is hips, then up to spine.006, the head) and
      // the older one (hips, spine, chest, neck, head).
      {"Blender Rigify",
       {{{"hips", "pelvis", "spine"},
         {"neck", "spine.004"},
         {"head", "spine.006"},
         {"upper_arm"},
         {"forearm"},
         {"hand"},
         {"thigh"},
         {"shin"},
         {"foot"}}},
       ".L",
       ".R"},
      // Poser's names, and DAZ Genesis's split bones.
      {"Poser/DAZ",
       {{{"hip", "pelvis"},
         {"neck", "neckLower"},
         {"head"},
         {"Shldr", "ShldrBend"},
         {"ForeArm", "ForearmBend"},
         {"Hand"},
         {"Thigh", "ThighBend"},
         {"Shin"},
         {"Foot"}}},
       "l",
       "r"},
      // 3ds Max Biped ("Bip01 L Thigh" once its prefix is dropped) and Unreal's mannequin
      // ("thigh_l", "calf_l", "lowerarm_l").
      {"3ds Max Biped/Unreal",
       {{{"Pelvis"},
         {"Neck", "neck_01"},
         {"Head"},
         {"UpperArm"},
         {"Forearm", "lowerarm"},
         {"Hand"},
         {"Thigh"},
         {"Calf"},
         {"Foot"}}},
       "L ",
       "R "},
  };
  return schemes;
}

bool IsSeparator(char c) { return c == '_' || c == '.' || c == '-' || c == ' '; }

// Lower case without separators: "upper_arm.L" -> "upperarml".
std::string Normalize(std::string_view name) {
  std::string out;
  for (char c : name)
    if (!IsSeparator(c)) out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// The name without a namespace ("mixamorig:Hips", "Armature|Hips").
std::string_view WithoutNamespace(std::string_view name) {
  const std::size_t cut = name.find_last_of(":|");
  return cut == std::string_view::npos ? name : name.substr(cut + 1);
}

// The first word up to a separator other than '.', or the whole name.
std::string_view FirstWord(std::string_view name) {
  const std::size_t cut = name.find_first_of("_- ");
  return cut == std::string_view::npos ? name : name.substr(0, cut);
}

// A first word at least 80% of the joints start with (or are), else empty: a take's or
// skeleton's name in front of every joint ("Skeleton_Hip", "Bip01 Pelvis").
std::string SharedPrefix(const BvhMotion& m) {
  std::map<std::string_view, int> counts;
  int joints = 0;
  for (const BvhJoint& j : m.joints) {
    if (j.end_site) continue;
    ++joints;
    const std::string_view name = WithoutNamespace(j.name);
    const std::string_view word = FirstWord(name);
    if (word.size() < name.size() || joints == 1) ++counts[word];
  }
  for (const auto& [word, count] : counts)
    if (joints >= 4 && !word.empty() && 5 * count >= 4 * joints) return std::string(word);
  return "";
}

// A joint's readings as (side, normalised base): unsided, and each side spelling that fits.
std::vector<std::pair<char, std::string>> Readings(std::string_view name,
                                                   const std::string& prefix) {
  name = WithoutNamespace(name);
  if (!prefix.empty() && name.size() > prefix.size() && name.substr(0, prefix.size()) == prefix &&
      IsSeparator(name[prefix.size()]))
    name.remove_prefix(prefix.size() + 1);
  const std::string n = Normalize(name);
  std::vector<std::pair<char, std::string>> out = {{0, n}};
  for (const auto& [word, side] :
       {std::pair<std::string_view, char>{"left", 'L'}, {"right", 'R'}, {"l", 'L'}, {"r", 'R'}}) {
    if (n.size() <= word.size()) continue;
    if (n.compare(0, word.size(), word) == 0) out.emplace_back(side, n.substr(word.size()));
    if (n.compare(n.size() - word.size(), word.size(), word) == 0)
      out.emplace_back(side, n.substr(0, n.size() - word.size()));
  }
  return out;
}

// How the scheme would spell a role's first name, for messages: "LeftForeArm", "forearm.L".
std::string Spelling(const Scheme& s, Role role) {
  const auto [part, side] = kRoleParts[static_cast<std::size_t>(role)];
  const std::string& base = s.names[part].front();
  if (side == 0) return base;
  const std::string& mark = side == 'L' ? s.left : s.right;
  return mark.front() == '.' ? base + mark : mark + base;
}

}  // namespace

const std::vector<std::string>& NamingSchemes() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const Scheme& s : Schemes()) out.push_back(s.name);
    return out;
  }();
  return names;
}

NamedRoles NameRoles(const BvhMotion& motion) {
  // Every joint's readings and depth, once.
  const std::string prefix = SharedPrefix(motion);
  std::vector<std::vector<std::pair<char, std::string>>> readings(motion.joints.size());
  std::vector<int> depth(motion.joints.size(), 0);
  for (std::size_t j = 0; j < motion.joints.size(); ++j) {
    const BvhJoint& joint = motion.joints[j];
    if (joint.parent >= 0) depth[j] = depth[static_cast<std::size_t>(joint.parent)] + 1;
    if (!joint.end_site) readings[j] = Readings(joint.name, prefix);
  }
  NamedRoles best;
  best.count = -1;
  for (const Scheme& scheme : Schemes()) {
    NamedRoles found;
    found.scheme = scheme.name;
    found.joint.fill(-1);
    for (int r = 0; r < kRoleCount; ++r) {
      const auto [part, side] = kRoleParts[static_cast<std::size_t>(r)];
      // The preferred name first, then the joint nearest the root, then file order.
      std::tuple<std::size_t, int, int> choice{scheme.names[part].size(), 0, -1};
      for (std::size_t a = 0; a < scheme.names[part].size(); ++a) {
        const std::pair<char, std::string> want{side, Normalize(scheme.names[part][a])};
        for (std::size_t j = 0; j < motion.joints.size(); ++j) {
          const std::tuple<std::size_t, int, int> here{a, depth[j], static_cast<int>(j)};
          if (here < choice &&
              std::find(readings[j].begin(), readings[j].end(), want) != readings[j].end() &&
              std::find(found.joint.begin(), found.joint.end(), static_cast<int>(j)) ==
                  found.joint.end())
            choice = here;
        }
      }
      const int joint = std::get<2>(choice);
      found.joint[static_cast<std::size_t>(r)] = joint;
      if (joint >= 0)
        ++found.count;
      else
        found.wanted[static_cast<std::size_t>(r)] = Spelling(scheme, static_cast<Role>(r));
    }
    if (found.count > best.count) best = std::move(found);
  }
  return best;
}

}  // namespace odori::observe

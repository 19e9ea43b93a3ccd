#include "server/space/choregraphe_behavior.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>

#include "common/file_io.h"
#include "server/space/choregraphe_curve.h"
#include "server/space/choregraphe_xml.h"
#include "server/space/demonstration_limits.h"

namespace odori::space {
namespace {

using choregraphe::CurveKey;
using choregraphe::Handle;
using choregraphe::XarBox;
using choregraphe::XarCurve;
using choregraphe::XarDiagram;
using choregraphe::XarTimeline;

bool HasMotion(const XarTimeline& t) {
  if (!t.enabled) return false;
  for (const XarCurve& c : t.curves)
    if (!c.mute && !c.keys.empty()) return true;
  return false;
}

// A motion timeline and the box path that names it (boxes below the root, "" for the root).
struct FoundTimeline {
  const XarBox* box = nullptr;
  const XarTimeline* timeline = nullptr;
  std::string path;
};

// Every diagram inside a box: its timelines' keyframes, then any Diagram of its own.
template <class Visit>
void ForEachDiagram(const XarBox& box, Visit&& visit) {
  for (const XarTimeline& t : box.timelines)
    for (const XarDiagram& d : t.keyframe_diagrams) visit(d);
  for (const XarDiagram& d : box.diagrams) visit(d);
}

// Depth-first in file order: the document order of the motion timelines.
void CollectTimelines(const XarBox& box, const std::string& path, std::vector<FoundTimeline>* out) {
  for (const XarTimeline& t : box.timelines)
    if (HasMotion(t)) out->push_back({&box, &t, path});
  ForEachDiagram(box, [&](const XarDiagram& d) {
    for (const XarBox& child : d.boxes) {
      const std::string name = child.name.empty() ? "box " + std::to_string(child.id) : child.name;
      CollectTimelines(child, path.empty() ? name : path + "/" + name, out);
    }
  });
}

// The boxes a behavior plays, in the order signals reach them: from the enclosing box's onLoad
// and onStart into each diagram, then from each played box's outputs to the next boxes' onStart,
// breadth first (boxes a signal reaches together in Link order).
class PlayOrder {
 public:
  explicit PlayOrder(const XarBox& root) { Play(root); }
  [[nodiscard]] const std::vector<const XarBox*>& boxes() const { return played_; }

 private:
  static bool Starts(const choregraphe::XarPort& input) {
    return input.nature == 2 || (input.nature == -1 && input.name == "onStart");
  }
  static bool Enters(const choregraphe::XarPort& input) {
    return Starts(input) || input.nature == 0 || (input.nature == -1 && input.name == "onLoad");
  }
  static bool HasInput(const XarBox& box, long long id, bool (*kind)(const choregraphe::XarPort&)) {
    for (const auto& input : box.inputs)
      if (input.id == id && kind(input)) return true;
    return false;
  }
  static const XarBox* Find(const XarDiagram& d, long long id) {
    for (const XarBox& b : d.boxes)
      if (b.id == id) return &b;
    return nullptr;
  }

  void Play(const XarBox& box) {
    if (!seen_.insert(&box).second) return;
    played_.push_back(&box);
    ForEachDiagram(box, [&](const XarDiagram& d) { PlayDiagram(d, box); });
  }

  void PlayDiagram(const XarDiagram& d, const XarBox& owner) {
    std::vector<const XarBox*> queue;
    auto follow = [&](long long from_owner, auto&& from_port) {
      for (const choregraphe::XarLink& link : d.links) {
        if (link.output_owner != from_owner || !from_port(link.output)) continue;
        const XarBox* next = link.input_owner == 0 ? nullptr : Find(d, link.input_owner);
        if (next && HasInput(*next, link.input, Starts) && !seen_.count(next))
          queue.push_back(next);
      }
    };
    follow(0, [&](long long port) { return HasInput(owner, port, Enters); });
    for (std::size_t i = 0; i < queue.size(); ++i) {
      const XarBox* box = queue[i];
      if (seen_.count(box)) continue;
      Play(*box);
      follow(box->id, [](long long) { return true; });
    }
  }

  std::vector<const XarBox*> played_;
  std::set<const XarBox*> seen_;
};

std::string At(const std::string& source, int line, const std::string& box) {
  return source + ":" + std::to_string(line) + " (box '" + box + "')";
}

Result<Handle> HandleOf(const choregraphe::XarTangent& t, const std::string& where) {
  if (t.interpolation == "bezier") return Handle::kBezier;
  if (t.interpolation == "linear") return Handle::kLinear;
  if (t.interpolation == "constant") return Handle::kConstant;
  return Fail(where, "interpType '" + t.interpolation + "' is not bezier, linear or constant");
}

// One curve read for playing: its joint, its keys in the curve's unit, and the factor to the
// robot's unit.
struct PlayedCurve {
  std::string joint;
  std::vector<CurveKey> keys;
  std::vector<int> lines;
  double to_robot = 1.0;
};

// What one behavior file gave: its demonstrations, or why it gave none.
struct BehaviorRead {
  std::vector<Demonstration> demonstrations;
  std::string no_motion;  // set when there are none
};

class TimelineReader {
 public:
  TimelineReader(const std::string& source, const std::string& file_hash,
                 const robot::RobotModel& robot, const SpaceDefinition& space,
                 const ReadOptions& options)
      : source_(source), file_hash_(file_hash), robot_(robot), space_(space), options_(options) {}

  // The timeline's demonstration, or nullopt when none of its curves drives a robot joint.
  Result<std::optional<Demonstration>> Read(const FoundTimeline& found, const std::string& name,
                                            const std::string& shown_path) {
    const XarTimeline& t = *found.timeline;
    Demonstration d;
    d.name = name;
    d.format = "choregraphe";
    d.source = source_;
    d.content_hash = ContentHash(file_hash_ + "/" + shown_path);
    const std::string where = At(source_, t.line, shown_path) + ", Timeline";
    if (t.fps <= 0 || t.fps > 1000)
      return Fail(where + " fps",
                  "must be a positive number of frames per second, not " + std::to_string(t.fps));
    const long long first = t.start_frame;
    const long long last = t.end_frame > 0 ? t.end_frame : std::numeric_limits<long long>::max();

    std::vector<PlayedCurve> curves;
    std::map<std::string, int> curve_line;  // joint -> line of its curve
    long long past_end = 0, before_start = 0;
    for (const XarCurve& c : t.curves) {
      if (c.mute || c.keys.empty()) continue;
      const std::string at = At(source_, c.line, shown_path) + ", ActuatorCurve";
      if (c.actuator.empty()) return Fail(at, "has no actuator");
      if (c.unit < -1 || c.unit > 1)
        return Fail(at + " " + c.actuator + " unit",
                    std::to_string(c.unit) + " is not 0 (degrees), 1 (0..1) or -1");
      ODORI_ASSIGN_OR_RETURN(
          joint, ResolveDemonstrationJoint(robot_, c.actuator, at + " " + c.actuator, options_,
                                           &d.adjustments));
      if (!joint) continue;
      if (auto [it, fresh] = curve_line.try_emplace(c.actuator, c.line); !fresh)
        return Fail(at + " " + c.actuator, "a second curve for the joint (the first is at line " +
                                               std::to_string(it->second) + ")");
      ODORI_ASSIGN_OR_RETURN(curve, Curve(c, shown_path));
      // Only the keys between start_frame and end_frame play.
      long long in_range = 0, early = 0, late = 0;
      for (const CurveKey& k : curve.keys) {
        if (k.frame < static_cast<double>(first))
          ++early;
        else if (k.frame > static_cast<double>(last))
          ++late;
        else
          ++in_range;
      }
      if (in_range == 0) {
        d.adjustments.notes.push_back(c.actuator +
                                      ": every key lies outside the frames the "
                                      "timeline plays (start_frame " +
                                      std::to_string(first) + ", end_frame " +
                                      std::to_string(t.end_frame) + "): not read");
        continue;
      }
      before_start += early;
      past_end += late;
      choregraphe::ResolveAutoHandles(curve.keys);
      curves.push_back(std::move(curve));
    }
    if (curves.empty()) return std::optional<Demonstration>();
    if (past_end > 0)
      d.adjustments.notes.push_back(std::to_string(past_end) + " key(s) past end_frame " +
                                    std::to_string(t.end_frame) + " do not play (not read)");
    if (before_start > 0)
      d.adjustments.notes.push_back(std::to_string(before_start) + " key(s) before start_frame " +
                                    std::to_string(t.start_frame) + " do not play (not read)");

    // A pose wherever some curve has a key that plays; its line is the first such key's.
    std::map<long long, int> pose_line;
    for (const PlayedCurve& c : curves)
      for (std::size_t k = 0; k < c.keys.size(); ++k) {
        const auto frame = static_cast<long long>(c.keys[k].frame);
        if (frame < first || frame > last) continue;
        auto [it, fresh] = pose_line.try_emplace(frame, c.lines[k]);
        if (!fresh) it->second = std::min(it->second, c.lines[k]);
      }
    for (const PlayedCurve& c : curves) d.joints.push_back(c.joint);
    d.poses.reserve(pose_line.size());
    std::vector<double> frames;
    for (const auto& [frame, line] : pose_line) {
      frames.push_back(static_cast<double>(frame));
      DemoPose pose;
      pose.name = "frame " + std::to_string(frame);
      pose.time = static_cast<double>(frame) / static_cast<double>(t.fps);
      pose.line = line;
      pose.values.reserve(curves.size());
      pose.defined.assign(curves.size(), true);
      d.poses.push_back(std::move(pose));
    }
    // Each curve evaluated at every pose's frame, walking its segments once.
    for (const PlayedCurve& c : curves) {
      std::size_t segment = 0;
      for (std::size_t p = 0; p < frames.size(); ++p) {
        const double f = frames[p];
        while (segment + 1 < c.keys.size() && c.keys[segment + 1].frame <= f) ++segment;
        double v = c.keys[segment].value;  // on a key, or held before the first and after the last
        if (f > c.keys[segment].frame && segment + 1 < c.keys.size())
          v = choregraphe::SegmentValueAt(c.keys[segment], c.keys[segment + 1], f);
        d.poses[p].values.push_back(v * c.to_robot);
      }
    }
    ODORI_TRY(ConformPoses(&d, robot_, space_, options_, [&](std::size_t p) {
      return At(source_, d.poses[p].line, shown_path) + " " + d.poses[p].name;
    }));
    return std::optional<Demonstration>(std::move(d));
  }

 private:
  Result<PlayedCurve> Curve(const XarCurve& c, const std::string& shown_path) {
    PlayedCurve curve;
    curve.joint = c.actuator;
    // The runtime's units: 0 degrees, 1 as the robot takes it, -1 hands 0..1 and degrees else.
    const bool hand = c.actuator == "LHand" || c.actuator == "RHand";
    curve.to_robot = c.unit == 1 || (c.unit == -1 && hand) ? 1.0 : std::numbers::pi / 180.0;
    for (const choregraphe::XarKey& k : c.keys) {
      // Made only for an error: a dance has tens of thousands of keys.
      auto at = [&] { return At(source_, k.line, shown_path) + ", Key of " + c.actuator; };
      if (k.frame < 0) return Fail(at(), "frame " + std::to_string(k.frame) + " is negative");
      if (!curve.keys.empty() && static_cast<double>(k.frame) <= curve.keys.back().frame)
        return Fail(at(), "keys out of order: frame " + std::to_string(k.frame) + " after frame " +
                              std::to_string(static_cast<long long>(curve.keys.back().frame)));
      if (!std::isfinite(k.value)) return Fail(at(), "value is not a finite number");
      CurveKey key;
      key.frame = static_cast<double>(k.frame);
      key.value = k.value;
      if (k.left) {
        ODORI_ASSIGN_OR_RETURN(
            kind, HandleOf(*k.left, At(source_, k.left->line, shown_path) + ", Tangent"));
        if (!std::isfinite(k.left->abscissa) || !std::isfinite(k.left->ordinate))
          return Fail(At(source_, k.left->line, shown_path) + ", Tangent",
                      "parameters must be finite numbers");
        key.left = kind;
        key.left_dframe = std::min(0.0, k.left->abscissa);
        key.left_dvalue = k.left->ordinate;
      }
      if (k.right) {
        ODORI_ASSIGN_OR_RETURN(
            kind, HandleOf(*k.right, At(source_, k.right->line, shown_path) + ", Tangent"));
        if (!std::isfinite(k.right->abscissa) || !std::isfinite(k.right->ordinate))
          return Fail(At(source_, k.right->line, shown_path) + ", Tangent",
                      "parameters must be finite numbers");
        key.right = kind;
        key.right_dframe = std::max(0.0, k.right->abscissa);
        key.right_dvalue = k.right->ordinate;
      }
      curve.keys.push_back(key);
      curve.lines.push_back(k.line);
    }
    return curve;
  }

  const std::string& source_;
  const std::string& file_hash_;
  const robot::RobotModel& robot_;
  const SpaceDefinition& space_;
  const ReadOptions& options_;
};

Result<BehaviorRead> ReadBehavior(std::string_view text, const std::string& source,
                                  const std::string& label, const robot::RobotModel& robot,
                                  const SpaceDefinition& space, const ReadOptions& options) {
  ODORI_ASSIGN_OR_RETURN(behavior, choregraphe::ParseXar(text, source));
  std::vector<FoundTimeline> found;
  CollectTimelines(behavior.root, "", &found);

  // Played timelines first, in play order; then the others, in file order.
  const PlayOrder order(behavior.root);
  std::vector<std::pair<const FoundTimeline*, bool>> sequence;  // timeline, linked
  for (const XarBox* box : order.boxes())
    for (const FoundTimeline& f : found)
      if (f.box == box) sequence.emplace_back(&f, true);
  for (const FoundTimeline& f : found)
    if (std::find_if(sequence.begin(), sequence.end(),
                     [&](const auto& s) { return s.first == &f; }) == sequence.end())
      sequence.emplace_back(&f, false);

  BehaviorRead out;
  const std::string file_hash = ContentHash(text);
  TimelineReader reader(source, file_hash, robot, space, options);
  std::map<std::string, int> uses;   // box path -> timelines seen under it
  std::vector<std::string> foreign;  // joints of timelines that drive none of the robot's
  for (const auto& [f, linked] : sequence) {
    std::string path = f->path.empty() ? behavior.root.name : f->path;
    if (path.empty()) path = "root";
    if (const int n = ++uses[path]; n > 1) path += " #" + std::to_string(n);
    ODORI_ASSIGN_OR_RETURN(d, reader.Read(*f, label + "/" + path, path));
    if (!d) {
      for (const XarCurve& c : f->timeline->curves)
        if (!c.mute && std::find(foreign.begin(), foreign.end(), c.actuator) == foreign.end())
          foreign.push_back(c.actuator);
      continue;
    }
    if (!linked)
      d->adjustments.notes.push_back(
          "no Link from the behavior's start reaches this timeline: Choregraphe never plays it");
    out.demonstrations.push_back(std::move(*d));
  }
  if (out.demonstrations.empty()) {
    out.no_motion =
        "has no motion timeline (an enabled Timeline with an unmuted ActuatorCurve "
        "holding keys)";
    if (!foreign.empty()) {
      std::string joints;
      for (const std::string& j : foreign) joints += (joints.empty() ? "" : ", ") + j;
      out.no_motion += " for robot '" + robot.name() + "': its timelines drive only " + joints;
    }
  }
  return out;
}

}  // namespace

Result<std::vector<Demonstration>> ReadChoregrapheBehavior(
    std::string_view text, const std::string& source, const std::string& label,
    const robot::RobotModel& robot, const SpaceDefinition& space, const ReadOptions& options) {
  ODORI_ASSIGN_OR_RETURN(read, ReadBehavior(text, source, label, robot, space, options));
  if (read.demonstrations.empty()) return Fail(source, "the behavior " + read.no_motion);
  return std::move(read.demonstrations);
}

std::string ChoregrapheBehaviorLabel(const std::filesystem::path& xar) {
  const std::string stem = xar.stem().string();
  if (stem != "behavior") return stem;
  const std::string folder = xar.parent_path().filename().string();
  return folder.empty() || folder == "." ? stem : folder;
}

Result<std::vector<Demonstration>> LoadChoregrapheProject(const std::filesystem::path& path,
                                                          const robot::RobotModel& robot,
                                                          const SpaceDefinition& space,
                                                          const ReadOptions& options) {
  std::filesystem::path pml = path;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    std::vector<std::filesystem::path> found;
    for (const auto& entry : std::filesystem::directory_iterator(path, ec))
      if (entry.is_regular_file(ec) && LowercaseExtension(entry.path()) == "pml")
        found.push_back(entry.path());
    if (ec) return Fail(path.string(), "cannot list the folder: " + ec.message());
    std::sort(found.begin(), found.end());
    if (found.empty()) return Fail(path.string(), "holds no Choregraphe project (.pml file)");
    if (found.size() > 1)
      return Fail(path.string(), "holds " + std::to_string(found.size()) +
                                     " Choregraphe projects (.pml files); name one of them");
    pml = found.front();
  }
  ODORI_ASSIGN_OR_RETURN(text, ReadTextFile(pml, "Choregraphe project"));
  ODORI_ASSIGN_OR_RETURN(project, choregraphe::ParsePml(text, pml.string()));
  const std::string project_label = project.name.empty() ? pml.stem().string() : project.name;
  if (project.behaviors.empty())
    return Fail(pml.string(), "lists no behavior (no BehaviorDescription)");

  std::vector<Demonstration> out;
  std::string reasons;
  for (const choregraphe::PmlBehavior& b : project.behaviors) {
    const bool own_folder = b.src.empty() || b.src == ".";
    const std::filesystem::path file =
        (own_folder ? pml.parent_path() : pml.parent_path() / b.src) /
        (b.xar.empty() ? std::string("behavior.xar") : b.xar);
    auto xar = ReadTextFile(file, "Choregraphe behavior");
    if (!xar.ok())
      return Fail(pml.string() + ":" + std::to_string(b.line),
                  "lists a behavior that cannot be read (" + xar.error().ToString() + ")");
    const std::string label =
        project_label + "/" + (own_folder ? (b.name.empty() ? "behavior" : b.name) : b.src);
    ODORI_ASSIGN_OR_RETURN(read, ReadBehavior(*xar, file.string(), label, robot, space, options));
    if (read.demonstrations.empty()) reasons += "; " + file.string() + " " + read.no_motion;
    for (Demonstration& d : read.demonstrations) out.push_back(std::move(d));
  }
  if (out.empty())
    return Fail(pml.string(), "no behavior of the project has a motion timeline" + reasons);
  return out;
}

}  // namespace odori::space

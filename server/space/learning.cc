#include "server/space/learning.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <span>

#include "common/text.h"
#include "server/space/demonstration_limits.h"

namespace odori::space {
namespace {

// The learned elements of one limb that a pose may be Same as (Eq. 3): the stored ones, then
// those planned from earlier poses, ranked in that order. Kept sorted along one joint of the
// limb (the one the demonstration spreads over most), so that a query compares only elements
// within 2 d_i of it along that joint: a long dance's thousands of poses cost what a few do,
// and the element found is the one a scan in rank order would find first.
class SameCandidates {
 public:
  SameCandidates(int axis, double neighborhood)
      : axis_(axis), neighborhood_(neighborhood), window_(2.0 * neighborhood * (1.0 + 1e-9)) {}

  void Add(std::span<const double> values, std::int64_t ref) {
    by_axis_.emplace(values[static_cast<std::size_t>(axis_)],
                     Candidate{{values.begin(), values.end()}, rank_++, ref});
  }

  // The reference of the lowest-ranked candidate Same as q, or 0.
  [[nodiscard]] std::int64_t First(std::span<const double> q) const {
    const double at = q[static_cast<std::size_t>(axis_)];
    const Candidate* best = nullptr;
    for (auto it = by_axis_.upper_bound(at - window_);
         it != by_axis_.end() && it->first < at + window_; ++it)
      if ((!best || it->second.rank < best->rank) && Same(it->second.values, q, neighborhood_))
        best = &it->second;
    return best ? best->ref : 0;
  }

 private:
  struct Candidate {
    std::vector<double> values;
    std::int64_t rank;
    std::int64_t ref;  // > 0 a stored element's id, < 0 -(planned index + 1)
  };
  int axis_;
  double neighborhood_;
  double window_;
  std::int64_t rank_ = 0;
  std::multimap<double, Candidate> by_axis_;
};

}  // namespace

Result<LearnReport> Learn(DanceSpace* space, const robot::RobotModel& robot,
                          const Demonstration& demo) {
  LearnReport report;
  report.demonstration = demo.name;
  const std::size_t num_limbs = space->limbs().size();
  report.new_elements.assign(num_limbs, 0);
  report.known_elements.assign(num_limbs, 0);
  if (space->FindDemonstrationByHash(demo.content_hash)) {
    report.already_learned = true;
    return report;
  }

  // Column of each space joint in the demonstration (-1: not recorded).
  const SpaceDefinition& def = space->definition();
  std::vector<int> column(def.joints.size(), -1);
  for (std::size_t c = 0; c < demo.joints.size(); ++c)
    if (auto k = def.FindJoint(demo.joints[c])) column[*k] = static_cast<int>(c);

  // Mimic joints follow their masters, as on the robot.
  std::vector<DemoPose> poses = demo.poses;
  for (const robot::Joint& j : robot.joints()) {
    if (!j.mimic) continue;
    const std::string& master = robot.joints()[j.mimic->master].name;
    int jc = -1, mc = -1;
    for (std::size_t c = 0; c < demo.joints.size(); ++c) {
      if (demo.joints[c] == j.name) jc = static_cast<int>(c);
      if (demo.joints[c] == master) mc = static_cast<int>(c);
    }
    if (jc < 0 || mc < 0) continue;
    int disagreements = 0;
    for (DemoPose& pose : poses) {
      if (!pose.defined[mc]) continue;
      const double follow = j.mimic->multiplier * pose.values[mc] + j.mimic->offset;
      if (pose.defined[jc] && std::abs(pose.values[jc] - follow) > 1e-6) ++disagreements;
      pose.values[jc] = follow;
      pose.defined[jc] = true;
    }
    if (disagreements > 0)
      report.warnings.push_back(demo.source + ": " + j.name + " differs from " + master + " in " +
                                std::to_string(disagreements) + " pose(s); the robot moves " +
                                j.name + " with " + master + ", so its values were used");
  }

  // Plan every addition first, so that an error leaves the space untouched.
  struct PlannedElement {
    int limb;
    std::vector<double> values;
    int pose;
  };
  std::vector<PlannedElement> planned;
  std::vector<std::vector<std::int64_t>> pose_elements(
      poses.size());  // >0 stored id, <0 -(planned+1)
  // Each limb's candidates, sorted along the joint whose values here spread most.
  std::vector<SameCandidates> candidates;
  for (std::size_t l = 0; l < num_limbs; ++l) {
    const Limb& limb = space->limbs()[l];
    int axis = 0;
    double widest = -1.0;
    for (std::size_t i = 0; i < limb.joints.size(); ++i) {
      const int c = column[limb.joints[i]];
      if (c < 0) continue;
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const DemoPose& pose : poses)
        if (pose.defined[c]) lo = std::min(lo, pose.values[c]), hi = std::max(hi, pose.values[c]);
      const double spread = FromRobot(def.joints[limb.joints[i]].unit, hi - lo);
      if (spread > widest) widest = spread, axis = static_cast<int>(i);
    }
    candidates.emplace_back(axis, limb.neighborhood);
    const ElementTable& table = space->elements(static_cast<int>(l));
    for (std::size_t r = 0; r < table.size(); ++r)
      if (table.origin(r) == Origin::kLearned) candidates.back().Add(table.values(r), table.id(r));
  }
  for (std::size_t p = 0; p < poses.size(); ++p) {
    const DemoPose& pose = poses[p];
    pose_elements[p].assign(num_limbs, 0);
    for (std::size_t l = 0; l < num_limbs; ++l) {
      const Limb& limb = space->limbs()[l];
      std::vector<double> values;
      bool complete = true;
      for (int k : limb.joints) {
        if (column[k] < 0 || !pose.defined[column[k]]) {
          complete = false;
          break;
        }
        const JointDomain& domain = def.joints[k];
        const double v = FromRobot(domain.unit, pose.values[column[k]]);
        // At the domain's precision: a value on the robot's limit is on the domain's bound,
        // which LoadSpaceConfig rounded inward from that limit by up to kDomainPrecision.
        if (!domain.Contains(v, kDomainPrecision))
          return Fail(demo.source + ": pose '" + pose.name + "', " + domain.name,
                      FormatNumber(v) + " " + std::string(UnitName(domain.unit)) +
                          " is outside the space's domain [" + FormatNumber(domain.lower) + ", " +
                          FormatNumber(domain.upper) + "]");
        values.push_back(std::min(std::max(v, domain.lower), domain.upper));
      }
      if (!complete) continue;
      // Same as a stored element or one planned from an earlier pose: reuse it.
      std::int64_t found = candidates[l].First(values);
      if (found > 0) ++report.known_elements[l];
      if (!found) {
        found = -static_cast<std::int64_t>(planned.size() + 1);
        candidates[l].Add(values, found);
        planned.push_back({static_cast<int>(l), std::move(values), static_cast<int>(p)});
        ++report.new_elements[l];
      }
      pose_elements[p][l] = found;
    }
  }

  // Commit: demonstration, elements, postures, routine.
  DemonstrationRecord record;
  record.id = space->NextId();
  record.name = demo.name;
  record.format = demo.format;
  record.source = demo.source;
  record.content_hash = demo.content_hash;
  for (const DemoPose& pose : poses) record.pose_names.push_back(pose.name);
  record.adjustments = demo.adjustments;
  space->AddDemonstration(record);

  std::vector<ElementId> planned_ids;
  for (const PlannedElement& e : planned) {
    planned_ids.push_back(space->NextId());
    space->mutable_elements(e.limb).AppendLearned(planned_ids.back(), e.values, record.id, e.pose);
  }
  Routine routine;
  routine.name = demo.name;
  routine.demonstration = record.id;
  for (std::size_t p = 0; p < poses.size(); ++p) {
    Posture posture;
    bool complete = true;
    for (std::int64_t ref : pose_elements[p]) {
      if (ref == 0) {  // the pose did not drive every joint of this limb
        complete = false;
        break;
      }
      posture.elements.push_back(ref > 0 ? ref : planned_ids[static_cast<std::size_t>(-ref - 1)]);
    }
    if (!complete) continue;
    posture.id = space->NextId();
    posture.name = demo.name + "/" + poses[p].name;
    posture.demonstration = record.id;
    routine.steps.push_back({posture.id, poses[p].time});
    space->AddPosture(std::move(posture));
    ++report.postures;
  }
  if (!routine.steps.empty() && !space->FindRoutine(routine.name)) {
    routine.id = space->NextId();
    space->AddRoutine(std::move(routine));
    report.routine = true;
  } else if (!routine.steps.empty()) {
    report.warnings.push_back("a routine named '" + routine.name +
                              "' exists already; the postures were learned without a new routine");
  }
  return report;
}

Result<std::vector<LearnedFile>> LearnFiles(DanceSpace* space, const robot::RobotModel& robot,
                                            const std::vector<std::filesystem::path>& files,
                                            const ReadOptions& options) {
  // Every file is read before anything is learned.
  std::vector<LearnedFile> out;
  for (const auto& f : files) {
    auto demos = LoadDemonstrations(f, robot, space->definition(), options);
    if (!demos.ok()) return demos.error();
    for (Demonstration& d : *demos) out.push_back({std::move(d), {}});
  }
  const SpaceMark mark = space->Mark();
  for (LearnedFile& file : out) {
    auto report = Learn(space, robot, file.demonstration);
    if (!report.ok()) {
      space->TruncateTo(mark);
      return report.error();
    }
    file.report = std::move(*report);
  }
  return out;
}

}  // namespace odori::space

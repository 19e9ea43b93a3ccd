#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/result.h"
#include "server/space/element_table.h"
#include "server/space/units.h"

namespace odori::space {

/// K_i with its domain B_i: a robot joint and the range of values the dance space may use, in
/// dance-space units (degrees; percent for hands).
struct JointDomain {
  std::string name;
  double lower = 0.0;
  double upper = 0.0;
  Unit unit = Unit::kDegree;

  [[nodiscard]] bool Contains(double v, double tolerance = 1e-9) const {
    return v >= lower - tolerance && v <= upper + tolerance;
  }
  /// v scaled to [0, 1] by the domain (0.5 for a domain of one value).
  [[nodiscard]] double Scaled(double v) const {
    return upper > lower ? (v - lower) / (upper - lower) : 0.5;
  }
};

/// D_i: whether a limb may imagine new elements (kFree, 0) or keeps learned elements only
/// (kConstrained, 1): the release-constrained algorithm.
enum class Constraint { kFree = 0, kConstrained = 1 };

/// L_i: a named group of joints with its constraint, its neighbourhood d_i (dance-space units)
/// and the most elements it may hold.
struct Limb {
  std::string name;         ///< e.g. "L1"
  std::string title;        ///< e.g. "head"
  std::vector<int> joints;  ///< indices into SpaceDefinition::joints
  Constraint constraint = Constraint::kFree;
  double neighborhood = 1.0;
  std::int64_t capacity = 1'000'000;
};

/// The robot a space was made for, kept with the space so that a database is self-contained.
struct RobotSource {
  std::string name;             ///< URDF robot name
  std::string urdf;             ///< URDF text
  std::string coupling_limits;  ///< odori-coupling-limits JSON text, may be empty
};

/// What is fixed when a space is created: K, B, L, D and the robot.
struct SpaceDefinition {
  std::string name;
  RobotSource robot;
  std::vector<JointDomain> joints;
  std::vector<Limb> limbs;

  [[nodiscard]] std::optional<int> FindJoint(std::string_view name) const;
  [[nodiscard]] std::optional<int> FindLimb(std::string_view name) const;
};

/// Eq. 1: MAX_i = floor((Dmin.upper - Dmin.lower + 1) / 2), Dmin the narrowest domain of the
/// limb's joints. The neighbourhood d_i must be a positive integer no larger than MAX_i.
double MaxNeighborhood(const SpaceDefinition& def, const Limb& limb);

/// Checks names are unique, every limb joint exists and belongs to one limb only, domains are
/// finite and ordered, d_i satisfies Eq. 1 and capacities are positive. Errors name the field.
Result<void> ValidateDefinition(const SpaceDefinition& def);

/// Eq. 2 (PSI): Euclidean distance between two elements of one limb.
double Psi(std::span<const double> a, std::span<const double> b);
/// Eq. 3 (Same): S(a, b) < 2 d_i.
bool Same(std::span<const double> a, std::span<const double> b, double neighborhood);

/// The values of one joint of a demonstration that lay past the robot's limit or the space's
/// domain and were moved onto it.
struct JointClamp {
  std::string joint;
  Unit unit = Unit::kDegree;    ///< of largest_excess: degrees, percent for hands
  std::int64_t clamped = 0;     ///< values moved onto a bound
  std::int64_t values = 0;      ///< values the demonstration gave this joint
  double largest_excess = 0.0;  ///< how far past its bound the farthest value lay (> 0)

  bool operator==(const JointClamp&) const = default;
};

/// What was changed or left out to bring a demonstration file onto the robot and into the
/// space: part of the demonstration's provenance, stored with it.
struct DemonstrationAdjustments {
  std::vector<JointClamp> clamped;          ///< in the demonstration's joint order
  std::vector<std::string> skipped_joints;  ///< named by the file, unknown to the robot
  std::vector<std::string> notes;           ///< e.g. a Choregraphe timeline that never plays

  [[nodiscard]] bool empty() const {
    return clamped.empty() && skipped_joints.empty() && notes.empty();
  }
  bool operator==(const DemonstrationAdjustments&) const = default;
};

/// A recorded demonstration: where learned elements came from.
struct DemonstrationRecord {
  std::int64_t id = 0;
  std::string name;
  std::string format;        ///< "odori-json", "webots-motion", "choregraphe" ...
  std::string source;        ///< file it was read from
  std::string content_hash;  ///< FNV-1a 64 of the file bytes, hex
  std::vector<std::string> pose_names;
  DemonstrationAdjustments adjustments;
};

using PostureId = std::int64_t;
using RoutineId = std::int64_t;

/// DN = {DN_1, ..., DN_|L|, B}: one element per limb (in limb order) and the aesthetic value B
/// (absent until scored).
struct Posture {
  PostureId id = 0;
  std::string name;
  std::vector<ElementId> elements;
  std::optional<double> aesthetic;
  std::int64_t demonstration = 0;  ///< learned from this demonstration, 0 if composed
};

/// One step of a routine: a posture reached at a time (seconds from the routine's start).
struct RoutineStep {
  PostureId posture = 0;
  double time = 0.0;
};

/// DC: postures at strictly increasing times.
struct Routine {
  RoutineId id = 0;
  std::string name;
  std::vector<RoutineStep> steps;
  std::int64_t demonstration = 0;  ///< learned from this demonstration, 0 if composed
};

/// Where an element lives in the space.
struct ElementRef {
  int limb = -1;
  std::size_t row = 0;
};

/// How far a space had grown at one moment; see DanceSpace::Mark().
struct SpaceMark {
  std::vector<std::size_t> elements;
  std::size_t postures = 0;
  std::size_t routines = 0;
  std::size_t demonstrations = 0;
  std::int64_t next_id = 1;
};

/// HRDES = {K, B, L, D, DA, DN, DC}: the memory dance space. Append-only: ids grow with every
/// addition, so a store persists what it has not seen by comparing ids.
class DanceSpace {
 public:
  /// Precondition: ValidateDefinition(def) succeeded.
  explicit DanceSpace(SpaceDefinition def);

  [[nodiscard]] const SpaceDefinition& definition() const { return def_; }
  [[nodiscard]] const std::string& name() const { return def_.name; }
  [[nodiscard]] const std::vector<Limb>& limbs() const { return def_.limbs; }
  [[nodiscard]] const std::vector<JointDomain>& joints() const { return def_.joints; }

  /// DA_i: the elements of limb i.
  /// The joint values of limb `limb`'s element at `row`, each scaled to [0, 1] by its domain.
  [[nodiscard]] std::vector<double> ScaledValues(int limb, std::size_t row) const;
  [[nodiscard]] const ElementTable& elements(int limb) const { return elements_[limb]; }
  [[nodiscard]] ElementTable& mutable_elements(int limb) { return elements_[limb]; }
  [[nodiscard]] const std::vector<Posture>& postures() const { return postures_; }
  [[nodiscard]] const std::vector<Routine>& routines() const { return routines_; }
  [[nodiscard]] const std::vector<DemonstrationRecord>& demonstrations() const {
    return demonstrations_;
  }

  /// Fresh ids; every kind of object draws from one sequence.
  ElementId NextId() { return next_id_++; }
  [[nodiscard]] std::int64_t next_id() const { return next_id_; }
  /// Used by stores when loading: ids at or above the largest loaded one are never handed out.
  void ReserveIdsThrough(std::int64_t id);

  /// Adds records (their ids already drawn with NextId() or loaded).
  void AddDemonstration(DemonstrationRecord d);
  void AddPosture(Posture p);
  void AddRoutine(Routine r);

  [[nodiscard]] std::optional<ElementRef> FindElement(ElementId id) const;
  [[nodiscard]] const Posture* FindPosture(PostureId id) const;
  [[nodiscard]] const Routine* FindRoutine(std::string_view name) const;
  [[nodiscard]] const DemonstrationRecord* FindDemonstrationByHash(std::string_view hash) const;

  /// The robot-unit value of every space joint for a posture (radians; fractions for hands),
  /// indexed like definition().joints. Precondition: the posture's elements exist.
  [[nodiscard]] std::vector<double> PostureRobotValues(const Posture& p) const;

  /// The current extent, and a way back to it: everything added after Mark() is dropped by
  /// TruncateTo(), so a multi-step change can be undone without copying the space.
  [[nodiscard]] SpaceMark Mark() const;
  void TruncateTo(const SpaceMark& mark);

  /// Counts of learned and imagined elements of a limb.
  [[nodiscard]] std::int64_t CountOrigin(int limb, Origin origin) const;

 private:
  SpaceDefinition def_;
  std::vector<ElementTable> elements_;
  std::vector<Posture> postures_;
  std::vector<Routine> routines_;
  std::vector<DemonstrationRecord> demonstrations_;
  std::int64_t next_id_ = 1;
};

}  // namespace odori::space

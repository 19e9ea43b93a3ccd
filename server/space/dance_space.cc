#include "server/space/dance_space.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "common/check.h"

namespace odori::space {

std::optional<int> SpaceDefinition::FindJoint(std::string_view joint) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == joint) return static_cast<int>(i);
  return std::nullopt;
}

std::optional<int> SpaceDefinition::FindLimb(std::string_view limb) const {
  for (std::size_t i = 0; i < limbs.size(); ++i)
    if (limbs[i].name == limb) return static_cast<int>(i);
  return std::nullopt;
}

double MaxNeighborhood(const SpaceDefinition& def, const Limb& limb) {
  double narrowest = std::numeric_limits<double>::infinity();
  for (int j : limb.joints)
    narrowest = std::min(narrowest, def.joints[j].upper - def.joints[j].lower);
  return std::floor((narrowest + 1.0) / 2.0);
}

Result<void> ValidateDefinition(const SpaceDefinition& def) {
  if (def.name.empty()) return Fail("name", "a space needs a name");
  std::set<std::string, std::less<>> names;
  for (std::size_t i = 0; i < def.joints.size(); ++i) {
    const JointDomain& k = def.joints[i];
    const std::string where = "joints[" + std::to_string(i) + "] (" + k.name + ")";
    if (k.name.empty() || !names.insert(k.name).second)
      return Fail(where, "joint names must be unique and non-empty");
    if (!std::isfinite(k.lower) || !std::isfinite(k.upper) || k.lower >= k.upper)
      return Fail(where, "domain must be finite with lower < upper");
  }
  if (def.limbs.empty()) return Fail("limbs", "a space needs at least one limb");
  std::set<std::string, std::less<>> limb_names;
  std::vector<int> owner(def.joints.size(), -1);
  for (std::size_t l = 0; l < def.limbs.size(); ++l) {
    const Limb& limb = def.limbs[l];
    const std::string where = "limbs[" + std::to_string(l) + "] (" + limb.name + ")";
    if (limb.name.empty() || !limb_names.insert(limb.name).second)
      return Fail(where, "limb names must be unique and non-empty");
    if (limb.joints.empty()) return Fail(where + ".joints", "a limb needs at least one joint");
    for (int j : limb.joints) {
      if (j < 0 || j >= static_cast<int>(def.joints.size()))
        return Fail(where + ".joints", "joint index out of range");
      if (owner[j] >= 0)
        return Fail(where + ".joints", "joint '" + def.joints[j].name + "' is already in limb '" +
                                           def.limbs[owner[j]].name + "'");
      owner[j] = static_cast<int>(l);
    }
    const double max_d = MaxNeighborhood(def, limb);
    if (!(limb.neighborhood >= 1.0) || limb.neighborhood != std::floor(limb.neighborhood) ||
        limb.neighborhood > max_d)
      return Fail(where + ".neighborhood",
                  "d must be an integer in [1, MAX] with MAX = " + std::to_string(int(max_d)) +
                      " (Eq. 1), got " + std::to_string(limb.neighborhood));
    if (limb.capacity < 1) return Fail(where + ".capacity", "capacity must be at least 1");
  }
  for (std::size_t j = 0; j < owner.size(); ++j)
    if (owner[j] < 0)
      return Fail("joints[" + std::to_string(j) + "] (" + def.joints[j].name + ")",
                  "joint belongs to no limb");
  return {};
}

double Psi(std::span<const double> a, std::span<const double> b) {
  ODORI_CHECK(a.size() == b.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(sum);
}

bool Same(std::span<const double> a, std::span<const double> b, double neighborhood) {
  ODORI_CHECK(a.size() == b.size());
  // Compare squares: exact at the boundary for values on the 2 d lattice.
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
  const double r = 2.0 * neighborhood;
  return sum < r * r;
}

DanceSpace::DanceSpace(SpaceDefinition def) : def_(std::move(def)) {
  ODORI_CHECK_MSG(ValidateDefinition(def_).ok(), "DanceSpace needs a validated definition");
  elements_.reserve(def_.limbs.size());
  for (const Limb& limb : def_.limbs) elements_.emplace_back(static_cast<int>(limb.joints.size()));
}

void DanceSpace::ReserveIdsThrough(std::int64_t id) { next_id_ = std::max(next_id_, id + 1); }

void DanceSpace::AddDemonstration(DemonstrationRecord d) {
  ReserveIdsThrough(d.id);
  demonstrations_.push_back(std::move(d));
}

void DanceSpace::AddPosture(Posture p) {
  ODORI_CHECK(p.elements.size() == def_.limbs.size());
  ReserveIdsThrough(p.id);
  postures_.push_back(std::move(p));
}

void DanceSpace::AddRoutine(Routine r) {
  ReserveIdsThrough(r.id);
  routines_.push_back(std::move(r));
}

std::vector<double> DanceSpace::ScaledValues(int limb, std::size_t row) const {
  const auto v = elements_[static_cast<std::size_t>(limb)].values(row);
  const std::vector<int>& joints = def_.limbs[static_cast<std::size_t>(limb)].joints;
  std::vector<double> out;
  out.reserve(joints.size());
  for (std::size_t j = 0; j < joints.size(); ++j)
    out.push_back(def_.joints[static_cast<std::size_t>(joints[j])].Scaled(v[j]));
  return out;
}

std::optional<ElementRef> DanceSpace::FindElement(ElementId id) const {
  for (std::size_t l = 0; l < elements_.size(); ++l) {
    const std::int64_t row = elements_[l].FindRow(id);
    if (row >= 0) return ElementRef{static_cast<int>(l), static_cast<std::size_t>(row)};
  }
  return std::nullopt;
}

const Posture* DanceSpace::FindPosture(PostureId id) const {
  // Postures are appended in id order.
  auto it = std::lower_bound(postures_.begin(), postures_.end(), id,
                             [](const Posture& p, PostureId v) { return p.id < v; });
  return it != postures_.end() && it->id == id ? &*it : nullptr;
}

const Routine* DanceSpace::FindRoutine(std::string_view routine) const {
  for (const Routine& r : routines_)
    if (r.name == routine) return &r;
  return nullptr;
}

const DemonstrationRecord* DanceSpace::FindDemonstrationByHash(std::string_view hash) const {
  for (const DemonstrationRecord& d : demonstrations_)
    if (d.content_hash == hash) return &d;
  return nullptr;
}

std::vector<double> DanceSpace::PostureRobotValues(const Posture& p) const {
  std::vector<double> out(def_.joints.size(), 0.0);
  for (std::size_t l = 0; l < def_.limbs.size(); ++l) {
    const ElementTable& table = elements_[l];
    const std::int64_t row = table.FindRow(p.elements[l]);
    ODORI_CHECK_MSG(row >= 0, "posture " + std::to_string(p.id) + " names missing element " +
                                  std::to_string(p.elements[l]));
    auto values = table.values(static_cast<std::size_t>(row));
    const Limb& limb = def_.limbs[l];
    for (std::size_t j = 0; j < limb.joints.size(); ++j) {
      const JointDomain& k = def_.joints[limb.joints[j]];
      out[limb.joints[j]] = ToRobot(k.unit, values[j]);
    }
  }
  return out;
}

SpaceMark DanceSpace::Mark() const {
  SpaceMark m;
  for (const ElementTable& t : elements_) m.elements.push_back(t.size());
  m.postures = postures_.size();
  m.routines = routines_.size();
  m.demonstrations = demonstrations_.size();
  m.next_id = next_id_;
  return m;
}

void DanceSpace::TruncateTo(const SpaceMark& m) {
  ODORI_CHECK(m.elements.size() == elements_.size());
  for (std::size_t l = 0; l < elements_.size(); ++l) elements_[l].Truncate(m.elements[l]);
  postures_.resize(m.postures);
  routines_.resize(m.routines);
  demonstrations_.resize(m.demonstrations);
  next_id_ = m.next_id;
}

std::int64_t DanceSpace::CountOrigin(int limb, Origin origin) const {
  const ElementTable& t = elements_[limb];
  std::int64_t n = 0;
  for (std::size_t r = 0; r < t.size(); ++r) n += t.origin(r) == origin ? 1 : 0;
  return n;
}

}  // namespace odori::space

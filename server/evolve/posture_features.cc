#include "server/evolve/posture_features.h"

#include <cmath>
#include <limits>
#include <map>

#include "server/space/robot_pose.h"
#include "sim/robot/kinematics.h"

namespace odori::evolve {

std::vector<std::string> FeatureExtractor::Names() const {
  std::vector<std::string> names;
  for (const space::JointDomain& j : space_->joints()) names.push_back(j.name);
  names.insert(names.end(), {"symmetry", "novelty", "com_margin_cm"});
  return names;
}

Eigen::VectorXd PostureFeatures::AsVector() const {
  Eigen::VectorXd v(static_cast<Eigen::Index>(joints.size()) + 3);
  for (std::size_t i = 0; i < joints.size(); ++i) v[static_cast<Eigen::Index>(i)] = joints[i];
  const auto n = static_cast<Eigen::Index>(joints.size());
  v[n] = symmetry;
  v[n + 1] = novelty;
  v[n + 2] = 100.0 * com_margin;
  return v;
}

double Symmetry(const std::vector<space::JointDomain>& joints, const std::vector<double>& values) {
  std::map<std::string, std::size_t> by_name;
  for (std::size_t i = 0; i < joints.size(); ++i) by_name[joints[i].name] = i;
  double total = 0.0;
  int pairs = 0;
  for (std::size_t l = 0; l < joints.size(); ++l) {
    const std::string& name = joints[l].name;
    if (name.size() < 2 || name[0] != 'L') continue;
    auto r = by_name.find("R" + name.substr(1));
    if (r == by_name.end()) continue;
    const bool flips =
        name.find("Roll") != std::string::npos || name.find("Yaw") != std::string::npos;
    const double mirrored = flips ? -values[r->second] : values[r->second];
    const double range = std::max(joints[l].upper - joints[l].lower, 1e-9);
    total += std::min(1.0, std::abs(values[l] - mirrored) / range);
    ++pairs;
  }
  return pairs ? 1.0 - total / pairs : 1.0;
}

Result<FeatureExtractor> FeatureExtractor::Create(const space::DanceSpace& space,
                                                  const robot::RobotModel& model) {
  ODORI_ASSIGN_OR_RETURN(feet, balance::FindFeet(model));
  return FeatureExtractor(space, model, std::move(feet));
}

Result<PostureFeatures> FeatureExtractor::Of(const std::vector<space::ElementId>& elements) const {
  const space::DanceSpace& s = *space_;
  if (elements.size() != s.limbs().size())
    return Error{"posture", "has " + std::to_string(elements.size()) + " elements for " +
                                std::to_string(s.limbs().size()) + " limbs"};
  PostureFeatures f;
  std::vector<double> values(s.joints().size(), 0.0);  // space units
  double novelty = 0.0;
  for (std::size_t l = 0; l < elements.size(); ++l) {
    const space::ElementTable& table = s.elements(static_cast<int>(l));
    const std::int64_t row = table.FindRow(elements[l]);
    if (row < 0)
      return Error{"element " + std::to_string(elements[l]),
                   "is not an element of limb " + s.limbs()[l].name};
    const auto v = table.values(static_cast<std::size_t>(row));
    const space::Limb& limb = s.limbs()[l];
    for (std::size_t j = 0; j < limb.joints.size(); ++j)
      values[static_cast<std::size_t>(limb.joints[j])] = v[j];
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t r = 0; r < table.size(); ++r)
      if (table.origin(r) == space::Origin::kLearned)
        nearest = std::min(nearest, space::Psi(v, table.values(r)));
    if (std::isfinite(nearest)) novelty += nearest / limb.neighborhood;
  }
  f.novelty = novelty / static_cast<double>(elements.size());
  for (std::size_t j = 0; j < values.size(); ++j) f.joints.push_back(s.joints()[j].Scaled(values[j]));
  f.symmetry = Symmetry(s.joints(), values);
  space::Posture posture;
  posture.elements = elements;
  ODORI_ASSIGN_OR_RETURN(q, space::ToConfiguration(s, *model_, s.PostureRobotValues(posture)));
  robot::KinematicsData data(*model_);
  f.com_margin = balance::PlaceOnGround(*model_, feet_, q, &data).com_margin();
  return f;
}

}  // namespace odori::evolve

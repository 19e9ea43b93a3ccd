#include "server/app/joint_settings.h"

#include <algorithm>
#include <numbers>

namespace odori::app {

Result<Eigen::VectorXd> ConfigurationFromSettings(const robot::RobotModel& model,
                                                  const std::vector<std::string>& items,
                                                  bool inside_limits) {
  Eigen::VectorXd q = model.ZeroConfiguration();
  if (inside_limits)
    for (int i = 0; i < model.num_positions(); ++i) {
      const robot::Joint& j = model.joints()[model.position_joints()[i]];
      q[i] = std::clamp(0.0, j.lower, j.upper);
    }
  std::vector<std::pair<std::string, double>> values;
  for (const std::string& item : items) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) return Fail("--set " + item, "expected JOINT=DEGREES");
    const std::string name = item.substr(0, eq);
    double v = 0.0;
    try {
      std::size_t used = 0;
      v = std::stod(item.substr(eq + 1), &used);
      if (used != item.size() - eq - 1) throw std::invalid_argument("trailing text");
    } catch (const std::exception&) {
      return Fail("--set " + item, "value is not a number");
    }
    values.emplace_back(name, name.ends_with("Hand") ? v : v * std::numbers::pi / 180.0);
  }
  auto configured = model.ConfigurationFrom(values, q);
  if (!configured.ok()) return Fail("--set", configured.error().ToString());
  return configured;
}

}  // namespace odori::app

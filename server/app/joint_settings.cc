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
  for (const std::string& item : items) {
    const auto eq = item.find('=');
    const std::string name = item.substr(0, eq);
    auto index = eq == std::string::npos ? std::nullopt : model.FindPosition(name);
    if (!index) return Fail("--set " + item, "expected JOINT=DEGREES with a movable joint");
    double v = 0.0;
    try {
      std::size_t used = 0;
      v = std::stod(item.substr(eq + 1), &used);
      if (used != item.size() - eq - 1) throw std::invalid_argument("trailing text");
    } catch (const std::exception&) {
      return Fail("--set " + item, "value is not a number");
    }
    q[*index] = name.ends_with("Hand") ? v : v * std::numbers::pi / 180.0;
  }
  model.ApplyMimic(&q);
  return q;
}

}  // namespace odori::app

#include "server/space/space_config.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "common/file_io.h"
#include "common/json_fields.h"
#include "sim/robot/urdf_loader.h"

namespace odori::space {

Result<RobotContext> LoadRobotContext(const RobotSource& source, const robot::UrdfOptions& urdf) {
  auto loaded = robot::LoadUrdfString(source.urdf, "robot '" + source.name + "'", ".", urdf);
  if (!loaded.ok()) return loaded.error();
  robot::CouplingLimits couplings;
  if (!source.coupling_limits.empty()) {
    auto parsed = robot::CouplingLimits::Parse(source.coupling_limits,
                                               "coupling limits of '" + source.name + "'");
    if (!parsed.ok()) return parsed.error();
    ODORI_TRY(parsed->Validate(loaded->model));
    couplings = std::move(*parsed);
  }
  return RobotContext{std::move(loaded->model), std::move(couplings), std::move(loaded->meshes)};
}

Result<LoadedDefinition> LoadSpaceConfig(const std::filesystem::path& path,
                                         const robot::UrdfOptions& urdf_options) {
  const std::string file = path.string();
  auto text = ReadTextFile(path, "space config");
  if (!text.ok()) return text.error();
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(*text);
  } catch (const nlohmann::json::exception& e) {
    return Fail(file, std::string("not valid JSON: ") + e.what());
  }
  if (!FieldIs(doc, "format", "odori-space-config"))
    return Fail(file + ": format", "expected \"odori-space-config\"");
  if (!FieldIs(doc, "version", std::int64_t{1}))
    return Fail(file + ": version", "only version 1 is supported");

  LoadedDefinition out;
  SpaceDefinition& def = out.definition;
  if (!doc.contains("name") || !doc["name"].is_string())
    return Fail(file + ": name", "must be a string");
  def.name = doc["name"].get<std::string>();

  // The robot, kept as text so the stored space does not depend on these paths later.
  if (!doc.contains("robot") || !doc["robot"].is_object() || !doc["robot"].contains("urdf") ||
      !doc["robot"]["urdf"].is_string())
    return Fail(file + ": robot.urdf", "must name the robot's URDF file");
  const std::filesystem::path base = path.parent_path();
  const auto urdf_path = base / doc["robot"]["urdf"].get<std::string>();
  auto urdf = robot::LoadUrdfFile(urdf_path, urdf_options);
  if (!urdf.ok()) return urdf.error();
  out.warnings = urdf->warnings;
  const robot::RobotModel& model = urdf->model;
  def.robot.name = model.name();
  auto urdf_text = ReadTextFile(urdf_path, "URDF");
  if (!urdf_text.ok()) return urdf_text.error();
  def.robot.urdf = *urdf_text;
  if (doc["robot"].contains("coupling_limits")) {
    if (!doc["robot"]["coupling_limits"].is_string())
      return Fail(file + ": robot.coupling_limits", "must be a file name");
    const auto cpath = base / doc["robot"]["coupling_limits"].get<std::string>();
    auto ctext = ReadTextFile(cpath, "coupling limits");
    if (!ctext.ok()) return ctext.error();
    auto parsed = robot::CouplingLimits::Parse(*ctext, cpath.string());
    if (!parsed.ok()) return parsed.error();
    ODORI_TRY(parsed->Validate(model));
    def.robot.coupling_limits = *ctext;
  }

  std::set<std::string, std::less<>> percent;
  if (doc.contains("percent_joints")) {
    if (!doc["percent_joints"].is_array())
      return Fail(file + ": percent_joints", "must be an array");
    for (const auto& j : doc["percent_joints"]) {
      if (!j.is_string()) return Fail(file + ": percent_joints", "must hold joint names");
      percent.insert(j.get<std::string>());
    }
  }

  if (!doc.contains("limbs") || !doc["limbs"].is_array() || doc["limbs"].empty())
    return Fail(file + ": limbs", "must be a non-empty array");
  for (std::size_t l = 0; l < doc["limbs"].size(); ++l) {
    const auto& item = doc["limbs"][l];
    const std::string where = file + ": limbs[" + std::to_string(l) + "]";
    if (!item.is_object() || !item.contains("name") || !item["name"].is_string())
      return Fail(where + ".name", "must be a string");
    Limb limb;
    limb.name = item["name"].get<std::string>();
    ODORI_ASSIGN_OR_RETURN(title, OptionalString(item, "title", "", where));
    limb.title = title;
    ODORI_ASSIGN_OR_RETURN(constraint, OptionalInteger(item, "constraint", 0, where));
    if (constraint != 0 && constraint != 1)
      return Fail(where + ".constraint", "must be 0 (free) or 1 (constrained)");
    limb.constraint = constraint ? Constraint::kConstrained : Constraint::kFree;
    ODORI_ASSIGN_OR_RETURN(neighborhood, OptionalNumber(item, "neighborhood", 1.0, where));
    limb.neighborhood = neighborhood;
    ODORI_ASSIGN_OR_RETURN(capacity, OptionalInteger(item, "capacity", 1'000'000, where));
    limb.capacity = capacity;
    if (!item.contains("joints") || !item["joints"].is_array())
      return Fail(where + ".joints", "must be an array of joint names");
    for (std::size_t j = 0; j < item["joints"].size(); ++j) {
      const auto& name_json = item["joints"][j];
      const std::string jwhere = where + ".joints[" + std::to_string(j) + "]";
      if (!name_json.is_string()) return Fail(jwhere, "must be a joint name");
      const std::string name = name_json.get<std::string>();
      auto rj = model.FindJoint(name);
      if (!rj || !model.joints()[*rj].movable())
        return Fail(jwhere, "robot '" + model.name() + "' has no movable joint '" + name + "'");
      if (def.FindJoint(name)) return Fail(jwhere, "joint '" + name + "' is in two limbs");
      const robot::Joint& joint = model.joints()[*rj];
      if (!std::isfinite(joint.lower) || !std::isfinite(joint.upper))
        return Fail(jwhere, "joint '" + name + "' has no finite limits to make a domain of");
      JointDomain k;
      k.name = name;
      k.unit = percent.count(name) ? Unit::kPercent : Unit::kDegree;
      // Inward rounding keeps every domain value inside the robot's limits.
      k.lower = std::ceil(FromRobot(k.unit, joint.lower) * 100.0 - 1e-7) / 100.0;
      k.upper = std::floor(FromRobot(k.unit, joint.upper) * 100.0 + 1e-7) / 100.0;
      limb.joints.push_back(static_cast<int>(def.joints.size()));
      def.joints.push_back(k);
    }
    def.limbs.push_back(std::move(limb));
  }

  // Optional narrower domains, in dance-space units.
  if (doc.contains("domains")) {
    if (!doc["domains"].is_object()) return Fail(file + ": domains", "must be an object");
    for (const auto& [name, range] : doc["domains"].items()) {
      const std::string where = file + ": domains." + name;
      auto k = def.FindJoint(name);
      if (!k) return Fail(where, "joint is in no limb");
      if (!range.is_array() || range.size() != 2 || !range[0].is_number() || !range[1].is_number())
        return Fail(where, "must be [lower, upper]");
      JointDomain& d = def.joints[*k];
      const double lo = range[0].get<double>(), hi = range[1].get<double>();
      if (lo < d.lower || hi > d.upper || lo >= hi)
        return Fail(where, "must satisfy " + std::to_string(d.lower) + " <= lower < upper <= " +
                               std::to_string(d.upper) + " (the robot's limits)");
      d.lower = lo;
      d.upper = hi;
    }
  }
  for (const std::string& p : percent)
    if (!def.FindJoint(p)) return Fail(file + ": percent_joints", "'" + p + "' is in no limb");

  if (auto ok = ValidateDefinition(def); !ok.ok())
    return Fail(file + ": " + ok.error().where, ok.error().message);
  return out;
}

}  // namespace odori::space

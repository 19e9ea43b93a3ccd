#include "server/space/space_json.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "common/json_fields.h"

namespace odori::space {

using nlohmann::json;

void WriteSpaceJson(const DanceSpace& space, std::ostream& out) {
  const SpaceDefinition& def = space.definition();
  json doc;
  doc["format"] = "odori-space";
  doc["version"] = 1;
  doc["name"] = def.name;
  doc["robot"] = {{"name", def.robot.name},
                  {"urdf", def.robot.urdf},
                  {"coupling_limits", def.robot.coupling_limits}};
  for (const JointDomain& k : def.joints)
    doc["joints"].push_back(
        {{"name", k.name}, {"lower", k.lower}, {"upper", k.upper}, {"unit", UnitName(k.unit)}});
  for (const Limb& l : def.limbs) {
    json joints = json::array();
    for (int j : l.joints) joints.push_back(def.joints[j].name);
    doc["limbs"].push_back({{"name", l.name},
                            {"title", l.title},
                            {"joints", joints},
                            {"constraint", l.constraint == Constraint::kConstrained ? 1 : 0},
                            {"neighborhood", l.neighborhood},
                            {"capacity", l.capacity}});
  }
  doc["demonstrations"] = json::array();
  for (const DemonstrationRecord& d : space.demonstrations()) {
    json clamped = json::array();
    for (const JointClamp& c : d.adjustments.clamped)
      clamped.push_back({{"joint", c.joint},
                         {"unit", UnitName(c.unit)},
                         {"clamped", c.clamped},
                         {"values", c.values},
                         {"largest_excess", c.largest_excess}});
    doc["demonstrations"].push_back({{"id", d.id},
                                     {"name", d.name},
                                     {"format", d.format},
                                     {"source", d.source},
                                     {"content_hash", d.content_hash},
                                     {"poses", d.pose_names},
                                     {"clamped", clamped},
                                     {"skipped_joints", d.adjustments.skipped_joints},
                                     {"notes", d.adjustments.notes}});
  }
  doc["elements"] = json::array();
  for (std::size_t l = 0; l < def.limbs.size(); ++l) {
    const ElementTable& t = space.elements(static_cast<int>(l));
    for (std::size_t r = 0; r < t.size(); ++r) {
      auto v = t.values(r);
      json e = {{"id", t.id(r)},
                {"limb", def.limbs[l].name},
                {"values", std::vector<double>(v.begin(), v.end())}};
      if (t.origin(r) == Origin::kLearned) {
        e["origin"] = "learned";
        e["demonstration"] = t.source(r);
        e["pose"] = t.pose(r);
      } else {
        e["origin"] = "imagined";
        e["parent"] = t.source(r);
        json changes = json::array();
        for (const JointChange& c : t.changes(r)) changes.push_back({c.joint, c.delta});
        e["changes"] = changes;
      }
      doc["elements"].push_back(std::move(e));
    }
  }
  doc["postures"] = json::array();
  for (const Posture& p : space.postures()) {
    json item = {{"id", p.id}, {"name", p.name}, {"elements", p.elements}};
    item["aesthetic"] = p.aesthetic ? json(*p.aesthetic) : json(nullptr);
    if (p.demonstration) item["demonstration"] = p.demonstration;
    doc["postures"].push_back(std::move(item));
  }
  doc["routines"] = json::array();
  for (const Routine& r : space.routines()) {
    json steps = json::array();
    for (const RoutineStep& s : r.steps)
      steps.push_back({{"posture", s.posture}, {"time", s.time}});
    json item = {{"id", r.id}, {"name", r.name}, {"steps", steps}};
    if (r.demonstration) item["demonstration"] = r.demonstration;
    doc["routines"].push_back(std::move(item));
  }
  out << doc.dump(1) << '\n';
}

namespace {

// Typed field access with messages that name the field.
struct Reader {
  std::string source;

  Result<std::string> String(const json& o, const char* key, const std::string& at) const {
    if (!o.contains(key) || !o[key].is_string())
      return Fail(source + ": " + at + "." + key, "must be a string");
    return o[key].get<std::string>();
  }
  Result<double> Number(const json& o, const char* key, const std::string& at) const {
    if (!o.contains(key) || !o[key].is_number() || !std::isfinite(o[key].get<double>()))
      return Fail(source + ": " + at + "." + key, "must be a finite number");
    return o[key].get<double>();
  }
  Result<std::int64_t> Integer(const json& o, const char* key, const std::string& at) const {
    if (!o.contains(key) || !o[key].is_number_integer())
      return Fail(source + ": " + at + "." + key, "must be an integer");
    return o[key].get<std::int64_t>();
  }
  Result<Unit> UnitOf(const json& o, const std::string& at) const {
    ODORI_ASSIGN_OR_RETURN(name, String(o, "unit", at));
    auto unit = ParseUnit(name);
    if (!unit) return Fail(source + ": " + at + ".unit", "must be \"deg\" or \"percent\"");
    return *unit;
  }
  Result<const json*> Array(const json& o, const char* key, const std::string& at) const {
    if (!o.contains(key) || !o[key].is_array())
      return Fail(source + ": " + at + (at.empty() ? "" : ".") + key, "must be an array");
    return &o[key];
  }
};

}  // namespace

Result<DanceSpace> ReadSpaceJson(std::string_view text, std::string_view source_name) {
  const Reader rd{std::string(source_name)};
  const std::string& src = rd.source;
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    return Fail(src, std::string("not valid JSON: ") + e.what());
  }
  if (!FieldIs(doc, "format", "odori-space"))
    return Fail(src + ": format", "expected \"odori-space\"");
  if (!FieldIs(doc, "version", std::int64_t{1}))
    return Fail(src + ": version", "only version 1 is supported");

  SpaceDefinition def;
  ODORI_ASSIGN_OR_RETURN(name, rd.String(doc, "name", ""));
  def.name = name;
  if (!doc.contains("robot") || !doc["robot"].is_object())
    return Fail(src + ": robot", "must be an object");
  ODORI_ASSIGN_OR_RETURN(robot_name, rd.String(doc["robot"], "name", "robot"));
  ODORI_ASSIGN_OR_RETURN(urdf, rd.String(doc["robot"], "urdf", "robot"));
  ODORI_ASSIGN_OR_RETURN(couplings, rd.String(doc["robot"], "coupling_limits", "robot"));
  def.robot = {robot_name, urdf, couplings};

  ODORI_ASSIGN_OR_RETURN(joints, rd.Array(doc, "joints", ""));
  for (std::size_t i = 0; i < joints->size(); ++i) {
    const std::string at = "joints[" + std::to_string(i) + "]";
    const json& j = (*joints)[i];
    ODORI_ASSIGN_OR_RETURN(jname, rd.String(j, "name", at));
    ODORI_ASSIGN_OR_RETURN(lower, rd.Number(j, "lower", at));
    ODORI_ASSIGN_OR_RETURN(upper, rd.Number(j, "upper", at));
    ODORI_ASSIGN_OR_RETURN(unit, rd.UnitOf(j, at));
    def.joints.push_back({jname, lower, upper, unit});
  }
  ODORI_ASSIGN_OR_RETURN(limbs, rd.Array(doc, "limbs", ""));
  for (std::size_t i = 0; i < limbs->size(); ++i) {
    const std::string at = "limbs[" + std::to_string(i) + "]";
    const json& l = (*limbs)[i];
    Limb limb;
    ODORI_ASSIGN_OR_RETURN(lname, rd.String(l, "name", at));
    limb.name = lname;
    ODORI_ASSIGN_OR_RETURN(title, OptionalString(l, "title", "", src + ": " + at));
    limb.title = title;
    ODORI_ASSIGN_OR_RETURN(constraint, rd.Integer(l, "constraint", at));
    if (constraint != 0 && constraint != 1)
      return Fail(src + ": " + at + ".constraint", "must be 0 or 1");
    limb.constraint = constraint ? Constraint::kConstrained : Constraint::kFree;
    ODORI_ASSIGN_OR_RETURN(d, rd.Number(l, "neighborhood", at));
    limb.neighborhood = d;
    ODORI_ASSIGN_OR_RETURN(capacity, rd.Integer(l, "capacity", at));
    limb.capacity = capacity;
    ODORI_ASSIGN_OR_RETURN(ljoints, rd.Array(l, "joints", at));
    for (std::size_t j = 0; j < ljoints->size(); ++j) {
      const json& jn = (*ljoints)[j];
      auto k = jn.is_string() ? def.FindJoint(jn.get<std::string>()) : std::nullopt;
      if (!k)
        return Fail(src + ": " + at + ".joints[" + std::to_string(j) + "]",
                    "names no joint of the space");
      limb.joints.push_back(*k);
    }
    def.limbs.push_back(std::move(limb));
  }
  if (auto ok = ValidateDefinition(def); !ok.ok())
    return Fail(src + ": " + ok.error().where, ok.error().message);
  DanceSpace space(std::move(def));
  const SpaceDefinition& d = space.definition();

  std::set<std::int64_t> ids;  // every id, all kinds: one sequence
  auto claim = [&](std::int64_t id, const std::string& at) -> Result<void> {
    if (id < 1 || !ids.insert(id).second)
      return Fail(src + ": " + at + ".id", "must be a unique positive id");
    return {};
  };

  ODORI_ASSIGN_OR_RETURN(demos, rd.Array(doc, "demonstrations", ""));
  std::set<std::int64_t> demo_ids;
  for (std::size_t i = 0; i < demos->size(); ++i) {
    const std::string at = "demonstrations[" + std::to_string(i) + "]";
    const json& j = (*demos)[i];
    DemonstrationRecord r;
    ODORI_ASSIGN_OR_RETURN(id, rd.Integer(j, "id", at));
    ODORI_TRY(claim(id, at));
    r.id = id;
    ODORI_ASSIGN_OR_RETURN(dname, rd.String(j, "name", at));
    ODORI_ASSIGN_OR_RETURN(format, rd.String(j, "format", at));
    ODORI_ASSIGN_OR_RETURN(dsource, rd.String(j, "source", at));
    ODORI_ASSIGN_OR_RETURN(hash, rd.String(j, "content_hash", at));
    r.name = dname;
    r.format = format;
    r.source = dsource;
    r.content_hash = hash;
    ODORI_ASSIGN_OR_RETURN(poses, rd.Array(j, "poses", at));
    for (const json& p : *poses) {
      if (!p.is_string()) return Fail(src + ": " + at + ".poses", "must hold pose names");
      r.pose_names.push_back(p.get<std::string>());
    }
    // What reading the demonstration changed or left out; exports older than these have none.
    if (j.contains("clamped")) {
      ODORI_ASSIGN_OR_RETURN(clamped, rd.Array(j, "clamped", at));
      for (std::size_t c = 0; c < clamped->size(); ++c) {
        const std::string cat = at + ".clamped[" + std::to_string(c) + "]";
        const json& item = (*clamped)[c];
        if (!item.is_object()) return Fail(src + ": " + cat, "must be an object");
        JointClamp jc;
        ODORI_ASSIGN_OR_RETURN(joint, rd.String(item, "joint", cat));
        ODORI_ASSIGN_OR_RETURN(unit, rd.UnitOf(item, cat));
        ODORI_ASSIGN_OR_RETURN(count, rd.Integer(item, "clamped", cat));
        ODORI_ASSIGN_OR_RETURN(total, rd.Integer(item, "values", cat));
        ODORI_ASSIGN_OR_RETURN(excess, rd.Number(item, "largest_excess", cat));
        if (count < 1 || total < count || excess < 0)
          return Fail(src + ": " + cat, "needs 1 <= clamped <= values and largest_excess >= 0");
        jc.joint = joint;
        jc.unit = unit;
        jc.clamped = count;
        jc.values = total;
        jc.largest_excess = excess;
        r.adjustments.clamped.push_back(std::move(jc));
      }
    }
    for (const char* key : {"skipped_joints", "notes"}) {
      if (!j.contains(key)) continue;
      ODORI_ASSIGN_OR_RETURN(texts, rd.Array(j, key, at));
      auto& into = std::string(key) == "notes" ? r.adjustments.notes : r.adjustments.skipped_joints;
      for (const json& t : *texts) {
        if (!t.is_string()) return Fail(src + ": " + at + "." + key, "must hold strings");
        into.push_back(t.get<std::string>());
      }
    }
    demo_ids.insert(id);
    space.AddDemonstration(std::move(r));
  }

  ODORI_ASSIGN_OR_RETURN(elements, rd.Array(doc, "elements", ""));
  std::vector<ElementId> last_in_limb(d.limbs.size(), 0);
  for (std::size_t i = 0; i < elements->size(); ++i) {
    const std::string at = "elements[" + std::to_string(i) + "]";
    const json& j = (*elements)[i];
    DanceElement e;
    ODORI_ASSIGN_OR_RETURN(id, rd.Integer(j, "id", at));
    ODORI_TRY(claim(id, at));
    e.id = id;
    ODORI_ASSIGN_OR_RETURN(limb_name, rd.String(j, "limb", at));
    auto limb = d.FindLimb(limb_name);
    if (!limb) return Fail(src + ": " + at + ".limb", "names no limb of the space");
    if (id <= last_in_limb[*limb])
      return Fail(src + ": " + at + ".id", "ids must increase within a limb");
    last_in_limb[*limb] = id;
    const Limb& l = d.limbs[*limb];
    ODORI_ASSIGN_OR_RETURN(values, rd.Array(j, "values", at));
    if (values->size() != l.joints.size())
      return Fail(src + ": " + at + ".values", std::to_string(values->size()) + " values for " +
                                                   std::to_string(l.joints.size()) + " joints");
    for (std::size_t v = 0; v < values->size(); ++v) {
      const json& x = (*values)[v];
      const JointDomain& k = d.joints[l.joints[v]];
      if (!x.is_number() || !k.Contains(x.get<double>(), 1e-9))
        return Fail(src + ": " + at + ".values[" + std::to_string(v) + "] (" + k.name + ")",
                    "must be a number inside the domain");
      e.values.push_back(x.get<double>());
    }
    ODORI_ASSIGN_OR_RETURN(origin, rd.String(j, "origin", at));
    if (origin == "learned") {
      e.origin = Origin::kLearned;
      ODORI_ASSIGN_OR_RETURN(demo, rd.Integer(j, "demonstration", at));
      if (!demo_ids.count(demo))
        return Fail(src + ": " + at + ".demonstration", "names no demonstration");
      e.demonstration = demo;
      ODORI_ASSIGN_OR_RETURN(pose, OptionalInteger(j, "pose", -1, src + ": " + at));
      if (pose < -1 || pose > INT32_MAX) return Fail(src + ": " + at + ".pose", "is out of range");
      e.pose = static_cast<std::int32_t>(pose);
    } else if (origin == "imagined") {
      e.origin = Origin::kImagined;
      ODORI_ASSIGN_OR_RETURN(parent, rd.Integer(j, "parent", at));
      if (space.elements(*limb).FindRow(parent) < 0)
        return Fail(src + ": " + at + ".parent", "names no earlier element of the same limb");
      e.parent = parent;
      ODORI_ASSIGN_OR_RETURN(changes, rd.Array(j, "changes", at));
      for (const json& c : *changes) {
        if (!c.is_array() || c.size() != 2 || !c[0].is_number_integer() || !c[1].is_number() ||
            c[0].get<int>() < 0 || c[0].get<int>() >= static_cast<int>(l.joints.size()))
          return Fail(src + ": " + at + ".changes", "must hold [joint position, delta] pairs");
        e.changes.push_back({c[0].get<std::int32_t>(), c[1].get<double>()});
      }
    } else {
      return Fail(src + ": " + at + ".origin", "must be \"learned\" or \"imagined\"");
    }
    space.mutable_elements(*limb).Append(e);
    space.ReserveIdsThrough(id);
  }

  ODORI_ASSIGN_OR_RETURN(postures, rd.Array(doc, "postures", ""));
  PostureId last_posture = 0;
  for (std::size_t i = 0; i < postures->size(); ++i) {
    const std::string at = "postures[" + std::to_string(i) + "]";
    const json& j = (*postures)[i];
    Posture p;
    ODORI_ASSIGN_OR_RETURN(id, rd.Integer(j, "id", at));
    ODORI_TRY(claim(id, at));
    if (id <= last_posture) return Fail(src + ": " + at + ".id", "posture ids must increase");
    last_posture = p.id = id;
    ODORI_ASSIGN_OR_RETURN(pname, OptionalString(j, "name", "", src + ": " + at));
    p.name = pname;
    ODORI_ASSIGN_OR_RETURN(members, rd.Array(j, "elements", at));
    if (members->size() != d.limbs.size())
      return Fail(src + ": " + at + ".elements", "needs one element per limb");
    for (std::size_t l = 0; l < members->size(); ++l) {
      const json& m = (*members)[l];
      if (!m.is_number_integer() ||
          space.elements(static_cast<int>(l)).FindRow(m.get<std::int64_t>()) < 0)
        return Fail(src + ": " + at + ".elements[" + std::to_string(l) + "]",
                    "names no element of limb " + d.limbs[l].name);
      p.elements.push_back(m.get<std::int64_t>());
    }
    if (j.contains("aesthetic") && !j["aesthetic"].is_null()) {
      ODORI_ASSIGN_OR_RETURN(b, rd.Number(j, "aesthetic", at));
      p.aesthetic = b;
    }
    ODORI_ASSIGN_OR_RETURN(pdemo, OptionalInteger(j, "demonstration", 0, src + ": " + at));
    p.demonstration = pdemo;
    if (p.demonstration && !demo_ids.count(p.demonstration))
      return Fail(src + ": " + at + ".demonstration", "names no demonstration");
    space.AddPosture(std::move(p));
  }

  ODORI_ASSIGN_OR_RETURN(routines, rd.Array(doc, "routines", ""));
  std::set<std::string> routine_names;
  for (std::size_t i = 0; i < routines->size(); ++i) {
    const std::string at = "routines[" + std::to_string(i) + "]";
    const json& j = (*routines)[i];
    Routine r;
    ODORI_ASSIGN_OR_RETURN(id, rd.Integer(j, "id", at));
    ODORI_TRY(claim(id, at));
    r.id = id;
    ODORI_ASSIGN_OR_RETURN(rname, rd.String(j, "name", at));
    if (!routine_names.insert(rname).second)
      return Fail(src + ": " + at + ".name", "routine names must be unique");
    r.name = rname;
    ODORI_ASSIGN_OR_RETURN(steps, rd.Array(j, "steps", at));
    for (std::size_t s = 0; s < steps->size(); ++s) {
      const std::string sat = at + ".steps[" + std::to_string(s) + "]";
      ODORI_ASSIGN_OR_RETURN(posture, rd.Integer((*steps)[s], "posture", sat));
      ODORI_ASSIGN_OR_RETURN(time, rd.Number((*steps)[s], "time", sat));
      if (!space.FindPosture(posture))
        return Fail(src + ": " + sat + ".posture", "names no posture");
      if (time < 0 || (!r.steps.empty() && time <= r.steps.back().time))
        return Fail(src + ": " + sat + ".time", "times must be >= 0 and increase strictly");
      r.steps.push_back({posture, time});
    }
    ODORI_ASSIGN_OR_RETURN(rdemo, OptionalInteger(j, "demonstration", 0, src + ": " + at));
    r.demonstration = rdemo;
    space.AddRoutine(std::move(r));
  }
  return space;
}

}  // namespace odori::space

// The only file that sees urdfdom (and its console_bridge logger): everything leaves as odori
// types. Meshes are found here and read through the mesh library.
#include "sim/robot/urdf_loader.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>

#include "common/file_io.h"
#include "sim/robot/link_appearance.h"
#include "sim/robot/mesh_paths.h"

namespace odori::robot {
namespace {

// urdfdom reports parse problems through console_bridge's process-wide logger; capture them for
// the duration of one parse so they become part of our Error instead of stray stderr lines.
class CapturedLog : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) lines_.push_back(text);
  }
  [[nodiscard]] std::string Joined() const {
    std::string out;
    for (const std::string& l : lines_) out += (out.empty() ? "" : "; ") + l;
    return out;
  }

 private:
  std::vector<std::string> lines_;
};

std::mutex& ParseMutex() {
  static std::mutex mutex;
  return mutex;
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X_AB = Eigen::Isometry3d::Identity();
  double x, y, z, w;
  pose.rotation.getQuaternion(x, y, z, w);
  X_AB.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  X_AB.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X_AB;
}

// What became of one mesh filename of the URDF (each is looked up once a load).
struct MeshLookup {
  std::shared_ptr<const TriangleMesh> mesh;  // null: not found or unreadable
  std::string path;                          // where it was found
  std::string error;                         // why a file found could not be read
};

// Primitives become shapes; returns false when the geometry is missing or of no known kind.
bool ConvertPrimitive(const urdf::Geometry& geometry, Shape* out) {
  switch (geometry.type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(geometry);
      out->kind = Shape::Kind::kBox;
      out->size = {b.dim.x, b.dim.y, b.dim.z};
      return true;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(geometry);
      out->kind = Shape::Kind::kCylinder;
      out->size = {c.radius, c.length, 0.0};
      return true;
    }
    case urdf::Geometry::SPHERE: {
      const auto& sp = static_cast<const urdf::Sphere&>(geometry);
      out->kind = Shape::Kind::kSphere;
      out->size = {sp.radius, 0.0, 0.0};
      return true;
    }
    default:
      return false;
  }
}

struct Builder {
  std::string source;
  std::filesystem::path base_dir;
  std::vector<std::filesystem::path> package_roots;
  std::vector<std::filesystem::path> mesh_folders;  // --mesh-path: relative meshes too
  MeshLibrary* library = nullptr;
  std::vector<Link> links;
  std::vector<LinkColour> colours;
  std::vector<Joint> joints;
  std::vector<std::string> warnings;
  std::map<std::string, std::string, std::less<>> mimic_master_names;  // joint -> master name
  std::map<std::string, MeshLookup, std::less<>> meshes;               // by URDF filename

  const MeshLookup& FindMesh(const std::string& filename) {
    auto [it, fresh] = meshes.try_emplace(filename);
    if (!fresh) return it->second;
    MeshLookup& found = it->second;
    for (const std::filesystem::path& candidate :
         MeshCandidates(filename, base_dir, package_roots, mesh_folders)) {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(candidate, ec)) continue;
      found.path = candidate.string();
      auto mesh = library->Get(candidate);
      if (mesh.ok()) {
        found.mesh = std::move(*mesh);
      } else {
        found.error = mesh.error().ToString();
      }
      break;
    }
    return found;
  }

  // One <visual> or <collision> of a link: its shape, or false (counting a mesh that is
  // missing). Error for a mesh scale that is zero or not a number.
  template <class UrdfShape>
  Result<bool> Convert(const UrdfShape& in, const std::string& link, Shape* out,
                       int* missing_meshes) {
    if (!in.geometry) return false;
    out->X_LS = ToIsometry(in.origin);
    if (in.geometry->type != urdf::Geometry::MESH) return ConvertPrimitive(*in.geometry, out);
    const auto& m = static_cast<const urdf::Mesh&>(*in.geometry);
    const Eigen::Vector3d scale(m.scale.x, m.scale.y, m.scale.z);
    if (!scale.allFinite() || scale.cwiseAbs().minCoeff() == 0.0)
      return Fail(source, "link '" + link + "': mesh '" + m.filename +
                              "' has a scale that is zero or not a number");
    const MeshLookup& found = FindMesh(m.filename);
    if (!found.mesh) {
      ++*missing_meshes;
      return false;
    }
    out->kind = Shape::Kind::kMesh;
    out->mesh_path = found.path;
    out->mesh = found.mesh;
    out->size = scale;
    return true;
  }

  Result<void> AddLink(const urdf::Link& in, int parent_joint) {
    Link link;
    link.name = in.name;
    link.parent_joint = parent_joint;
    if (in.inertial) {
      const urdf::Inertial& inert = *in.inertial;
      if (!(inert.mass >= 0.0) || !std::isfinite(inert.mass))
        return Fail(source, "link '" + in.name + "': mass must be a finite value >= 0");
      Eigen::Isometry3d X_LI = ToIsometry(inert.origin);
      Eigen::Matrix3d I_I;
      I_I << inert.ixx, inert.ixy, inert.ixz, inert.ixy, inert.iyy, inert.iyz, inert.ixz, inert.iyz,
          inert.izz;
      if (!I_I.allFinite()) return Fail(source, "link '" + in.name + "': inertia is not finite");
      link.inertial.mass = inert.mass;
      link.inertial.p_LCom = X_LI.translation();
      // The URDF tensor is given in the inertial frame; re-express it in the link frame.
      link.inertial.I_Com = X_LI.linear() * I_I * X_LI.linear().transpose();
    }
    LinkColour colour;
    bool coloured = false;
    for (const auto& v : in.visual_array) {
      if (!v) continue;
      Shape shape;
      // A material that gives only a texture gives no colour odori draws.
      if (v->material && (v->material->texture_filename.empty() || v->material->color.r != 0.0f ||
                          v->material->color.g != 0.0f || v->material->color.b != 0.0f)) {
        shape.material = v->material_name;
        shape.rgba = {v->material->color.r, v->material->color.g, v->material->color.b,
                      v->material->color.a};
      }
      if (!coloured) colour = {shape.material, shape.rgba};
      coloured = true;
      ODORI_ASSIGN_OR_RETURN(drawn, Convert(*v, in.name, &shape, &link.missing_visual_meshes));
      if (drawn) link.visuals.push_back(std::move(shape));
    }
    for (const auto& c : in.collision_array) {
      if (!c) continue;
      Shape shape;
      ODORI_ASSIGN_OR_RETURN(kept, Convert(*c, in.name, &shape, &link.missing_collision_meshes));
      if (kept) link.collisions.push_back(std::move(shape));
    }
    links.push_back(std::move(link));
    colours.push_back(std::move(colour));
    return {};
  }

  // The one line about missing meshes, and the counts behind it.
  MeshReport Report(const AppearanceCounts& stand_ins) const {
    MeshReport report;
    report.files = static_cast<int>(meshes.size());
    report.links_from_collisions = stand_ins.from_collisions;
    report.links_as_skeleton = stand_ins.skeleton;
    std::string first_missing, unreadable;
    for (const auto& [filename, found] : meshes) {
      if (found.mesh) {
        report.triangles += found.mesh->triangle_count();
      } else if (found.path.empty()) {
        if (report.not_found++ == 0) first_missing = filename;
        if (auto package = PackageOf(filename)) report.missing_packages.insert(*package);
      } else if (report.unreadable++ < 3) {
        unreadable += (unreadable.empty() ? "" : "; ") + found.error;
      }
    }
    if (report.not_found == 0 && report.unreadable == 0) return report;
    std::vector<std::string> parts;
    if (report.not_found > 0) {
      std::string searched;
      for (const std::filesystem::path& root : package_roots)
        searched += (searched.empty() ? "" : ", ") + root.string();
      searched += (searched.empty() ? "" : ", ") + std::string("the URDF's folder ") +
                  (base_dir.empty() ? std::string(".") : base_dir.string());
      parts.push_back(std::to_string(report.not_found) + " of " + std::to_string(report.files) +
                      " mesh files not found (" + first_missing +
                      (report.not_found > 1 ? ", ..." : "") + "; searched: " + searched + ")");
    }
    if (report.unreadable > 0)
      parts.push_back(std::to_string(report.unreadable) + " of " + std::to_string(report.files) +
                      " mesh files could not be read (" + unreadable +
                      (report.unreadable > 3 ? "; ..." : "") + ")");
    parts.push_back("drawing collision shapes for " + std::to_string(stand_ins.from_collisions) +
                    " links and a skeleton for " + std::to_string(stand_ins.skeleton));
    int without_collisions = 0;
    for (const Link& link : links) without_collisions += link.missing_collision_meshes > 0 ? 1 : 0;
    if (without_collisions > 0)
      parts.push_back("physics leaves out the collision meshes of " +
                      std::to_string(without_collisions) + " links");
    for (const std::string& part : parts)
      report.summary += (report.summary.empty() ? "" : "; ") + part;
    return report;
  }

  Result<void> AddJoint(const urdf::Joint& in, int parent_link) {
    Joint joint;
    joint.name = in.name;
    joint.parent_link = parent_link;
    joint.child_link = static_cast<int>(links.size());
    joint.X_PJ = ToIsometry(in.parent_to_joint_origin_transform);
    const std::string where = source + ": joint '" + in.name + "'";
    switch (in.type) {
      case urdf::Joint::FIXED:
        joint.type = JointType::kFixed;
        break;
      case urdf::Joint::REVOLUTE:
        joint.type = JointType::kRevolute;
        break;
      case urdf::Joint::CONTINUOUS:
        joint.type = JointType::kContinuous;
        break;
      case urdf::Joint::PRISMATIC:
        joint.type = JointType::kPrismatic;
        break;
      default:
        return Fail(where, "unsupported joint type (only fixed, revolute, continuous, prismatic)");
    }
    if (joint.movable()) {
      Eigen::Vector3d axis(in.axis.x, in.axis.y, in.axis.z);
      if (!(axis.norm() > 1e-9)) return Fail(where, "axis must be a non-zero vector");
      joint.axis = axis.normalized();
      if (joint.type == JointType::kContinuous) {
        joint.lower = -std::numeric_limits<double>::infinity();
        joint.upper = std::numeric_limits<double>::infinity();
      }
      if (in.limits) {
        if (joint.type != JointType::kContinuous) {
          joint.lower = in.limits->lower;
          joint.upper = in.limits->upper;
          if (!(joint.lower <= joint.upper))
            return Fail(where, "limit lower " + std::to_string(joint.lower) + " > upper " +
                                   std::to_string(joint.upper));
        }
        joint.velocity = in.limits->velocity;
        joint.effort = in.limits->effort;
      }
      if (in.mimic) {
        joint.mimic = Mimic{-1, in.mimic->multiplier, in.mimic->offset};
        mimic_master_names[in.name] = in.mimic->joint_name;
      }
    }
    joints.push_back(std::move(joint));
    return {};
  }

  // Depth-first from the root, children in joint-name order, so the layout never depends on the
  // order of urdfdom's internal maps.
  Result<void> Walk(const urdf::Link& link, int parent_joint) {
    ODORI_TRY(AddLink(link, parent_joint));
    const int self = static_cast<int>(links.size()) - 1;
    std::vector<const urdf::Joint*> children;
    for (const auto& j : link.child_joints)
      if (j) children.push_back(j.get());
    std::sort(children.begin(), children.end(),
              [](const urdf::Joint* a, const urdf::Joint* b) { return a->name < b->name; });
    for (const urdf::Joint* j : children) {
      urdf::LinkConstSharedPtr child;
      for (const auto& l : link.child_links)
        if (l && l->name == j->child_link_name) child = l;
      if (!child) return Fail(source, "joint '" + j->name + "' has no child link");
      const int joint_index = static_cast<int>(joints.size());
      ODORI_TRY(AddJoint(*j, self));
      links[self].child_joints.push_back(joint_index);
      ODORI_TRY(Walk(*child, joint_index));
    }
    return {};
  }

  Result<void> ResolveMimics() {
    for (Joint& j : joints) {
      if (!j.mimic) continue;
      const std::string& master = mimic_master_names.at(j.name);
      for (std::size_t m = 0; m < joints.size(); ++m)
        if (joints[m].name == master) j.mimic->master = static_cast<int>(m);
      if (j.mimic->master < 0)
        return Fail(source + ": joint '" + j.name + "'", "mimics unknown joint '" + master + "'");
      if (!joints[j.mimic->master].movable() || joints[j.mimic->master].mimic)
        return Fail(source + ": joint '" + j.name + "'",
                    "mimic master '" + master + "' must be a movable joint that mimics nothing");
    }
    return {};
  }
};

}  // namespace

Result<LoadedRobot> LoadUrdfString(std::string_view xml, std::string_view source_name,
                                   const std::filesystem::path& base_dir,
                                   const UrdfOptions& options) {
  const std::string source(source_name);
  urdf::ModelInterfaceSharedPtr parsed;
  std::string log;
  {
    std::lock_guard<std::mutex> lock(ParseMutex());
    CapturedLog capture;
    console_bridge::useOutputHandler(&capture);
    try {
      parsed = urdf::parseURDF(std::string(xml));
    } catch (const std::exception& e) {
      parsed.reset();
      log = e.what();
    }
    console_bridge::restorePreviousOutputHandler();
    if (log.empty()) log = capture.Joined();
  }
  if (!parsed) return Fail(source, "malformed URDF: " + (log.empty() ? "parse failed" : log));
  if (!parsed->getRoot()) return Fail(source, "URDF has no root link");

  Builder b;
  b.source = source;
  b.base_dir = base_dir;
  b.package_roots = options.mesh_paths;
  b.mesh_folders = options.mesh_paths;
  if (options.ros_package_path)
    for (std::filesystem::path& root : RosPackagePath()) b.package_roots.push_back(std::move(root));
  b.library = options.meshes ? options.meshes : &SharedMeshLibrary();
  ODORI_TRY(b.Walk(*parsed->getRoot(), -1));
  ODORI_TRY(b.ResolveMimics());
  for (const Link& link : b.links)
    if (link.inertial.mass == 0.0 && !link.visuals.empty())
      b.warnings.push_back("link '" + link.name + "' has shapes but no mass");
  const AppearanceCounts stand_ins = ChooseAppearance(b.joints, b.colours, &b.links);
  MeshReport report = b.Report(stand_ins);
  if (!report.summary.empty()) b.warnings.push_back(report.summary);
  return LoadedRobot{RobotModel(parsed->getName(), std::move(b.links), std::move(b.joints)),
                     std::move(b.warnings), std::move(report)};
}

Result<LoadedRobot> LoadUrdfFile(const std::filesystem::path& path, const UrdfOptions& options) {
  auto text = ReadTextFile(path, "URDF file");
  if (!text.ok()) return text.error();
  return LoadUrdfString(*text, path.string(), path.parent_path(), options);
}

}  // namespace odori::robot

// `odori render ...`: pictures of postures and elements, off-screen.
#include <cstdio>
#include <memory>
#include <sstream>

#include "common/file_io.h"
#include "renders/image_io.h"
#include "renders/posture_render.h"
#include "server/app/commands.h"
#include "server/app/joint_settings.h"
#include "server/app/space_access.h"
#include "server/space/robot_pose.h"
#include "sim/robot/urdf_loader.h"

namespace odori::app {
namespace {

// Picture options every render command shares.
struct PictureArgs {
  std::string out;
  std::string size = "640x480";
  std::string view = "front";
  std::string camera;  // "px,py,pz,tx,ty,tz[,fov]"
  std::string format;
  std::string caption;
  bool no_caption = false;
  bool sheet = false;
  std::string aa = "msaa";
};

void AddPictureOptions(CLI::App* cmd, PictureArgs* a) {
  cmd->add_option("--out,-o", a->out, "image file (.png, .jpg, .webp)")->required();
  cmd->add_option("--size", a->size, "WIDTHxHEIGHT, from 256x256 to 1920x1080")
      ->capture_default_str();
  cmd->add_option("--view", a->view, "front, side, three-quarter or top")
      ->check(CLI::IsMember({"front", "side", "three-quarter", "top"}))
      ->capture_default_str();
  cmd->add_option("--camera", a->camera, "any camera: px,py,pz,tx,ty,tz[,fov_deg] in metres, z up");
  cmd->add_option("--format", a->format, "png, jpeg or webp (default: from --out)");
  cmd->add_option("--caption", a->caption, "text under the picture (default: what it shows)");
  cmd->add_flag("--no-caption", a->no_caption, "no caption");
  cmd->add_flag("--sheet", a->sheet, "front, side and three-quarter views side by side");
  cmd->add_option("--aa", a->aa, "antialiasing of the robot's edges: msaa (4x) or none")
      ->check(CLI::IsMember({"msaa", "none"}))
      ->capture_default_str();
}

Result<renders::PostureView> ToView(const PictureArgs& a, const std::string& default_caption) {
  renders::PostureView v;
  int w = 0, h = 0;
  char x = 0;
  std::istringstream size(a.size);
  if (!(size >> w >> x >> h) || x != 'x' || !size.eof())
    return Fail("--size " + a.size, "expected WIDTHxHEIGHT, e.g. 640x480");
  if (w < 256 || h < 256 || w > 1920 || h > 1080)
    return Fail("--size " + a.size, "must be from 256x256 to 1920x1080");
  v.settings.width = w;
  v.settings.height = h;
  v.settings.antialiasing =
      a.aa == "none" ? renders::Antialiasing::kNone : renders::Antialiasing::kMsaa4;
  v.view = *renders::ParseView(a.view);
  if (!a.camera.empty()) {
    std::vector<double> n;
    std::istringstream in(a.camera);
    std::string item;
    while (std::getline(in, item, ',')) {
      try {
        n.push_back(std::stod(item));
      } catch (const std::exception&) {
        return Fail("--camera", "'" + item + "' is not a number");
      }
    }
    if (n.size() != 6 && n.size() != 7)
      return Fail("--camera", "expected px,py,pz,tx,ty,tz[,fov_deg]");
    renders::Camera c;
    c.position = {n[0], n[1], n[2]};
    c.target = {n[3], n[4], n[5]};
    if (n.size() == 7) c.fov_y_deg = n[6];
    if ((c.position - c.target).norm() < 1e-6 || !(c.fov_y_deg > 1 && c.fov_y_deg < 170))
      return Fail("--camera",
                  "needs a position away from the target and a field of view in (1, 170) degrees");
    v.camera = c;
  }
  v.sheet = a.sheet;
  v.caption = a.no_caption ? "" : (a.caption.empty() ? default_caption : a.caption);
  return v;
}

// Renders and writes the picture; the file appears whole or not at all.
int Picture(const robot::RobotModel& model, const Eigen::VectorXd& q, const PictureArgs& a,
            renders::PostureView view) {
  auto format =
      a.format.empty() ? renders::FormatFromPath(a.out) : renders::ParseImageFormat(a.format);
  if (!format)
    return ReportError(Fail(a.format.empty() ? "--out " + a.out : "--format " + a.format,
                            "unknown image format (use png, jpeg or webp)"));
  auto renderer = renders::Renderer::Create();
  if (!renderer.ok()) return ReportError(renderer.error());
  auto image = renders::RenderPosture(**renderer, model, q, view);
  if (!image.ok()) return ReportError(image.error());
  auto bytes = renders::EncodeImage(*image, *format);
  if (!bytes.ok()) return ReportError(bytes.error());
  const std::string_view data(reinterpret_cast<const char*>(bytes->data()), bytes->size());
  if (auto w = WriteFileAtomically(a.out, data); !w.ok()) return ReportError(w.error());
  std::printf("wrote %s (%dx%d)\n", a.out.c_str(), image->width, image->height);
  return 0;
}

struct PoseArgs {
  std::string urdf;
  std::vector<std::string> set;
  PictureArgs picture;
};

int RunPose(const PoseArgs& a) {
  auto loaded = robot::LoadUrdfFile(a.urdf);
  if (!loaded.ok()) return ReportError(loaded.error());
  for (const std::string& w : loaded->warnings)
    std::fprintf(stderr, "odori: warning: %s\n", w.c_str());
  const robot::RobotModel& model = loaded->model;
  auto q = ConfigurationFromSettings(model, a.set, /*inside_limits=*/true);
  if (!q.ok()) return ReportError(q.error());
  auto view = ToView(a.picture, model.name());
  if (!view.ok()) return ReportError(view.error());
  return Picture(model, *q, a.picture, *view);
}

struct StoredArgs {
  SpaceTarget target;
  std::int64_t id = 0;
  std::int64_t base = 0;
  PictureArgs picture;
};

int RunPosture(const StoredArgs& a) {
  auto o = OpenSpace(a.target);
  if (!o.ok()) return ReportError(o.error());
  const space::Posture* p = o->space->FindPosture(a.id);
  if (!p)
    return ReportError(
        Fail("posture " + std::to_string(a.id), "not in space '" + o->space->name() + "'"));
  auto q = space::ToConfiguration(*o->space, o->robot->model, o->space->PostureRobotValues(*p));
  if (!q.ok()) return ReportError(q.error());
  std::string caption = "posture " + std::to_string(p->id) + "  " + p->name;
  if (p->aesthetic) caption += "  B = " + std::to_string(*p->aesthetic);
  auto view = ToView(a.picture, caption);
  if (!view.ok()) return ReportError(view.error());
  return Picture(o->robot->model, *q, a.picture, *view);
}

int RunElement(const StoredArgs& a) {
  auto o = OpenSpace(a.target);
  if (!o.ok()) return ReportError(o.error());
  const space::DanceSpace& s = *o->space;
  auto ref = s.FindElement(a.id);
  if (!ref)
    return ReportError(Fail("element " + std::to_string(a.id), "not in space '" + s.name() + "'"));
  // The other limbs come from a base posture: the one asked for, or the first learned.
  const space::Posture* base =
      a.base ? s.FindPosture(a.base) : (s.postures().empty() ? nullptr : &s.postures()[0]);
  if (!base) return ReportError(Fail("--base", "no posture to show the element in"));
  auto q = space::ToConfiguration(s, o->robot->model, space::ElementInPosture(s, *ref, *base));
  if (!q.ok()) return ReportError(q.error());

  // Caption and highlight: what imagination changed.
  const space::DanceElement e = s.elements(ref->limb).Get(ref->row);
  const space::Limb& limb = s.limbs()[ref->limb];
  std::string caption =
      "element " + std::to_string(e.id) + " (" + limb.name + " " + limb.title + ")";
  auto view = ToView(a.picture, "");
  if (!view.ok()) return ReportError(view.error());
  if (e.origin == space::Origin::kImagined) {
    caption += " from " + std::to_string(e.parent) + ":";
    for (const space::JointChange& c : e.changes) {
      const space::JointDomain& k = s.joints()[limb.joints[c.joint]];
      char buf[64];
      std::snprintf(buf, sizeof buf, " %s %+.1f %s", k.name.c_str(), c.delta,
                    k.unit == space::Unit::kDegree ? "deg" : "%");
      caption += buf;
      view->scene.highlight_joints.insert(k.name);
    }
  } else {
    caption += " learned";
  }
  if (!a.picture.no_caption)
    view->caption = a.picture.caption.empty() ? caption : a.picture.caption;
  return Picture(o->robot->model, *q, a.picture, *view);
}

}  // namespace

void AddRenderCommands(CLI::App& app, Action* action) {
  CLI::App* render = app.add_subcommand("render", "pictures of postures and elements, off-screen");
  render->require_subcommand(1);
  {
    auto args = std::make_shared<StoredArgs>();
    auto* cmd = render->add_subcommand("posture", "a stored posture");
    AddTargetOptions(cmd, &args->target);
    cmd->add_option("id", args->id, "posture id")->required();
    AddPictureOptions(cmd, &args->picture);
    cmd->callback([=] { *action = [=] { return RunPosture(*args); }; });
  }
  {
    auto args = std::make_shared<StoredArgs>();
    auto* cmd = render->add_subcommand(
        "element", "a stored element, shown in a posture, its changes highlighted");
    AddTargetOptions(cmd, &args->target);
    cmd->add_option("id", args->id, "element id")->required();
    cmd->add_option("--base", args->base, "posture whose other limbs to show (default: the first)");
    AddPictureOptions(cmd, &args->picture);
    cmd->callback([=] { *action = [=] { return RunElement(*args); }; });
  }
  {
    auto args = std::make_shared<PoseArgs>();
    auto* cmd = render->add_subcommand("pose", "any URDF at a pose");
    cmd->add_option("urdf", args->urdf, "URDF file")->required();
    cmd->add_option("--set", args->set, "JOINT=DEGREES (hands: JOINT=FRACTION), repeatable");
    AddPictureOptions(cmd, &args->picture);
    cmd->callback([=] { *action = [=] { return RunPose(*args); }; });
  }
}

}  // namespace odori::app

// `odori render ...`: pictures of postures and elements, off-screen.
#include <cstdio>
#include <memory>
#include <set>
#include <sstream>
#include <thread>

#include "common/file_io.h"
#include "renders/image_io.h"
#include "renders/posture_render.h"
#include "renders/render_service.h"
#include "renders/routine_render.h"
#include "renders/video_writer.h"
#include "server/app/commands.h"
#include "server/app/joint_settings.h"
#include "server/app/music_timing.h"
#include "server/app/picture_options.h"
#include "server/app/robot_files.h"
#include "server/app/space_access.h"
#include "server/space/robot_pose.h"
#include "sim/balance/support.h"
#include "sim/playback/routine_plan.h"
#include "sim/robot/urdf_loader.h"

namespace odori::app {
namespace {

// Renders and writes one posture's picture.
int Picture(const robot::RobotModel& model, const Eigen::VectorXd& q, const PictureArgs& a,
            renders::PostureView view) {
  auto format = ImageFormatOf(a);
  if (!format.ok()) return ReportError(format.error());
  auto renderer = renders::Renderer::Create();
  if (!renderer.ok()) return ReportError(renderer.error());
  auto image = renders::RenderPosture(**renderer, model, q, view);
  if (!image.ok()) return ReportError(image.error());
  if (auto w = WriteImage(*image, *format, a.out); !w.ok()) return ReportError(w.error());
  std::printf("wrote %s (%dx%d)\n", a.out.c_str(), image->width, image->height);
  return 0;
}

struct PoseArgs {
  std::string urdf;
  std::vector<std::string> mesh_paths;
  std::vector<std::string> set;
  PictureArgs picture;
};

int RunPose(const PoseArgs& a) {
  auto loaded = LoadRobotFile(a.urdf, a.mesh_paths);
  if (!loaded.ok()) return ReportError(loaded.error());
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

// What a picture of one element shows: the element's limb in a base posture, its changes
// highlighted and named in the caption.
struct ElementShot {
  Eigen::VectorXd q;
  std::string caption;
  std::set<std::string, std::less<>> highlight;
};

Result<ElementShot> ShootElement(const OpenedSpace& o, space::ElementId id,
                                 space::PostureId base_id) {
  const space::DanceSpace& s = *o.space;
  auto ref = s.FindElement(id);
  if (!ref) return Fail("element " + std::to_string(id), "not in space '" + s.name() + "'");
  // The other limbs come from a base posture: the one asked for, or the first learned.
  const space::Posture* base =
      base_id ? s.FindPosture(base_id) : (s.postures().empty() ? nullptr : &s.postures()[0]);
  if (!base) return Fail("--base", "no posture to show the element in");
  auto q = space::ToConfiguration(s, o.robot->model, space::ElementInPosture(s, *ref, *base));
  if (!q.ok()) return q.error();
  ElementShot shot;
  shot.q = std::move(*q);
  const space::DanceElement e = s.elements(ref->limb).Get(ref->row);
  const space::Limb& limb = s.limbs()[ref->limb];
  shot.caption = "element " + std::to_string(e.id) + " (" + limb.name + ")";
  if (e.origin == space::Origin::kImagined) {
    shot.caption += " from " + std::to_string(e.parent) + ":";
    for (const space::JointChange& c : e.changes) {
      const space::JointDomain& k = s.joints()[limb.joints[c.joint]];
      char buf[64];
      std::snprintf(buf, sizeof buf, " %s %+.0f%s", k.name.c_str(), c.delta,
                    k.unit == space::Unit::kDegree ? "deg" : "%");
      shot.caption += buf;
      shot.highlight.insert(k.name);
    }
  } else {
    shot.caption += " learned";
  }
  return shot;
}

int RunElement(const StoredArgs& a) {
  auto o = OpenSpace(a.target);
  if (!o.ok()) return ReportError(o.error());
  auto shot = ShootElement(*o, a.id, a.base);
  if (!shot.ok()) return ReportError(shot.error());
  auto view = ToView(a.picture, shot->caption);
  if (!view.ok()) return ReportError(view.error());
  view->scene.highlight_joints = shot->highlight;
  return Picture(o->robot->model, shot->q, a.picture, *view);
}

struct RoutineArgs {
  SpaceTarget target;
  std::string routine;
  MusicTimingArgs timing;
  double fps = 25.0;
  int workers = 0;
  PictureArgs picture;
};

int RunRoutine(const RoutineArgs& a) {
  auto o = OpenSpace(a.target);
  if (!o.ok()) return ReportError(o.error());
  const space::Routine* r = o->space->FindRoutine(a.routine);
  if (!r) return ReportError(Fail("routine", "the space has no routine '" + a.routine + "'"));
  auto music = ReadMusicTiming(a.timing);
  if (!music.ok()) return ReportError(music.error());
  if (!music->summary.empty()) std::printf("%s\n", music->summary.c_str());
  auto keyposes = TimedKeyposes(*o->space, o->robot->model, *r, music->timing);
  if (!keyposes.ok()) return ReportError(keyposes.error());
  const renders::Soundtrack* sound = SoundFrom(&*music, *keyposes);
  // The motion the robot would dance: trajectories under its limits, balance compensated.
  auto feet = balance::FindFeet(o->robot->model);
  if (!feet.ok()) return ReportError(feet.error());
  const balance::LegIk ik(o->robot->model, *feet);
  auto plan = playback::PlanRoutine(ik, std::move(*keyposes));
  if (!plan.ok()) return ReportError(plan.error());
  std::vector<renders::VideoFrame> frames;
  for (Eigen::VectorXd& q : plan->trajectory.Frames(a.fps)) frames.push_back({std::move(q), {}});
  auto written = WriteVideo(o->robot->model, o->space->name(), frames, a.fps, a.picture,
                            "routine " + r->name, a.workers, sound);
  return written.ok() ? 0 : ReportError(written.error());
}

struct SheetArgs {
  SpaceTarget target;
  std::vector<std::int64_t> postures;
  std::vector<std::int64_t> elements;
  std::string limb;
  std::string origin = "any";
  int limit = 24;
  int columns = 6;
  std::string cell = "320x320";
  int workers = 0;
  PictureArgs picture;
};

int RunSheet(const SheetArgs& a) {
  auto format = ImageFormatOf(a.picture);
  if (!format.ok()) return ReportError(format.error());
  auto o = OpenSpace(a.target);
  if (!o.ok()) return ReportError(o.error());
  const space::DanceSpace& s = *o->space;
  PictureArgs cell = a.picture;
  cell.size = a.cell;
  cell.caption.clear();
  auto base_view = ToView(cell, "");
  if (!base_view.ok()) return ReportError(base_view.error());

  // What goes on the sheet: postures by id, elements by id, or a limb's elements.
  std::vector<renders::RenderJob> jobs;
  auto add = [&](Eigen::VectorXd q, std::string caption,
                 std::set<std::string, std::less<>> highlight) {
    renders::RenderJob job;
    job.robot_key = s.name();
    job.model = &o->robot->model;
    job.q = std::move(q);
    job.view = *base_view;
    job.view.caption = std::move(caption);
    job.view.scene.highlight_joints = std::move(highlight);
    job.raw = true;
    jobs.push_back(std::move(job));
  };
  for (std::int64_t id : a.postures) {
    const space::Posture* p = s.FindPosture(id);
    if (!p)
      return ReportError(
          Fail("--postures", "posture " + std::to_string(id) + " is not in the space"));
    auto q = space::ToConfiguration(s, o->robot->model, s.PostureRobotValues(*p));
    if (!q.ok()) return ReportError(q.error());
    add(std::move(*q), "posture " + std::to_string(id) + " " + p->name, {});
  }
  std::vector<std::int64_t> elements = a.elements;
  if (!a.limb.empty()) {
    auto l = s.definition().FindLimb(a.limb);
    if (!l) return ReportError(Fail("--limb", "the space has no limb '" + a.limb + "'"));
    const space::ElementTable& t = s.elements(*l);
    for (std::size_t r = 0; r < t.size() && static_cast<int>(elements.size()) < a.limit; ++r) {
      const bool learned = t.origin(r) == space::Origin::kLearned;
      if ((a.origin == "learned" && !learned) || (a.origin == "imagined" && learned)) continue;
      elements.push_back(t.id(r));
    }
  }
  for (std::int64_t id : elements) {
    auto shot = ShootElement(*o, id, 0);
    if (!shot.ok()) return ReportError(shot.error());
    add(std::move(shot->q), std::move(shot->caption), std::move(shot->highlight));
  }
  if (jobs.empty())
    return ReportError(Fail("sheet", "nothing to show: give --postures, --elements or --limb"));

  auto service = StartService(a.workers);
  if (!service.ok()) return ReportError(service.error());
  auto cells = RenderAll(**service, std::move(jobs), "rendering sheet");
  if (!cells.ok()) return ReportError(cells.error());
  renders::Image sheet = renders::Grid(*cells, a.columns);
  if (auto w = WriteImage(sheet, *format, a.picture.out); !w.ok()) return ReportError(w.error());
  std::printf("wrote %s: %zu pictures, %dx%d\n", a.picture.out.c_str(), cells->size(), sheet.width,
              sheet.height);
  return 0;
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
    AddRobotMeshOptions(cmd, &args->target);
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
    AddRobotMeshOptions(cmd, &args->target);
    AddPictureOptions(cmd, &args->picture);
    cmd->callback([=] { *action = [=] { return RunElement(*args); }; });
  }
  {
    auto args = std::make_shared<PoseArgs>();
    auto* cmd = render->add_subcommand("pose", "any URDF at a pose");
    cmd->add_option("urdf", args->urdf, "URDF file")->required();
    AddMeshPathOption(cmd, &args->mesh_paths);
    cmd->add_option("--set", args->set, "JOINT=DEGREES (hands: JOINT=FRACTION), repeatable");
    AddPictureOptions(cmd, &args->picture);
    cmd->callback([=] { *action = [=] { return RunPose(*args); }; });
  }
  {
    auto args = std::make_shared<RoutineArgs>();
    auto* cmd = render->add_subcommand(
        "routine", "a stored routine as a video (.mp4, .webm) or an animated .webp");
    AddTargetOptions(cmd, &args->target);
    cmd->add_option("routine", args->routine, "routine name")->required();
    AddMusicTimingOptions(cmd, &args->timing,
                          "music (.wav, .flac, .ogg, .mp3): the keyposes go on its beats (or on "
                          "--beats) and the video carries it as sound");
    cmd->add_option("--fps", args->fps, "frames per second")
        ->check(CLI::Range(1.0, 120.0))
        ->capture_default_str();
    cmd->add_option("--workers", args->workers, "render threads (default: one per core)");
    AddRobotMeshOptions(cmd, &args->target);
    AddPictureOptions(cmd, &args->picture);
    cmd->callback([=] { *action = [=] { return RunRoutine(*args); }; });
  }
  {
    auto args = std::make_shared<SheetArgs>();
    auto* cmd = render->add_subcommand(
        "sheet", "a contact sheet: many postures or elements in a grid, captioned");
    AddTargetOptions(cmd, &args->target);
    cmd->add_option("--postures", args->postures, "posture ids")->delimiter(',');
    cmd->add_option("--elements", args->elements, "element ids")->delimiter(',');
    cmd->add_option("--limb", args->limb, "every element of this limb (up to --limit)");
    cmd->add_option("--origin", args->origin, "with --limb: learned, imagined or any")
        ->check(CLI::IsMember({"learned", "imagined", "any"}))
        ->capture_default_str();
    cmd->add_option("--limit", args->limit, "most elements from --limb")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    cmd->add_option("--cols", args->columns, "pictures a row")
        ->check(CLI::Range(1, 50))
        ->capture_default_str();
    cmd->add_option("--cell", args->cell, "size of each picture, WIDTHxHEIGHT")
        ->capture_default_str();
    cmd->add_option("--workers", args->workers, "render threads (default: one per core)");
    AddRobotMeshOptions(cmd, &args->target);
    AddPictureOptions(cmd, &args->picture);
    cmd->callback([=] { *action = [=] { return RunSheet(*args); }; });
  }
}

}  // namespace odori::app

// `odori play ROUTINE`: a stored routine danced in Bullet, headless, with a balance report.
#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/file_io.h"
#include "common/text.h"
#include "renders/chart.h"
#include "server/app/commands.h"
#include "server/app/music_timing.h"
#include "server/app/picture_options.h"
#include "server/app/played_routine.h"
#include "server/app/progress.h"
#include "server/app/space_access.h"
#include "server/space/robot_pose.h"
#include "sim/playback/plan_and_play.h"
#include "sim/playback/playback.h"
#include "sim/playback/playback_json.h"
#include "sim/playback/routine_plan.h"

namespace odori::app {
namespace {

struct PlayArgs {
  SpaceTarget target;
  std::string routine;
  MusicTimingArgs timing;
  std::string report;
  bool json = false;
  std::string plot;
  PictureArgs video;
  double fps = 25;
  int workers = 0;
  bool realtime = false;
  double rate = 1000;
  int iterations = playback::PlaybackOptions{}.physics.solver_iterations;
  double friction = playback::PlaybackOptions{}.physics.ground_friction;
  double tail = 1.0;
  bool no_static = false;
  bool no_dynamic = false;
  double margin_mm = 30;
  bool fail_on_fall = false;
};

// COM and ZMP margins over time, with the fall marked.
Result<void> WritePlot(const playback::PlaybackReport& report, const std::string& title,
                       const std::string& path) {
  renders::Chart chart;
  chart.title = title;
  chart.x_label = "time (s)";
  chart.y_label = "margin to the support edge (mm)";
  renders::ChartSeries com{"COM margin", {40, 90, 200}, {}, {}};
  renders::ChartSeries zmp{"ZMP margin", {230, 120, 20}, {}, {}};
  for (const playback::BalanceSample& s : report.series) {
    com.x.push_back(s.time);
    com.y.push_back(1000 * s.com_margin);
    zmp.x.push_back(s.time);
    zmp.y.push_back(1000 * s.zmp_margin);
  }
  chart.series = {com, zmp};
  if (report.fell) chart.markers.push_back({report.fall_time, "fell (" + report.fall_reason + ")"});
  ODORI_ASSIGN_OR_RETURN(image, renders::DrawChart(chart));
  return WriteImage(image, renders::ImageFormat::kPng, path);
}

int RunPlay(const PlayArgs& a) {
  if (!a.video.out.empty() && !renders::VideoFormatFromPath(a.video.out))
    return ReportError(
        Fail("--video " + a.video.out, "renders to .mp4, .webm or .webp (animated)"));
  if (!a.plot.empty() && renders::FormatFromPath(a.plot) != renders::ImageFormat::kPng)
    return ReportError(Fail("--plot " + a.plot, "the plot is a .png"));
  auto o = OpenSpace(a.target);
  if (!o.ok()) return ReportError(o.error());
  const space::Routine* r = o->space->FindRoutine(a.routine);
  if (!r) return ReportError(Fail("routine", "the space has no routine '" + a.routine + "'"));
  const robot::RobotModel& model = o->robot->model;
  auto music = ReadMusicTiming(a.timing);
  if (!music.ok()) return ReportError(music.error());
  if (!a.timing.music.empty() && a.video.out.empty() && !a.json)
    std::printf("(--music without --video: the keyposes go on its beats; nothing plays it)\n");
  if (!music->summary.empty() && !a.json) std::printf("%s\n", music->summary.c_str());
  const RoutineTiming& timing = music->timing;
  auto keyposes = TimedKeyposes(*o->space, model, *r, timing);
  if (!keyposes.ok()) return ReportError(keyposes.error());

  playback::RoutinePlanOptions plan_options;
  plan_options.static_compensation = !a.no_static;
  plan_options.dynamic_compensation = !a.no_dynamic;
  plan_options.static_margin = a.margin_mm / 1000.0;
  plan_options.zmp.margin = a.margin_mm / 1000.0;
  playback::PlaybackOptions options;
  options.physics.time_step = 1.0 / a.rate;
  options.physics.solver_iterations = a.iterations;
  options.physics.ground_friction = a.friction;
  options.realtime = a.realtime;
  options.tail = a.tail;
  options.record_states = !a.video.out.empty();
  // Balance every 10 ms whether or not there is a video; recorded states become its frames.
  options.record_period = std::max(options.physics.time_step, 0.01);
  options.state_period = std::max(options.physics.time_step, 1.0 / a.fps);
  const std::vector<robot::Keypose> timed = *keyposes;
  auto played = playback::PlanAndPlay(model, std::move(*keyposes), plan_options, options);
  if (!played.ok()) return ReportError(played.error());
  const playback::DanceFit fit = FitToMusic(*played, timing, timed);
  const playback::RoutinePlan* plan = &played->plan;
  const playback::PlaybackReport* report = &played->report;

  const std::string json = playback::ReportJson({r->name, o->space->name(), model.name()}, model,
                                                *plan, options, *report, &fit);
  if (!a.report.empty()) {
    if (auto w = WriteFileAtomically(a.report, json); !w.ok()) return ReportError(w.error());
  }
  if (a.json) {
    std::fputs(json.c_str(), stdout);
  } else {
    const playback::PlaybackReport& p = *report;
    std::printf("played %s: %s simulated in %s s (%sx real time)\n", r->name.c_str(),
                FormatNumber(p.simulated).c_str(),
                FormatNumber(std::round(p.wall * 100) / 100).c_str(),
                FormatNumber(std::round(p.simulated / std::max(p.wall, 1e-9) * 10) / 10).c_str());
    if (p.exploded) {
      std::printf("  the simulation blew up at %s s and was stopped\n",
                  FormatNumber(p.explode_time).c_str());
    } else if (p.fell) {
      std::printf("  FELL at %s s (%s%s)\n", FormatNumber(p.fall_time).c_str(),
                  p.fall_reason.c_str(),
                  p.touching.empty() ? "" : (": " + p.touching + " touched the ground").c_str());
    } else {
      std::printf("  stayed up\n");
    }
    std::printf("  min COM margin %s at %s s, min ZMP margin %s at %s s\n",
                Millimetres(p.min_com_margin).c_str(), FormatNumber(p.min_com_margin_time).c_str(),
                Millimetres(p.min_zmp_margin).c_str(), FormatNumber(p.min_zmp_margin_time).c_str());
    std::printf("  largest tracking error %s rad (%s at %s s)\n",
                FormatNumber(std::round(p.max_tracking_error * 10000) / 10000).c_str(),
                p.max_tracking_joint.c_str(), FormatNumber(p.max_tracking_time).c_str());
    int static_changed = 0;
    for (const balance::StaticResult& s : plan->keyposes)
      static_changed += s.changes.empty() ? 0 : 1;
    std::printf(
        "  compensation: %d of %zu keyposes moved their legs; ZMP %s -> %s in %d iteration(s)\n",
        static_changed, plan->keyposes.size(), Millimetres(plan->zmp.min_margin_before).c_str(),
        Millimetres(plan->zmp.min_margin_after).c_str(), plan->zmp.iterations);
    std::printf("  %s\n", DanceFitLine(fit).c_str());
    if (!a.report.empty()) std::printf("wrote %s\n", a.report.c_str());
  }
  if (!a.plot.empty()) {
    if (auto w = WritePlot(*report, "balance of " + r->name, a.plot); !w.ok())
      return ReportError(w.error());
    if (!a.json) std::printf("wrote %s\n", a.plot.c_str());
  }
  if (!a.video.out.empty()) {
    std::vector<renders::VideoFrame> frames;
    for (const physics::RobotState& s : report->states) {
      Eigen::VectorXd q = s.q;
      model.ClampToLimits(&q);  // limit constraints are soft: a joint may sit a hair past
      frames.push_back({std::move(q), s.X_WR});
    }
    if (auto w = WriteVideo(model, o->space->name(), frames, 1.0 / options.state_period, a.video,
                            "simulated " + r->name, a.workers, SoundFrom(&*music, timed));
        !w.ok())
      return ReportError(w.error());
  }
  return a.fail_on_fall && (report->fell || report->exploded) ? 3 : 0;
}

}  // namespace

void AddPlayCommands(CLI::App& app, Action* action) {
  auto args = std::make_shared<PlayArgs>();
  auto* cmd = app.add_subcommand(
      "play", "dance a stored routine in physics (Bullet), headless, and report its balance");
  AddTargetOptions(cmd, &args->target);
  AddRobotMeshOptions(cmd, &args->target);
  cmd->add_option("routine", args->routine, "routine name")->required();
  AddMusicTimingOptions(cmd, &args->timing,
                        "music (.wav, .flac, .ogg, .mp3): the keyposes go on its beats (or on "
                        "--beats), and --video carries it as sound");
  cmd->add_option("--report", args->report, "write the playback report (JSON) to this file");
  cmd->add_flag("--json", args->json, "print the report as JSON instead of the summary");
  cmd->add_option("--plot", args->plot, "draw the COM and ZMP margins over time (.png)");
  AddPictureOptions(cmd, &args->video, /*out_required=*/false,
                    "video of the simulated robot (.mp4, .webm, or .webp without sound)",
                    "--video");
  cmd->add_option("--fps", args->fps, "video frames per second")
      ->check(CLI::Range(1.0, 100.0))
      ->capture_default_str();
  cmd->add_option("--workers", args->workers, "render threads (default: one per core)");
  cmd->add_flag("--realtime", args->realtime, "pace the simulation to the wall clock");
  cmd->add_option("--rate", args->rate, "physics steps per second")
      ->check(CLI::Range(100.0, 10000.0))
      ->capture_default_str();
  cmd->add_option("--iterations", args->iterations, "solver iterations per step")
      ->check(CLI::Range(1, 500))
      ->capture_default_str();
  cmd->add_option("--friction", args->friction, "ground friction coefficient")
      ->check(CLI::Range(0.0, 5.0))
      ->capture_default_str();
  cmd->add_option("--tail", args->tail, "seconds simulated after the last keypose")
      ->check(CLI::Range(0.0, 60.0))
      ->capture_default_str();
  cmd->add_option("--margin", args->margin_mm, "balance margin the compensation aims for (mm)")
      ->check(CLI::Range(0.0, 50.0))
      ->capture_default_str();
  cmd->add_flag("--no-static", args->no_static, "no static (COM) compensation of the keyposes");
  cmd->add_flag("--no-dynamic", args->no_dynamic, "no dynamic (ZMP) compensation of the motion");
  cmd->add_flag("--fail-on-fall", args->fail_on_fall, "exit with status 3 if the robot falls");
  cmd->callback([=] { *action = [=] { return RunPlay(*args); }; });
}

}  // namespace odori::app

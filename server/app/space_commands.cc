// `odori space ...`: create, learn, imagine, inspect, import and export memory dance spaces.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "common/file_io.h"
#include "common/text.h"
#include "server/app/commands.h"
#include "server/app/data_paths.h"
#include "server/app/music_timing.h"
#include "server/app/played_routine.h"
#include "server/app/progress.h"
#include "server/app/robot_files.h"
#include "server/app/space_access.h"
#include "server/app/space_updates.h"
#include "server/space/choregraphe_export.h"
#include "server/space/dance_space.h"
#include "server/space/demonstration.h"
#include "server/space/imagination.h"
#include "server/space/learning.h"
#include "server/space/routine_export.h"
#include "server/space/space_config.h"
#include "server/space/space_json.h"
#include "server/space/sqlite_store.h"
#include "sim/playback/plan_and_play.h"

namespace odori::app {
namespace {

using space::DanceSpace;
using space::SpaceStore;

Result<void> LearnAndReport(DanceSpace* s, const robot::RobotModel& robot,
                            const std::vector<std::string>& files,
                            const space::ReadOptions& options = {}) {
  auto learned = space::LearnFiles(s, robot, {files.begin(), files.end()}, options);
  if (!learned.ok()) return learned.error();
  for (const space::LearnedFile& f : *learned) PrintLearnReport(*s, f.report, f.demonstration);
  return {};
}

std::string LimbRow(const DanceSpace& s, int l) {
  const space::Limb& limb = s.limbs()[l];
  char buf[160];
  std::snprintf(buf, sizeof buf, "  %-4s %-12s D=%d d=%-3g learned %-6lld imagined %-9lld",
                limb.name.c_str(), limb.title.c_str(),
                limb.constraint == space::Constraint::kConstrained ? 1 : 0, limb.neighborhood,
                static_cast<long long>(s.CountOrigin(l, space::Origin::kLearned)),
                static_cast<long long>(s.CountOrigin(l, space::Origin::kImagined)));
  return buf;
}

// The paper's reported counts for the bundled case (Section "Analysis and Evaluation").
const char* PaperCount(const DanceSpace& s, int l) {
  if (s.name() != "nao-tibetan-tap" || s.limbs()[l].neighborhood != 1.0) return nullptr;
  if (s.limbs()[l].name == "L1") return "986";
  if (s.limbs()[l].name == "L2") return "23,421";
  return nullptr;
}

void PrintImagination(const DanceSpace& s, const space::ImaginationReport& report, bool paper) {
  for (const space::LimbImagination& li : report.limbs) {
    std::printf("%s", LimbRow(s, li.limb).c_str());
    if (li.constrained) {
      std::printf(" (constrained: learned elements only)\n");
      continue;
    }
    std::printf(" new %-8lld same %-7lld coupling %-6lld", static_cast<long long>(li.kept),
                static_cast<long long>(li.same), static_cast<long long>(li.coupling_rejected));
    if (const char* p = PaperCount(s, li.limb); paper && p) std::printf(" paper %s", p);
    if (li.capacity_reached) std::printf(" [capacity reached]");
    if (li.candidate_cap_reached) std::printf(" [candidate cap reached]");
    std::printf("\n");
  }
}

Result<space::ImaginationReport> RunImagination(OpenedSpace* o, space::ImagineOptions options) {
  ProgressBar bar("imagining");
  options.progress = [&](std::int64_t done, std::int64_t total) { bar.Update(done, total); };
  auto report = space::Imagine(o->space.get(), &o->robot->couplings, options);
  bar.Finish();
  return report;
}

// --- commands -------------------------------------------------------------------------------

struct InitArgs {
  SpaceTarget target;
  std::string config;
};

int RunInit(const InitArgs& a) {
  auto def = space::LoadSpaceConfig(a.config, UrdfOptionsFor(a.target.mesh_paths));
  if (!def.ok()) return ReportError(def.error());
  for (const std::string& w : def->warnings)
    std::fprintf(stderr, "odori: warning: %s\n", w.c_str());
  if (!a.target.space.empty()) def->definition.name = a.target.space;
  auto store = OpenStore(a.target.db);
  if (!store.ok()) return ReportError(store.error());
  DanceSpace s(def->definition);
  auto saved = (*store)->CreateSpace(s);
  if (!saved.ok()) return ReportError(saved.error());
  std::printf("created space '%s' in %s: %zu joints, %zu limbs\n", s.name().c_str(),
              a.target.db.c_str(), s.joints().size(), s.limbs().size());
  for (std::size_t l = 0; l < s.limbs().size(); ++l)
    std::printf("  %s (MAX d = %g)\n", LimbRow(s, static_cast<int>(l)).c_str(),
                space::MaxNeighborhood(s.definition(), s.limbs()[l]));
  return 0;
}

struct LearnArgs {
  SpaceTarget target;
  std::vector<std::string> files;
  bool strict = false;
};

int RunLearn(const LearnArgs& a) {
  auto o = OpenSpace(a.target);
  if (!o.ok()) return ReportError(o.error());
  space::ReadOptions options;
  options.strict = a.strict;
  if (auto r = LearnAndReport(o->space.get(), o->robot->model, a.files, options); !r.ok())
    return ReportError(r.error());
  if (auto r = Store(&*o, a.target.db); !r.ok()) return ReportError(r.error());
  return 0;
}

struct ImagineArgs {
  SpaceTarget target;
  int joints = 1;
  std::int64_t max_candidates = 0;
  std::vector<std::string> limbs;
  bool no_coupling = false;
  bool naive = false;
  bool dry_run = false;
};

int RunImagine(const ImagineArgs& a) {
  auto o = OpenSpace(a.target);
  if (!o.ok()) return ReportError(o.error());
  space::ImagineOptions options;
  options.joints_per_change = a.joints;
  options.max_candidates = a.max_candidates;
  options.check_coupling_limits = !a.no_coupling;
  options.index = a.naive ? space::IndexKind::kNaive : space::IndexKind::kKdForest;
  for (const std::string& name : a.limbs) {
    auto l = o->space->definition().FindLimb(name);
    if (!l) return ReportError(Fail("--limb", "the space has no limb '" + name + "'"));
    options.limbs.push_back(*l);
  }
  if (a.joints >= 3 && a.max_candidates == 0) {
    std::int64_t planned = 0;
    for (std::size_t l = 0; l < o->space->limbs().size(); ++l)
      planned += space::PlannedCandidates(*o->space, static_cast<int>(l), a.joints);
    if (planned > 100'000'000)
      return ReportError(
          Fail("--joints " + std::to_string(a.joints),
               "would form " + std::to_string(planned) + " candidates; set --max-candidates"));
  }
  const auto start = std::chrono::steady_clock::now();
  auto report = RunImagination(&*o, options);
  if (!report.ok()) return ReportError(report.error());
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("imagined on '%s' (%d joint%s at a time, %.2f s):\n", o->space->name().c_str(),
              a.joints, a.joints == 1 ? "" : "s", s);
  PrintImagination(*o->space, *report, a.joints == 1);
  if (a.dry_run) {
    std::printf("dry run: nothing written\n");
    return 0;
  }
  if (auto r = Store(&*o, a.target.db); !r.ok()) return ReportError(r.error());
  return 0;
}

int RunShow(const SpaceTarget& t) {
  auto o = OpenSpace(t);
  if (!o.ok()) return ReportError(o.error());
  const DanceSpace& s = *o->space;
  std::printf("space '%s' (robot %s) in %s\n", s.name().c_str(), s.definition().robot.name.c_str(),
              t.db.c_str());
  std::printf("K: %zu joints; L: %zu limbs\n", s.joints().size(), s.limbs().size());
  for (std::size_t l = 0; l < s.limbs().size(); ++l) {
    const space::Limb& limb = s.limbs()[l];
    std::printf("%s capacity %lld\n    joints:", LimbRow(s, static_cast<int>(l)).c_str(),
                static_cast<long long>(limb.capacity));
    for (int j : limb.joints) {
      const space::JointDomain& k = s.joints()[j];
      std::printf(" %s[%g,%g %s]", k.name.c_str(), k.lower, k.upper,
                  std::string(space::UnitName(k.unit)).c_str());
    }
    std::printf("\n");
  }
  std::printf("demonstrations: %zu", s.demonstrations().size());
  for (const auto& d : s.demonstrations()) std::printf(" %s", d.name.c_str());
  std::printf("\npostures: %zu\n", s.postures().size());
  constexpr std::size_t kListed = 20;
  for (std::size_t i = 0; i < s.postures().size() && i < kListed; ++i)
    std::printf("  %lld %s\n", static_cast<long long>(s.postures()[i].id),
                s.postures()[i].name.c_str());
  if (s.postures().size() > kListed) std::printf("  ... %zu more\n", s.postures().size() - kListed);
  std::printf("routines: %zu\n", s.routines().size());
  for (const space::Routine& r : s.routines())
    std::printf("  %s: %zu steps over %.2f s\n", r.name.c_str(), r.steps.size(),
                r.steps.empty() ? 0.0 : r.steps.back().time);
  return 0;
}

int RunList(const SpaceTarget& t) {
  auto store = OpenStore(t.db);
  if (!store.ok()) return ReportError(store.error());
  auto names = (*store)->ListSpaces();
  if (!names.ok()) return ReportError(names.error());
  for (const std::string& n : *names) std::printf("%s\n", n.c_str());
  return 0;
}

struct ExportArgs {
  SpaceTarget target;
  std::string out;
};

int RunExport(const ExportArgs& a) {
  auto o = OpenSpace(a.target);
  if (!o.ok()) return ReportError(o.error());
  std::ostringstream text;
  space::WriteSpaceJson(*o->space, text);
  if (auto r = WriteFileAtomically(a.out, text.str()); !r.ok()) return ReportError(r.error());
  std::printf("exported space '%s' to %s\n", o->space->name().c_str(), a.out.c_str());
  return 0;
}

struct ImportArgs {
  SpaceTarget target;
  std::string file;
};

int RunImport(const ImportArgs& a) {
  auto text = ReadTextFile(a.file, "space file");
  if (!text.ok()) return ReportError(text.error());
  auto s = space::ReadSpaceJson(*text, a.file);
  if (!s.ok()) return ReportError(s.error());
  if (auto robot = space::LoadRobotContext(s->definition().robot); !robot.ok())
    return ReportError(robot.error());
  auto store = OpenStore(a.target.db);
  if (!store.ok()) return ReportError(store.error());
  if (!a.target.space.empty() && a.target.space != s->name())
    return ReportError(Fail("--space", "the file holds space '" + s->name() + "'"));
  auto saved = (*store)->CreateSpace(*s);
  if (!saved.ok()) return ReportError(saved.error());
  std::printf("imported space '%s' into %s: %lld elements, %lld postures, %lld routines\n",
              s->name().c_str(), a.target.db.c_str(), static_cast<long long>(saved->elements),
              static_cast<long long>(saved->postures), static_cast<long long>(saved->routines));
  return 0;
}

// A Choregraphe project in the folder `out` (made if missing), each file written whole.
Result<std::string> WriteProjectFolder(const std::vector<space::ProjectFile>& files,
                                       const std::string& out) {
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(out) / "behavior_1", ec);
  if (ec) return Fail(out, "cannot make the project folder: " + ec.message());
  for (const space::ProjectFile& f : files)
    ODORI_TRY(WriteFileAtomically(std::filesystem::path(out) / f.path, f.text));
  return (std::filesystem::path(out) / files.front().path).string();
}

struct RoutineArgs {
  SpaceTarget target;
  std::string routine;
  std::string format = "motion";
  std::string out;
  double lead_in = 1.0;
  bool keyposes = false;
  double rate = 25;
  MusicTimingArgs timing;
  bool fail_on_fall = false;
};

// The routine as `odori play` dances it, played in Bullet, sampled at the rate, with notes
// saying what was checked. Sets *fell when the robot fell or the simulation blew up.
Result<space::SampledMotion> PlayedMotion(const OpenedSpace& o, const space::Routine& r,
                                          const RoutineArgs& a, bool* fell) {
  ODORI_ASSIGN_OR_RETURN(music, ReadMusicTiming(a.timing));
  const RoutineTiming& timing = music.timing;
  const robot::RobotModel& model = o.robot->model;
  ODORI_ASSIGN_OR_RETURN(keyposes, TimedKeyposes(*o.space, model, r, timing));
  ODORI_ASSIGN_OR_RETURN(played, playback::PlanAndPlay(model, std::move(keyposes), {}, {}));
  ODORI_ASSIGN_OR_RETURN(motion,
                         SampleTrajectory(*o.space, model, played.plan.trajectory, a.rate, r.name));
  motion.notes = PlayedNotes(*o.space, r, timing, a.rate, played);
  *fell = played.report.fell || played.report.exploded;
  return motion;
}

int RunExportRoutine(const RoutineArgs& a) {
  if (!a.keyposes && a.format == "choregraphe" && a.rate > space::kChoregrapheFps)
    return ReportError(Fail("--rate " + FormatNumber(a.rate),
                            "a Choregraphe timeline holds at most 25 keys a second"));
  auto o = OpenSpace(a.target);
  if (!o.ok()) return ReportError(o.error());
  const space::Routine* r = o->space->FindRoutine(a.routine);
  if (!r) return ReportError(Fail("routine", "the space has no routine '" + a.routine + "'"));
  space::ExportOptions options;
  options.lead_in = a.lead_in;

  // The raw keyposes, or what odori play dances and Bullet checked.
  bool fell = false;
  auto motion =
      a.keyposes ? space::RoutineKeyframes(*o->space, *r) : PlayedMotion(*o, *r, a, &fell);
  if (!motion.ok()) return ReportError(motion.error());
  for (const std::string& note : motion->notes) std::printf("%s\n", note.c_str());
  if (fell && a.fail_on_fall) {
    std::fprintf(stderr, "odori: the robot fell in Bullet: nothing written (--fail-on-fall)\n");
    return 3;
  }
  const std::string what = a.keyposes ? std::to_string(motion->times.size()) + " keyposes"
                                      : std::to_string(motion->times.size()) + " frames at " +
                                            FormatNumber(a.rate) + " Hz";
  if (a.format == "choregraphe") {
    auto files = space::WriteChoregrapheProject(*o->space, *motion, options);
    if (!files.ok()) return ReportError(files.error());
    auto opened = WriteProjectFolder(*files, a.out);
    if (!opened.ok()) return ReportError(opened.error());
    std::printf("wrote routine '%s' (%s) as a Choregraphe project to %s (open %s)\n",
                r->name.c_str(), what.c_str(), a.out.c_str(), opened->c_str());
    return 0;
  }
  auto text = a.format == "naoqi" ? space::WriteNaoqiScript(*o->space, *motion, options)
                                  : space::WriteWebotsMotion(*o->space, *motion, options);
  if (!text.ok()) return ReportError(text.error());
  if (auto w = WriteFileAtomically(a.out, *text); !w.ok()) return ReportError(w.error());
  std::printf("wrote routine '%s' (%s) as %s to %s\n", r->name.c_str(), what.c_str(),
              a.format == "naoqi" ? "a NAOqi script" : "Webots .motion", a.out.c_str());
  return 0;
}

struct DemoArgs {
  SpaceTarget target = DemoTarget();
  std::string data;

  static SpaceTarget DemoTarget() {
    SpaceTarget t;
    t.db = "var/odori.sqlite";
    return t;
  }
};

// The main job until the server exists: the paper's case end to end.
int RunDemo(const DemoArgs& a) {
  const auto data = FindDataDir(a.data);
  if (data.empty())
    return ReportError(Fail("--data", "bundled data not found; pass --data <odori>/data"));
  const auto config = data / "spaces" / "nao_tibetan_tap.json";
  auto def = space::LoadSpaceConfig(config);
  if (!def.ok()) return ReportError(def.error());
  SpaceTarget target = a.target;
  target.space = def->definition.name;

  auto store = OpenStore(target.db);
  if (!store.ok()) return ReportError(store.error());
  auto names = (*store)->ListSpaces();
  if (!names.ok()) return ReportError(names.error());
  if (std::find(names->begin(), names->end(), target.space) == names->end()) {
    auto created = (*store)->CreateSpace(DanceSpace(def->definition));
    if (!created.ok()) return ReportError(created.error());
    std::printf("created space '%s' in %s\n", target.space.c_str(), target.db.c_str());
  }
  store->reset();

  auto o = OpenSpace(target);
  if (!o.ok()) return ReportError(o.error());
  std::vector<std::string> files;
  for (const char* f : {"tap_phrase_a.json", "tap_phrase_b.motion"})
    files.push_back((data / "demos" / "tibetan_tap" / f).string());
  if (auto r = LearnAndReport(o->space.get(), o->robot->model, files); !r.ok())
    return ReportError(r.error());

  const auto start = std::chrono::steady_clock::now();
  auto report = RunImagination(&*o, space::ImagineOptions{});
  if (!report.ok()) return ReportError(report.error());
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::printf("imagination, Algorithm 1 (one joint at a time, step 2d), %.1f ms:\n", ms);
  PrintImagination(*o->space, *report, true);
  std::printf(
      "  (the paper's counts come from its own demonstrations and domains; see "
      "docs/IMAGINATION.md)\n");
  if (auto r = Store(&*o, target.db); !r.ok()) return ReportError(r.error());
  return 0;
}

}  // namespace

int ReportError(const Error& error) {
  std::fprintf(stderr, "odori: error: %s\n", error.ToString().c_str());
  return 1;
}

void AddSpaceCommands(CLI::App& app, Action* action) {
  CLI::App* space = app.add_subcommand("space", "the memory dance space: learn, imagine, store");
  space->require_subcommand(1);

  {
    auto args = std::make_shared<InitArgs>();
    auto* cmd = space->add_subcommand("init", "create a space from a space config file");
    AddTargetOptions(cmd, &args->target);
    cmd->add_option("--config", args->config,
                    "odori-space-config JSON (e.g. data/spaces/nao_tibetan_tap.json)")
        ->required()
        ->check(CLI::ExistingFile);
    AddMeshPathOption(cmd, &args->target.mesh_paths);
    cmd->callback([=] { *action = [=] { return RunInit(*args); }; });
  }
  {
    auto args = std::make_shared<LearnArgs>();
    auto* cmd =
        space->add_subcommand("learn", "learn elements, postures and routines from demonstrations");
    AddTargetOptions(cmd, &args->target);
    cmd->add_option("files", args->files,
                    "demonstrations: .json, Webots .motion, Choregraphe .xar, .pml or project "
                    "folder")
        ->required();
    cmd->add_flag("--strict", args->strict,
                  "refuse values past the robot's limits or the space's domains, and joints the "
                  "robot lacks, instead of clamping and skipping them");
    cmd->callback([=] { *action = [=] { return RunLearn(*args); }; });
  }
  {
    auto args = std::make_shared<ImagineArgs>();
    auto* cmd =
        space->add_subcommand("imagine", "imagine new elements on the free limbs (Algorithm 1)");
    AddTargetOptions(cmd, &args->target);
    cmd->add_option("--joints,-k", args->joints,
                    "joints changed together: 1 (Algorithm 1), 2, or more")
        ->check(CLI::Range(1, 64))
        ->capture_default_str();
    cmd->add_option("--max-candidates", args->max_candidates,
                    "stop a limb after this many candidates (0: no cap)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--limb", args->limbs, "only these limbs (repeatable)");
    cmd->add_flag("--no-coupling-check", args->no_coupling,
                  "keep candidates that break joint-dependent limits");
    cmd->add_flag("--naive", args->naive,
                  "quadratic duplicate scan instead of the k-d index (for comparison)");
    cmd->add_flag("--dry-run", args->dry_run, "report the counts without writing");
    cmd->callback([=] { *action = [=] { return RunImagine(*args); }; });
  }
  {
    auto args = std::make_shared<SpaceTarget>();
    auto* cmd = space->add_subcommand("show", "print a space's joints, limbs and counts");
    AddTargetOptions(cmd, args.get());
    cmd->callback([=] { *action = [=] { return RunShow(*args); }; });
  }
  {
    auto args = std::make_shared<SpaceTarget>();
    auto* cmd = space->add_subcommand("list", "list the spaces in a database");
    cmd->add_option("--db", args->db, "SQLite database file")
        ->envname("ODORI_DB")
        ->capture_default_str();
    cmd->callback([=] { *action = [=] { return RunList(*args); }; });
  }
  {
    auto args = std::make_shared<ExportArgs>();
    auto* cmd = space->add_subcommand("export", "write a whole space as JSON");
    AddTargetOptions(cmd, &args->target);
    cmd->add_option("--out,-o", args->out, "output file")->required();
    cmd->callback([=] { *action = [=] { return RunExport(*args); }; });
  }
  {
    auto args = std::make_shared<ImportArgs>();
    auto* cmd = space->add_subcommand("import", "store a space from its JSON export");
    AddTargetOptions(cmd, &args->target);
    cmd->add_option("file", args->file, "odori-space JSON")->required()->check(CLI::ExistingFile);
    cmd->callback([=] { *action = [=] { return RunImport(*args); }; });
  }
  {
    auto args = std::make_shared<RoutineArgs>();
    auto* cmd = space->add_subcommand("export-routine",
                                      "write a routine for Webots, a NAO robot or Choregraphe");
    AddTargetOptions(cmd, &args->target);
    cmd->add_option("routine", args->routine, "routine name")->required();
    cmd->add_option("--format", args->format,
                    "motion (Webots), naoqi (Python script) or choregraphe (project folder)")
        ->check(CLI::IsMember({"motion", "naoqi", "choregraphe"}))
        ->capture_default_str();
    cmd->add_option("--out,-o", args->out, "output file (a folder for choregraphe)")->required();
    cmd->add_option("--lead-in", args->lead_in, "seconds before the first posture")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    auto* keyposes =
        cmd->add_flag("--keyposes", args->keyposes,
                      "write the raw keyposes instead of the trajectory odori play dances");
    cmd->add_option("--rate", args->rate, "frames per second of the written trajectory")
        ->check(CLI::Range(1.0, 1000.0))
        ->capture_default_str();
    AddMusicTimingOptions(cmd, &args->timing,
                          "music (.wav, .flac, .ogg, .mp3): the keyposes go on its beats (or on "
                          "--beats)");
    for (const char* timing : {"--bpm", "--beats", "--music"})
      cmd->get_option(timing)->excludes(keyposes);
    cmd->add_flag("--fail-on-fall", args->fail_on_fall,
                  "write nothing and exit with status 3 if the robot falls in Bullet");
    AddRobotMeshOptions(cmd, &args->target);
    cmd->callback([=] { *action = [=] { return RunExportRoutine(*args); }; });
  }
  {
    auto args = std::make_shared<DemoArgs>();
    auto* cmd =
        space->add_subcommand("demo", "the paper's case: learn the bundled dance, imagine, store");
    cmd->add_option("--db", args->target.db, "SQLite database file")
        ->envname("ODORI_DB")
        ->capture_default_str();
    cmd->add_option("--data", args->data, "bundled data folder");
    cmd->callback([=] { *action = [=] { return RunDemo(*args); }; });
  }
}

}  // namespace odori::app

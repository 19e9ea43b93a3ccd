// `odori observe`: a dancer's motion capture (and its music, when there is any) in; tempo, beats,
// keyposes and leg tasks out, the keyposes learned into the space as elements, postures and a
// routine on the beats (the music's, or the motion's own).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "common/file_io.h"
#include "renders/image_io.h"
#include "server/app/commands.h"
#include "server/app/observe_report.h"
#include "server/app/picture_options.h"
#include "server/app/space_access.h"
#include "server/app/space_updates.h"
#include "server/observe/observation.h"
#include "server/observe/observed_demonstration.h"

namespace odori::app {
namespace {

struct ObserveArgs {
  SpaceTarget target;
  std::string capture;
  std::string music;
  std::string skeleton_map;
  std::string name;
  std::string report;
  bool no_report = false;
  bool dry_run = false;
  double leg_length = 0.85;
  double preferred_bpm = 110.0;
};

Result<std::map<std::string, std::string>> LoadSkeletonMap(const std::string& path) {
  ODORI_ASSIGN_OR_RETURN(text, ReadTextFile(path, "skeleton map"));
  const auto doc = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!doc.is_object())
    return Fail(path, "a skeleton map is a JSON object of role: joint name, e.g. "
                      "{\"hips\": \"pelvis\", \"head\": \"skull\", ...}");
  std::map<std::string, std::string> table;
  for (const auto& [role, joint] : doc.items()) {
    if (!joint.is_string()) return Fail(path + ", " + role, "must name a joint (a string)");
    table[role] = joint.get<std::string>();
  }
  return table;
}

void PrintObservation(const observe::Observation& o, const robot::RobotModel& nao,
                      const ObserveArgs& a, double music_seconds) {
  std::printf("observed %s: %lld frames at %.0f fps (%.2f s), ", a.capture.c_str(),
              static_cast<long long>(o.frames), 1.0 / o.frame_time,
              o.frame_time * static_cast<double>(o.frames - 1));
  if (a.music.empty())
    std::printf("no music\n");
  else
    std::printf("music %s (%.2f s)\n", a.music.c_str(), music_seconds);
  if (o.rhythm.music && o.rhythm.motion)
    std::printf("the music's tempo %.1f BPM, the motion's own %.1f BPM\n", o.rhythm.music->bpm,
                o.rhythm.motion->bpm);
  std::printf("rhythm: the %s's (%s)\n", observe::RhythmSourceName(o.rhythm.source),
              RhythmReason(o.rhythm).c_str());
  std::printf("tempo %.1f BPM (a beat every %.3f s), %zu beats:", o.beats.bpm, o.beats.interval,
              o.beats.times.size());
  for (double t : o.beats.times) std::printf(" %.2f", t);
  std::printf("\n%zu keyposes", o.keyposes.size());
  if (!o.rhythm.filled.empty())
    std::printf(
        " (%zu on the beat where the whole body nearly stops, in stretches of more than "
        "%.0f s where it never quite does)",
        o.rhythm.filled.size(), observe::RhythmOptions{}.max_gap);
  std::printf(":\n   #   time s  beat  frame  leg task  head yaw, pitch (deg)\n");
  const int yaw = *nao.FindPosition("HeadYaw"), pitch = *nao.FindPosition("HeadPitch");
  for (std::size_t k = 0; k < o.keyposes.size(); ++k) {
    const observe::ObservedKeypose& key = o.keyposes[k];
    std::printf("  %2zu  %7.3f  %4d  %5lld  %-8s  %6.1f, %5.1f\n", k + 1, key.time, key.beat + 1,
                static_cast<long long>(key.frame),
                observe::LegTaskName(o.leg_tasks[key.leg_task].kind), key.q[yaw] * 57.29578,
                key.q[pitch] * 57.29578);
  }
  std::printf("leg tasks:");
  for (const observe::LegTask& t : o.leg_tasks) {
    std::printf(" %s %.2f-%.2f s", observe::LegTaskName(t.kind), t.t0, t.tf);
    if (t.kind == observe::LegTaskKind::kSquat) std::printf(" (%.2f m down)", -t.stride.z());
    if (t.kind == observe::LegTaskKind::kLeftStep || t.kind == observe::LegTaskKind::kRightStep)
      std::printf(" (%.2f m)", t.stride.head<2>().norm());
    std::printf(";");
  }
  std::printf("\n");
  std::string limits;
  for (const auto& [joint, frames] : o.retarget.frames_at_limit)
    limits += " " + joint + " " + std::to_string(frames);
  if (!limits.empty()) std::printf("frames NAO spent at a joint limit:%s\n", limits.c_str());
  std::string coupled;
  for (const auto& [joint, frames] : o.retarget.frames_coupled)
    coupled += " " + joint + " " + std::to_string(frames);
  if (!coupled.empty())
    std::printf("frames an anti-collision table moved a joint:%s\n", coupled.c_str());
}

Result<void> WriteReport(const observe::Observation& o, const robot::RobotModel& nao,
                         nlohmann::json json, const std::filesystem::path& dir,
                         const std::string& title) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Fail(dir.string(), "cannot create the report folder: " + ec.message());
  ODORI_ASSIGN_OR_RETURN(timeline, renders::DrawChart(ObservationTimeline(o, title)));
  ODORI_ASSIGN_OR_RETURN(sheet, KeyposeSheet(o, nao));
  ODORI_TRY(WriteImage(timeline, renders::ImageFormat::kPng, (dir / "timeline.png").string()));
  ODORI_TRY(WriteImage(sheet, renders::ImageFormat::kPng, (dir / "keyposes.png").string()));
  ODORI_TRY(WriteFileAtomically(dir / "report.json", json.dump(2) + "\n"));
  std::printf("wrote %s: report.json, timeline.png, keyposes.png\n", dir.string().c_str());
  return {};
}

int RunObserve(const ObserveArgs& a) {
  // Read once: parsed here, hashed below with the music as the demonstration's identity.
  auto capture_bytes = ReadTextFile(a.capture, "motion capture");
  if (!capture_bytes.ok()) return ReportError(capture_bytes.error());
  auto motion = observe::ParseBvh(*capture_bytes, a.capture);
  if (!motion.ok()) return ReportError(motion.error());
  std::optional<observe::Audio> music;
  if (!a.music.empty()) {
    auto loaded = observe::LoadAudio(a.music);
    if (!loaded.ok()) return ReportError(loaded.error());
    music = std::move(*loaded);
  }
  observe::ObserveOptions options;
  options.dancer_leg_length = a.leg_length;
  options.beats.preferred_bpm = a.preferred_bpm;
  options.rhythm.motion.preferred_bpm = a.preferred_bpm;
  if (!a.skeleton_map.empty()) {
    auto table = LoadSkeletonMap(a.skeleton_map);
    if (!table.ok()) return ReportError(table.error());
    options.skeleton_table = std::move(*table);
  }
  // The skeleton's roles first, so that they show whatever fails later.
  auto skeleton = observe::MapSkeleton(*motion, options.skeleton_table);
  if (!skeleton.ok()) return ReportError(Fail(a.capture, skeleton.error().ToString()));
  std::fputs(SkeletonText(*skeleton).c_str(), stdout);
  std::fflush(stdout);
  auto o = OpenSpace(a.target);
  if (!o.ok()) return ReportError(o.error());
  const robot::RobotModel& nao = o->robot->model;
  auto observation = music ? observe::Observe(*motion, *music, nao, o->robot->couplings, options)
                           : observe::Observe(*motion, nao, o->robot->couplings, options);
  if (!observation.ok())
    return ReportError(
        Fail(music ? a.capture + " with " + a.music : a.capture, observation.error().ToString()));
  PrintObservation(*observation, nao, a, music ? music->duration() : 0.0);

  // The same capture with the same music (or none) is the same demonstration.
  std::string identity = *capture_bytes;
  if (music) {
    auto music_bytes = ReadTextFile(a.music, "music");
    if (!music_bytes.ok()) return ReportError(music_bytes.error());
    identity += "\n" + *music_bytes;
  }
  const std::string name =
      a.name.empty() ? std::filesystem::path(a.capture).stem().string() : a.name;
  std::vector<std::string> clamped;
  const space::Demonstration demo =
      observe::ObservedDemonstration(*observation, nao, o->space->definition(), name, a.capture,
                                     space::ContentHash(identity), &clamped);
  for (const std::string& c : clamped) std::fprintf(stderr, "odori: warning: %s\n", c.c_str());
  auto learned = space::Learn(o->space.get(), nao, demo);
  if (!learned.ok()) return ReportError(learned.error());
  PrintLearnReport(*o->space, *learned, demo);

  if (!a.no_report) {
    nlohmann::json json = ObservationJson(*observation, nao);
    json["capture"] = a.capture;
    json["music"] = a.music.empty() ? nlohmann::json(nullptr) : nlohmann::json(a.music);
    json["demonstration"] = name;
    json["learned"] = {{"already_learned", learned->already_learned},
                       {"new_elements", learned->new_elements},
                       {"postures", learned->postures},
                       {"routine", learned->routine ? name : ""},
                       {"clamped_into_space", clamped}};
    const std::string dir = a.report.empty() ? name + "-observed" : a.report;
    const std::string title = "observed " + std::filesystem::path(a.capture).filename().string();
    if (auto w = WriteReport(*observation, nao, std::move(json), dir, title); !w.ok())
      return ReportError(w.error());
  }
  if (a.dry_run) {
    std::printf("dry run: %s left as it was\n", a.target.db.c_str());
    return 0;
  }
  if (auto r = Store(&*o, a.target.db); !r.ok()) return ReportError(r.error());
  if (learned->routine)
    std::printf("the keyposes on the %s's beats are routine '%s': odori play %s --db %s\n",
                observe::RhythmSourceName(observation->rhythm.source), name.c_str(), name.c_str(),
                a.target.db.c_str());
  return 0;
}

}  // namespace

void AddObserveCommands(CLI::App& app, Action* action) {
  auto args = std::make_shared<ObserveArgs>();
  auto* cmd = app.add_subcommand(
      "observe",
      "learn dance elements from a dancer's motion capture (BVH), on its music's beats or on the "
      "motion's own rhythm");
  AddTargetOptions(cmd, &args->target);
  cmd->add_option("capture", args->capture, "motion capture (.bvh)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--music,-m", args->music,
                  "the music it was danced to (.wav, .flac, .ogg, .mp3); without it, or when the "
                  "dancer's pauses do not fall on its beats, the keyposes are on the motion's own "
                  "rhythm")
      ->check(CLI::ExistingFile);
  cmd->add_option("--skeleton-map", args->skeleton_map,
                  "JSON {role: joint} for any roles the names and the shape of the skeleton get "
                  "wrong or miss (roles: hips, neck, head, left_upper_arm, left_forearm, "
                  "left_hand, left_thigh, left_shin, left_foot and the right ones)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--name", args->name, "the demonstration and routine (default: the file's stem)");
  cmd->add_option("--report", args->report,
                  "folder for report.json, timeline.png and keyposes.png (default: <name>-observed)");
  cmd->add_flag("--no-report", args->no_report, "write no report files");
  cmd->add_option("--leg-length", args->leg_length,
                  "m: the dancer's hip-to-ankle length, which sets the capture's scale")
      ->check(CLI::Range(0.3, 1.5))
      ->capture_default_str();
  cmd->add_option("--preferred-bpm", args->preferred_bpm,
                  "the tempo to prefer between octaves (half or double time), the music's and "
                  "the motion's")
      ->check(CLI::Range(40.0, 240.0))
      ->capture_default_str();
  cmd->add_flag("--dry-run", args->dry_run, "observe and report without writing the space");
  cmd->callback([=] { *action = [=] { return RunObserve(*args); }; });
}

}  // namespace odori::app

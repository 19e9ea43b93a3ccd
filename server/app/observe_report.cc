#include "server/app/observe_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#include "renders/image_io.h"
#include "renders/posture_render.h"
#include "renders/renderer.h"

namespace odori::app {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr double kGap = std::numeric_limits<double>::quiet_NaN();

nlohmann::json Vector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json BeatsJson(const observe::Beats& beats) {
  return {{"tempo_bpm", beats.bpm}, {"beat_interval", beats.interval}, {"beats", beats.times}};
}

std::string Percent(double share) { return std::to_string(std::lround(100 * share)) + "%"; }

}  // namespace

std::string RhythmReason(const observe::RhythmChoice& r) {
  if (!r.music) return "no music given";
  const std::string counted = std::to_string(r.pauses_on_music) + " of " +
                              std::to_string(r.pauses) + " pauses fell on its beats (" +
                              Percent(r.needed) + " needed, " + Percent(r.chance) +
                              " would by chance)";
  if (r.source == observe::RhythmSource::kMusic) {
    if (!r.motion) return "the motion has no rhythm of its own (" + r.no_motion_rhythm + ")";
    if (r.pauses == 0) return "the motion alone gives no whole-body pause to compare";
    return counted;
  }
  if (r.fits) return "music given, but no keypose fell on its beats";
  return "music given, but only " + counted;
}

nlohmann::json ObservationJson(const observe::Observation& o, const robot::RobotModel& nao) {
  nlohmann::json keyposes = nlohmann::json::array();
  for (std::size_t k = 0; k < o.keyposes.size(); ++k) {
    const observe::ObservedKeypose& key = o.keyposes[k];
    nlohmann::json joints = nlohmann::json::object();
    for (int q = 0; q < nao.num_positions(); ++q)
      joints[nao.joints()[static_cast<std::size_t>(nao.position_joints()[q])].name] =
          std::round(key.q[q] * kDeg * 100.0) / 100.0 + 0.0;  // + 0.0 turns -0 into 0
    keyposes.push_back({{"keypose", k + 1},
                        {"time", key.time},
                        {"beat", key.beat + 1},
                        {"frame", key.frame},
                        {"leg_task", observe::LegTaskName(o.leg_tasks[key.leg_task].kind)},
                        {"leg_error_m", key.leg_error},
                        {"joints_deg", joints}});
  }
  nlohmann::json tasks = nlohmann::json::array();
  for (const observe::LegTask& t : o.leg_tasks) {
    nlohmann::json task = {{"task", observe::LegTaskName(t.kind)},
                           {"t0", t.t0},
                           {"t1", t.t1},
                           {"tf", t.tf},
                           {"stride_m", Vector(t.stride)}};
    if (t.mid_point) task["mid_point_m"] = Vector(*t.mid_point);
    tasks.push_back(task);
  }
  nlohmann::json worst = nlohmann::json::object();
  for (const auto& [bone, angle] : o.retarget.worst_bone_error)
    worst[bone] = std::round(angle * kDeg * 10.0) / 10.0;
  nlohmann::json rhythm = {{"source", observe::RhythmSourceName(o.rhythm.source)},
                           {"reason", RhythmReason(o.rhythm)},
                           {"music_given", o.rhythm.music.has_value()}};
  if (o.rhythm.music) {
    rhythm["pauses"] = o.rhythm.pauses;
    rhythm["pauses_on_music_beats"] = o.rhythm.pauses_on_music;
    rhythm["share_needed"] = o.rhythm.needed;
    rhythm["share_by_chance"] = o.rhythm.chance;
    rhythm["music"] = BeatsJson(*o.rhythm.music);
  }
  if (o.rhythm.motion) {
    rhythm["motion"] = BeatsJson(*o.rhythm.motion);
    rhythm["gap_filling_keyposes"] = o.rhythm.filled;
  } else {
    rhythm["motion_error"] = o.rhythm.no_motion_rhythm;
  }
  return {{"skeleton", SkeletonJson(o.skeleton)},
          {"frames", o.frames},
          {"frame_time", o.frame_time},
          {"duration", o.frame_time * static_cast<double>(std::max<Eigen::Index>(o.frames - 1, 0))},
          {"rhythm", rhythm},
          {"tempo_bpm", o.beats.bpm},
          {"beat_interval", o.beats.interval},
          {"beats", o.beats.times},
          {"keyposes", keyposes},
          {"leg_tasks", tasks},
          {"retargeting",
           {{"frames_at_limit", o.retarget.frames_at_limit},
            {"frames_moved_by_anti_collision", o.retarget.frames_coupled},
            {"worst_bone_error_deg", worst}}}};
}

nlohmann::json SkeletonJson(const observe::SkeletonMap& map) {
  nlohmann::json roles = nlohmann::json::object();
  for (int r = 0; r < observe::kRoleCount; ++r) {
    const auto role = static_cast<observe::Role>(r);
    roles[std::string(observe::RoleName(role))] = {
        {"joint", map.joint(role)},
        {"found_by", map.found[static_cast<std::size_t>(r)].Describe()}};
  }
  return {{"reference_pose", map.reference_frame < 0
                                 ? std::string("rest")
                                 : "frame " + std::to_string(map.reference_frame)},
          {"roles", roles}};
}

std::string SkeletonText(const observe::SkeletonMap& map) {
  using observe::Role;
  struct Line {
    const char* title;
    Role first;
    const char* parts[3];
  };
  static const Line kLines[] = {
      {"trunk", Role::kHips, {"hips", "neck", "head"}},
      {"left arm", Role::kLeftUpperArm, {"upper arm", "forearm", "hand"}},
      {"right arm", Role::kRightUpperArm, {"upper arm", "forearm", "hand"}},
      {"left leg", Role::kLeftThigh, {"thigh", "shin", "foot"}},
      {"right leg", Role::kRightThigh, {"thigh", "shin", "foot"}},
  };
  std::string out = "skeleton (directions from the " +
                    (map.reference_frame < 0
                         ? std::string("rest pose")
                         : "first standing frame, " + std::to_string(map.reference_frame)) +
                    "):\n";
  // Each line's joints, and how they were found when its three roles agree on it.
  std::vector<std::pair<std::string, std::string>> rows;
  std::size_t width = 0;
  for (const Line& line : kLines) {
    const auto first = static_cast<std::size_t>(line.first);
    std::string how[3], joints;
    for (std::size_t k = 0; k < 3; ++k) how[k] = map.found[first + k].Describe();
    const bool agree = how[0] == how[1] && how[1] == how[2];
    for (std::size_t k = 0; k < 3; ++k) {
      joints += (k ? ", " : "") + std::string(line.parts[k]) + " " +
                map.joint(static_cast<Role>(first + k));
      if (!agree) joints += " (" + how[k] + ")";
    }
    std::string title = line.title;
    title.resize(9, ' ');
    rows.emplace_back("  " + title + "  " + joints, agree ? how[0] : "");
    width = std::max(width, rows.back().first.size());
  }
  for (auto& [joints, how] : rows) {
    if (!how.empty()) joints.resize(width + 2, ' ');
    out += joints + how + "\n";
  }
  return out;
}

renders::Chart ObservationTimeline(const observe::Observation& o, const std::string& title) {
  renders::Chart chart;
  chart.title = title;
  char rhythm[64];
  std::snprintf(rhythm, sizeof rhythm,
                "%s's beats, %.1f BPM: ", observe::RhythmSourceName(o.rhythm.source), o.beats.bpm);
  chart.x_label = "time (s); keyposes on the " + std::string(rhythm) + RhythmReason(o.rhythm);
  if (!o.rhythm.filled.empty()) chart.x_label += "; * where the body only nearly stops";
  chart.y_label = "speed / fastest typical speed; pauses, beats, leg tasks below 0";
  chart.width = 1600;
  chart.height = 640;
  chart.reference = 0.0;
  static const std::array<std::array<std::uint8_t, 3>, 5> colours = {
      {{200, 60, 50}, {40, 90, 200}, {230, 140, 20}, {30, 150, 110}, {60, 60, 60}}};
  // One scale for all, the fastest sequence's typical speed: a foot that stays put reads as
  // still rather than as its noise magnified.
  double typical = 0.0;
  for (const auto& speeds : o.detection.speeds)
    typical = std::max(typical, observe::TypicalSpeed(speeds));
  for (std::size_t s = 0; s < o.detection.sequences.size(); ++s) {
    renders::ChartSeries series;
    series.name = o.detection.sequences[s];
    series.rgb = colours[s % colours.size()];
    const std::vector<double>& speeds = o.detection.speeds[s];
    for (std::size_t f = 0; f < speeds.size(); ++f) {
      series.x.push_back(static_cast<double>(f) * o.frame_time);
      series.y.push_back(typical > 0 ? std::min(speeds[f] / typical, 1.5) : 0.0);
    }
    chart.series.push_back(std::move(series));
    // Its pauses: short ticks in its colour.
    renders::ChartSeries pauses;
    pauses.name = "";
    pauses.rgb = colours[s % colours.size()];
    for (double t : o.detection.candidates[s]) {
      const double y = -0.05 - 0.04 * static_cast<double>(s);
      pauses.x.insert(pauses.x.end(), {t - 0.03, t + 0.03, t});
      pauses.y.insert(pauses.y.end(), {y, y, kGap});
    }
    if (!pauses.x.empty()) chart.series.push_back(std::move(pauses));
  }
  // Holds of the whole body: a bar under the pauses.
  renders::ChartSeries holds;
  holds.name = "holds";
  holds.rgb = {170, 120, 60};
  for (const observe::Hold& h : o.detection.holds) {
    const double y = -0.05 - 0.04 * static_cast<double>(o.detection.sequences.size());
    holds.x.insert(holds.x.end(), {h.from, h.to, h.to});
    holds.y.insert(holds.y.end(), {y, y, kGap});
  }
  if (!holds.x.empty()) chart.series.push_back(std::move(holds));
  // The beats used, and below them the other rhythm's when there are two.
  auto ticks = [&](const observe::Beats& b, const std::string& name,
                   std::array<std::uint8_t, 3> rgb, double low, double high) {
    renders::ChartSeries beats;
    beats.name = name;
    beats.rgb = rgb;
    for (double t : b.times) {
      beats.x.insert(beats.x.end(), {t, t, t});
      beats.y.insert(beats.y.end(), {low, high, kGap});
    }
    chart.series.push_back(std::move(beats));
  };
  const bool by_music = o.rhythm.source == observe::RhythmSource::kMusic;
  ticks(o.beats, by_music ? "music beats" : "motion beats", {110, 110, 110}, -0.3, -0.26);
  const std::optional<observe::Beats>& other = by_music ? o.rhythm.motion : o.rhythm.music;
  if (other)
    ticks(*other, by_music ? "motion beats, not used" : "music beats, not used",
          {190, 190, 190}, -0.33, -0.3);
  renders::ChartSeries tasks;
  tasks.name = "leg tasks (squat, steps)";
  tasks.rgb = {120, 40, 160};
  for (const observe::LegTask& t : o.leg_tasks) {
    if (t.kind == observe::LegTaskKind::kStand) continue;
    const double y = t.kind == observe::LegTaskKind::kSquat ? -0.37 : -0.41;
    tasks.x.insert(tasks.x.end(), {t.t0, t.tf, t.tf});
    tasks.y.insert(tasks.y.end(), {y, y, kGap});
  }
  if (!tasks.x.empty()) chart.series.push_back(std::move(tasks));
  // Keyposes numbered, a star on those where the body only nearly stops.
  for (std::size_t k = 0; k < o.keyposes.size(); ++k) {
    const bool filled = std::find(o.rhythm.filled.begin(), o.rhythm.filled.end(),
                                  o.keyposes[k].time) != o.rhythm.filled.end();
    chart.markers.push_back({o.keyposes[k].time, std::to_string(k + 1) + (filled ? "*" : "")});
  }
  return chart;
}

Result<renders::Image> KeyposeSheet(const observe::Observation& o, const robot::RobotModel& nao,
                                    int cell) {
  ODORI_ASSIGN_OR_RETURN(renderer, renders::Renderer::Create());
  std::vector<renders::Image> cells;
  for (std::size_t k = 0; k < o.keyposes.size(); ++k) {
    const observe::ObservedKeypose& key = o.keyposes[k];
    renders::PostureView view;
    view.view = renders::View::kThreeQuarter;
    view.settings.width = view.settings.height = cell;
    char caption[128];
    std::snprintf(caption, sizeof caption, "%zu  %.2f s  beat %d  %s", k + 1, key.time,
                  key.beat + 1, observe::LegTaskName(o.leg_tasks[key.leg_task].kind));
    view.caption = caption;
    ODORI_ASSIGN_OR_RETURN(image, renders::RenderPosture(*renderer, nao, key.q, view));
    cells.push_back(std::move(image));
  }
  const int columns = std::min<int>(6, std::max<int>(1, static_cast<int>(cells.size())));
  return renders::Grid(cells, columns);
}

}  // namespace odori::app

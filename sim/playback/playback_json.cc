#include "sim/playback/playback_json.h"

#include <cmath>
#include <nlohmann/json.hpp>

namespace odori::playback {
namespace {

using nlohmann::json;

json Number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string JointName(const robot::RobotModel& model, int q_index) {
  return model.joints()[model.position_joints()[q_index]].name;
}

json Changes(const std::vector<balance::JointChange>& changes) {
  json out = json::array();
  for (const balance::JointChange& c : changes)
    out.push_back({{"joint", c.joint}, {"max_change_rad", c.max_change}});
  return out;
}

json FitJson(const DanceFit& fit) {
  json out;
  out["beats_from"] = fit.beats_from;
  out["music_beats"] = fit.music_beats.size();
  out["kinematic_beats_s"] = fit.kinematic_beats;
  out["beat_alignment"] = Number(fit.beat_alignment);
  out["beat_alignment_sigma_s"] = fit.sigma;
  out["foot_skating"] = {{"fraction", fit.skating.fraction},
                         {"contact_samples", fit.skating.contact_samples},
                         {"sliding_samples", fit.skating.sliding_samples},
                         {"max_slide_speed_m_s", fit.skating.max_slide_speed},
                         {"slide_speed_m_s", fit.slide_speed}};
  return out;
}

}  // namespace

std::string DanceFitJson(const DanceFit& fit) { return FitJson(fit).dump(); }

std::string ReportJson(const ReportContext& context, const robot::RobotModel& model,
                       const RoutinePlan& plan, const PlaybackOptions& options,
                       const PlaybackReport& report, const DanceFit* fit) {
  json plan_json;
  plan_json["samples"] = plan.trajectory.samples();
  plan_json["sample_period_s"] = plan.trajectory.dt;
  plan_json["duration_s"] = plan.trajectory.duration();
  plan_json["layers"] = plan.trajectory_report.layers;
  json reductions = json::array();
  for (const motion::LayerReduction& r : plan.trajectory_report.reductions)
    reductions.push_back({{"segment", r.segment},
                          {"joint", JointName(model, r.q_index)},
                          {"layers", r.layers},
                          {"weight", r.weight}});
  plan_json["layer_reductions"] = reductions;
  json filtered = json::array();
  for (const motion::FilteredJoint& f : plan.trajectory_report.filtered)
    filtered.push_back(
        {{"joint", JointName(model, f.q_index)}, {"max_keypose_error_rad", f.max_keypose_error}});
  plan_json["limit_tracked_joints"] = filtered;
  json after_zmp = json::array();
  for (int i : plan.limited_after_zmp) after_zmp.push_back(JointName(model, i));
  plan_json["limit_tracked_after_zmp"] = after_zmp;
  plan_json["max_keypose_error_rad"] = plan.trajectory_report.max_keypose_error;
  plan_json["overrun_s"] = plan.trajectory_report.overrun;
  json statics = json::array();
  for (std::size_t k = 0; k < plan.keyposes.size(); ++k) {
    const balance::StaticResult& s = plan.keyposes[k];
    statics.push_back({{"keypose", k},
                       {"com_margin_before_m", Number(s.margin_before)},
                       {"com_margin_after_m", Number(s.margin_after)},
                       {"balanced", s.balanced},
                       {"changes", Changes(s.changes)}});
  }
  plan_json["static_compensation"] = statics;
  plan_json["zmp_compensation"] = {{"iterations", plan.zmp.iterations},
                                   {"converged", plan.zmp.converged},
                                   {"min_zmp_margin_before_m", Number(plan.zmp.min_margin_before)},
                                   {"min_zmp_margin_after_m", Number(plan.zmp.min_margin_after)},
                                   {"changes", Changes(plan.zmp.changes)}};
  plan_json["planned_min_com_margin_m"] = Number(plan.planned_min_com_margin);
  plan_json["planned_min_zmp_margin_m"] = Number(plan.planned_min_zmp_margin);

  json result;
  result["fell"] = report.fell;
  if (report.fell)
    result["fall"] = {{"time_s", report.fall_time},
                      {"reason", report.fall_reason},
                      {"touching", report.touching.empty() ? json(nullptr) : json(report.touching)},
                      {"feet_lost", report.feet_lost}};
  result["exploded"] = report.exploded;
  if (report.exploded) result["explode_time_s"] = report.explode_time;
  result["min_com_margin_m"] = Number(report.min_com_margin);
  result["min_com_margin_time_s"] = report.min_com_margin_time;
  result["min_zmp_margin_m"] = Number(report.min_zmp_margin);
  result["min_zmp_margin_time_s"] = report.min_zmp_margin_time;
  result["max_tracking_error_rad"] = report.max_tracking_error;
  result["max_tracking_joint"] = report.max_tracking_joint;
  result["max_tracking_time_s"] = report.max_tracking_time;
  json torques = json::array();
  for (const JointPeak& p : report.peak_torques)
    torques.push_back({{"joint", p.joint}, {"peak_nm", p.torque}, {"effort_nm", p.effort}});
  result["peak_torques"] = torques;
  result["simulated_s"] = report.simulated;
  result["wall_s"] = report.wall;
  result["steps"] = report.steps;

  json out;
  out["odori_playback_report"] = 1;
  out["routine"] = context.routine;
  out["space"] = context.space;
  out["robot"] = context.robot;
  out["physics"] = {{"time_step_s", options.physics.time_step},
                    {"solver_iterations", options.physics.solver_iterations},
                    {"ground_friction", options.physics.ground_friction},
                    {"position_gain", options.physics.position_gain},
                    {"realtime", options.realtime},
                    {"tail_s", options.tail}};
  out["plan"] = plan_json;
  out["result"] = result;
  if (fit) out["dance_fit"] = FitJson(*fit);
  return out.dump(2) + "\n";
}

}  // namespace odori::playback

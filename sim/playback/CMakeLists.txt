# sim/playback: a routine from keyposes to a balanced trajectory (motion + balance) and its
# playback in physics with balance detection, reported.
odori_library(odori_playback
  SOURCES routine_plan.cc playback.cc playback_json.cc plan_and_play.cc dance_fit.cc
  PUBLIC_DEPS odori_common odori_robot odori_motion odori_balance odori_physics Eigen3::Eigen
  PRIVATE_DEPS nlohmann_json::nlohmann_json)

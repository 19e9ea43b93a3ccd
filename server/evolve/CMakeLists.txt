# server/evolve: the machine evaluator of semi-interactive evolution: a back-propagation
# network (and an ensemble of them) that learns the panel's scores.
odori_library(odori_evolve
  SOURCES score_network.cc posture_features.cc balance_screen.cc network_scorer.cc
  PUBLIC_DEPS odori_common odori_space odori_session odori_balance odori_robot Eigen3::Eigen
  PRIVATE_DEPS nlohmann_json::nlohmann_json Threads::Threads)

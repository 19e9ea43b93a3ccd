# clients/bots: simulated evaluators (pseudo-IEC users) that score sessions over the protocol.
odori_library(odori_bots
  SOURCES simulated_evaluator.cc bot_panel.cc space_coordinates.cc
  PUBLIC_DEPS odori_common odori_space
  PRIVATE_DEPS odori_client nlohmann_json::nlohmann_json Threads::Threads)

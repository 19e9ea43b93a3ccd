# server/session: what an evolutionary scoring session computes, without the network: panel
# scores (the paper's trimmed mean), plain interactive evolution of postures, evaluator
# orders, and the session itself as a deterministic state machine (commands in, events out).
odori_library(odori_session
  SOURCES panel_score.cc evolution.cc session_engine.cc
  PUBLIC_DEPS odori_common odori_space odori_protocol
  PRIVATE_DEPS nlohmann_json::nlohmann_json)

# server/session: what an evolutionary scoring session computes, without the network: panel
# scores (the paper's trimmed mean), plain interactive evolution of postures, evaluator
# orders, the session itself as a deterministic state machine (commands in, events out), and
# its journal in the database.
odori_library(odori_session
  SOURCES panel_score.cc panel_agreement.cc evolution.cc routine_rounds.cc candidates.cc
    score_sheet.cc hidden_items.cc machine_routing.cc machine_trust.cc breeding.cc
    session_engine.cc
    session_command.cc session_journal.cc
    session_replay.cc session_export.cc
  PUBLIC_DEPS odori_common odori_space odori_protocol odori_store odori_learn
  PRIVATE_DEPS nlohmann_json::nlohmann_json SQLite::SQLite3)

# server/session: what an evolutionary scoring session computes, without the network: panel
# scores (the paper's trimmed mean), plain interactive evolution of postures, evaluator orders.
odori_library(odori_session
  SOURCES panel_score.cc evolution.cc
  PUBLIC_DEPS odori_common odori_space)

# protocol/: the scoring protocol's messages and their JSON codec. No socket code, so it is
# tested (and fuzzed) alone; docs/PROTOCOL.md is the spec, protocol/schema/ its JSON Schemas.
odori_library(odori_protocol
  SOURCES codec.cc plain_score_frame.cc
  PUBLIC_DEPS odori_common
  PRIVATE_DEPS nlohmann_json::nlohmann_json)

# server/service: the choreography server without its transport: tokens, sessions served to
# connections, journaled through the group commit, events fanned out, candidates rendered,
# metrics.
find_package(OpenSSL REQUIRED)
odori_library(odori_service
  SOURCES tokens.cc metrics.cc choreography_service.cc routine_showcase.cc task_thread.cc
  PUBLIC_DEPS odori_common odori_protocol odori_session odori_space odori_store
  PRIVATE_DEPS odori_renders odori_robot odori_playback odori_evolve nlohmann_json::nlohmann_json OpenSSL::Crypto)

# server/service: the choreography server without its transport: tokens and invitations,
# sessions served to connections, journaled through the group commit, events fanned out,
# candidates rendered, metrics.
find_package(OpenSSL REQUIRED)
odori_library(odori_service
  SOURCES tokens.cc metrics.cc task_thread.cc completion_queue.cc routine_showcase.cc
    invitations.cc loaded_spaces.cc event_fanout.cc candidate_images.cc choreography_service.cc
  PUBLIC_DEPS odori_common odori_protocol odori_session odori_space odori_store
  PRIVATE_DEPS odori_renders odori_robot odori_playback odori_evolve nlohmann_json::nlohmann_json OpenSSL::Crypto)

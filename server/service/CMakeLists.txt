# server/service: the choreography server without its transport, in rooms of one job each:
# tokens and invitations, the sessions served and their journal (group commit, recovery,
# events fanned out), the request router, the HTTP handlers, the server's own background work
# (routines danced, machines taught, candidates drawn), the JSON views, metrics.
find_package(OpenSSL REQUIRED)
odori_library(odori_service
  SOURCES tokens.cc metrics.cc task_thread.cc completion_queue.cc routine_showcase.cc
    invitations.cc loaded_spaces.cc event_fanout.cc candidate_images.cc session_host.cc
    candidate_pictures.cc server_work.cc session_views.cc http_handlers.cc request_router.cc
    choreography_service.cc music_library.cc
  PUBLIC_DEPS odori_common odori_protocol odori_session odori_space odori_store
  PRIVATE_DEPS odori_renders odori_robot odori_playback odori_evolve odori_observe nlohmann_json::nlohmann_json OpenSSL::Crypto)

# server/app: the `odori` executable. Subcommands only wire the libraries together.
# A routine as odori play dances it, above both server/space and sim/playback (app_tests use it).
odori_library(odori_played_routine
  SOURCES played_routine.cc
  PUBLIC_DEPS odori_common odori_space odori_playback)

odori_library(odori_app_commands
  SOURCES space_commands.cc space_updates.cc observe_commands.cc observe_report.cc robot_commands.cc render_commands.cc play_commands.cc music_timing.cc compose_commands.cc serve_commands.cc session_commands.cc picture_options.cc robot_files.cc space_access.cc joint_settings.cc progress.cc data_paths.cc
  PUBLIC_DEPS odori_common CLI11::CLI11
  PRIVATE_DEPS odori_played_routine odori_space odori_robot odori_renders odori_playback odori_net odori_service odori_session odori_evolve odori_learn odori_observe nlohmann_json::nlohmann_json)
target_compile_definitions(odori_app_commands PRIVATE ODORI_SOURCE_DATA_DIR="${ODORI_SOURCE_DATA_DIR}")

add_executable(odori main.cc)
target_link_libraries(odori PRIVATE odori_app_commands odori_cli_commands)
odori_target_defaults(odori)
install(TARGETS odori RUNTIME DESTINATION bin)
install(DIRECTORY ${ODORI_SOURCE_DATA_DIR}/ DESTINATION share/odori)

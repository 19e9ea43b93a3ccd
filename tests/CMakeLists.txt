# One test binary per library keeps link time low on small machines; each *_test.cc is one unit.
include(GoogleTest)

function(odori_test_binary name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE ODORI_TEST_DATA_DIR="${ODORI_SOURCE_DATA_DIR}")
  odori_target_defaults(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# Material made by other people for other tools (its SOURCES.md says what and whence) is beside
# the checkout in CI, or beside the folder holding it. Unit tests that read it skip without it;
# corpus_test fails, naming where it looked.
set(ODORI_TEST_CORPUS_DIR "")
foreach(candidate ${PROJECT_SOURCE_DIR}/../shared/corpus ${PROJECT_SOURCE_DIR}/../../shared/corpus)
  if(NOT ODORI_TEST_CORPUS_DIR AND EXISTS ${candidate}/SOURCES.md)
    get_filename_component(ODORI_TEST_CORPUS_DIR ${candidate} ABSOLUTE)
  endif()
endforeach()

odori_test_binary(robot_tests
  SOURCES sim/robot/urdf_loader_test.cc sim/robot/kinematics_test.cc sim/robot/coupling_limits_test.cc
    sim/robot/inverse_kinematics_test.cc sim/robot/mesh_file_test.cc sim/robot/urdf_meshes_test.cc
    sim/robot/ros_nao_test.cc
  DEPS odori_robot)
target_compile_definitions(robot_tests PRIVATE ODORI_TEST_CORPUS_DIR="${ODORI_TEST_CORPUS_DIR}")

odori_test_binary(sim_tests
  SOURCES sim/physics/physics_world_test.cc sim/motion/trajectory_planner_test.cc
    sim/motion/dance_rhythm_test.cc sim/balance/balance_test.cc sim/playback/playback_test.cc
  DEPS odori_physics odori_balance odori_motion odori_playback)

odori_test_binary(space_tests
  SOURCES
    server/space/dance_space_test.cc server/space/near_duplicate_index_test.cc
    server/space/imagination_test.cc server/space/demonstration_test.cc
    server/space/learning_test.cc server/space/routine_export_test.cc
    server/space/space_json_test.cc server/space/sqlite_store_test.cc
    server/space/choregraphe_curve_test.cc server/space/choregraphe_behavior_test.cc
    server/space/choregraphe_export_test.cc
  DEPS odori_space nlohmann_json::nlohmann_json SQLite::SQLite3)

odori_test_binary(session_tests
  SOURCES server/session/session_test.cc server/session/session_engine_test.cc
    server/session/semi_interactive_test.cc server/session/routine_rounds_test.cc
    server/session/session_journal_test.cc server/session/panel_agreement_test.cc
    server/session/score_sheet_test.cc server/session/machine_trust_test.cc
    server/session/session_export_test.cc
    server/store/commit_queue_test.cc
    server/service/tokens_test.cc server/service/routine_showcase_test.cc
    server/service/invitations_test.cc server/service/loaded_spaces_test.cc server/service/session_host_test.cc
    server/learn/learn_test.cc server/evolve/score_network_test.cc
    server/evolve/posture_features_test.cc server/evolve/balance_screen_test.cc
    server/evolve/network_scorer_test.cc
  DEPS odori_session odori_space odori_store odori_service odori_learn odori_evolve nlohmann_json::nlohmann_json
    SQLite::SQLite3)

# A routine as odori play dances it, exported, read back and danced again (real Bullet).
odori_test_binary(app_tests
  SOURCES server/app/played_routine_test.cc
  DEPS odori_played_routine odori_space odori_playback)

# The server as clients meet it: a real `odori serve` on loopback, spoken to by an independent
# client (Debian's python3-websockets and python3-jsonschema).
add_test(NAME server_conformance_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/server/conformance_test.py
    $<TARGET_FILE:odori> ${PROJECT_SOURCE_DIR})
set_tests_properties(server_conformance_test PROPERTIES TIMEOUT 1200)

odori_test_binary(client_tests
  SOURCES clients/simulated_evaluator_test.cc
  DEPS odori_bots odori_client)

# `odori client` and `odori bots` against a real server.
add_test(NAME cli_client_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/clients/cli_test.py $<TARGET_FILE:odori>)
set_tests_properties(cli_client_test PROPERTIES TIMEOUT 900)

# The web client in a real browser (Debian's Chromium, driven by playwright-core from npm,
# installed by scripts/bootstrap.sh) against a real server; screenshots land in artefacts/web.
add_test(NAME web_e2e_test
  COMMAND node ${CMAKE_CURRENT_SOURCE_DIR}/web/e2e.mjs $<TARGET_FILE:odori> ${PROJECT_SOURCE_DIR}
    ${CMAKE_BINARY_DIR}/artefacts/web)
# Alone: its browser waits must not compete with the fuzzers and render workers for two cores.
set_tests_properties(web_e2e_test PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

odori_test_binary(observe_tests
  SOURCES server/observe/audio_test.cc server/observe/beat_tracker_test.cc
    server/observe/bvh_test.cc server/observe/keyposes_test.cc
    server/observe/motion_beats_test.cc server/observe/rhythm_test.cc
    server/observe/leg_tasks_test.cc server/observe/leg_retarget_test.cc
    server/observe/retarget_test.cc server/observe/skeleton_map_test.cc
    server/observe/observation_test.cc
  DEPS odori_observe odori_robot odori_space odori_balance)

odori_test_binary(protocol_tests
  SOURCES protocol/codec_test.cc protocol/plain_score_frame_test.cc common/json_writer_test.cc
  DEPS odori_protocol nlohmann_json::nlohmann_json)
target_compile_definitions(protocol_tests PRIVATE ODORI_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# The JSON Schemas checked against what the codec writes, by an independent validator.
add_executable(protocol_samples protocol/protocol_samples.cc)
target_link_libraries(protocol_samples PRIVATE odori_protocol)
target_include_directories(protocol_samples PRIVATE ${PROJECT_SOURCE_DIR})
odori_target_defaults(protocol_samples)
add_test(NAME protocol_schema_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/protocol/schema_test.py
    $<TARGET_FILE:protocol_samples> ${PROJECT_SOURCE_DIR})

# The video test reads MP4 files back with OpenCV's player.
find_package(OpenCV 4 REQUIRED COMPONENTS core videoio)
odori_test_binary(renders_tests
  SOURCES renders/renderer_test.cc renders/render_service_test.cc renders/routine_render_test.cc
    renders/render_process_test.cc renders/mesh_render_test.cc renders/media_file_test.cc
  DEPS odori_renders ${OpenCV_LIBS})
target_include_directories(renders_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# libFuzzer targets (clang, AddressSanitizer + UBSan) run a fixed number of inputs from a fixed
# seed in the sanitizer build, starting from their corpus of seeds and past crashes.
if(ODORI_SANITIZE MATCHES "address")
  set(fuzz_run ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run.sh)
  add_test(NAME fuzz_targets_build COMMAND bash ${fuzz_run} build ${CMAKE_BINARY_DIR}/fuzz)
  set_tests_properties(fuzz_targets_build PROPERTIES FIXTURES_SETUP fuzz_targets TIMEOUT 900)
  # Runs sized to take well under a minute each here.
  foreach(target_runs codec:100000 bvh:200000 urdf:30000 demonstration:100000 space_json:30000)
    string(REPLACE ":" ";" pair ${target_runs})
    list(GET pair 0 target)
    list(GET pair 1 runs)
    add_test(NAME ${target}_fuzz
      COMMAND bash ${fuzz_run} ${CMAKE_BINARY_DIR}/fuzz ${target}_fuzz ${runs})
    set_tests_properties(${target}_fuzz PROPERTIES FIXTURES_REQUIRED fuzz_targets TIMEOUT 900)
  endforeach()
endif()

# The command line as a user meets it: the real binary, real files.
add_test(NAME cli_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/cli_test.sh $<TARGET_FILE:odori> ${ODORI_SOURCE_DATA_DIR})

# Journals an earlier build wrote replay to the digests they recorded, and are served again.
add_test(NAME recorded_journals_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/recorded_journals_test.sh $<TARGET_FILE:odori>)
set_tests_properties(recorded_journals_test PROPERTIES TIMEOUT 600)

# `odori observe` on synthetic material (a dancer and its music, written by the tool below).
add_executable(make_observation_material server/observe/make_observation_material.cc)
target_link_libraries(make_observation_material PRIVATE odori_observe)
target_include_directories(make_observation_material PRIVATE ${PROJECT_SOURCE_DIR})
odori_target_defaults(make_observation_material)
add_test(NAME observe_cli_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/observe_test.sh $<TARGET_FILE:odori>
    $<TARGET_FILE:make_observation_material> ${ODORI_SOURCE_DATA_DIR})
set_tests_properties(observe_cli_test PROPERTIES TIMEOUT 600)

# Every file of the shared corpus (files other people made for other tools, beside the checkout
# as ../shared/corpus, or $ODORI_CORPUS) through the command a user would run.
add_test(NAME corpus_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/app/corpus_test.py $<TARGET_FILE:odori>
    ${PROJECT_SOURCE_DIR} "${ODORI_TEST_CORPUS_DIR}")
set_tests_properties(corpus_test PROPERTIES TIMEOUT 1200)

# The layer under each WebSocket connection, on real loopback sockets.
find_package(Boost 1.81 REQUIRED)
odori_test_binary(net_tests
  SOURCES server/net/coalescing_stream_test.cc server/net/byte_range_test.cc
  DEPS odori_net Boost::headers Threads::Threads)

# Benchmarks print what they measured and the target it is held against (in each label).
function(odori_bench name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE odori_space odori_renders odori_playback odori_observe
                                        benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE ODORI_BENCH_DATA_DIR="${ODORI_SOURCE_DATA_DIR}")
  odori_target_defaults(${name})
endfunction()

odori_bench(imagination_bench)
odori_bench(store_bench)
odori_bench(render_bench)
odori_bench(playback_bench)
odori_bench(observe_bench)
odori_bench(choregraphe_bench)

# The server against a bare Beast echo server; it drives the real `odori` binary.
find_package(Boost 1.81 REQUIRED)
add_executable(server_bench server_bench.cc)
target_link_libraries(server_bench PRIVATE Boost::headers nlohmann_json::nlohmann_json
                                           Threads::Threads)
target_include_directories(server_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(server_bench PRIVATE ODORI_BENCH_ODORI="$<TARGET_FILE:odori>")
add_dependencies(server_bench odori)
odori_target_defaults(server_bench)

# Human ratings needed with and without the machine evaluator: simulated evaluators over the
# protocol against the real `odori serve`.
add_executable(human_load_bench human_load_bench.cc)
target_link_libraries(human_load_bench PRIVATE odori_bots odori_client odori_space odori_session
                                               nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(human_load_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(human_load_bench PRIVATE ODORI_BENCH_ODORI="$<TARGET_FILE:odori>")
add_dependencies(human_load_bench odori)
odori_target_defaults(human_load_bench)
# A short run as a test: the calibration, both modes over the protocol, the statistics.
if(ODORI_BUILD_TESTS)
  add_test(NAME human_load_bench_short
    COMMAND human_load_bench --seeds 2 --generations 6 --longest 6 --reliability medium)
  set_tests_properties(human_load_bench_short PROPERTIES TIMEOUT 600
    PASS_REGULAR_EXPRESSION "human load \\(medium reliability, 2 seeds\\): [0-9.]+ x fewer ratings \\(95% CI [0-9.]+-[0-9.]+\\), machine trusted in [0-9]+% of generations after the third")
endif()

# Beat tracking accuracy next to aubio's aubiotrack on the same synthetic music.
add_executable(beat_accuracy_bench beat_accuracy_bench.cc)
target_link_libraries(beat_accuracy_bench PRIVATE odori_observe)
target_include_directories(beat_accuracy_bench PRIVATE ${PROJECT_SOURCE_DIR})
odori_target_defaults(beat_accuracy_bench)

# How soon a routine round is in front of an evaluator: the real `odori serve` over the protocol.
add_executable(routine_round_bench routine_round_bench.cc)
target_link_libraries(routine_round_bench PRIVATE odori_bots odori_client nlohmann_json::nlohmann_json)
target_include_directories(routine_round_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(routine_round_bench PRIVATE ODORI_BENCH_ODORI="$<TARGET_FILE:odori>")
add_dependencies(routine_round_bench odori)
odori_target_defaults(routine_round_bench)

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

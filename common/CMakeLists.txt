# Header-only vocabulary shared by every library: results for untrusted input, invariant checks.
add_library(odori_common INTERFACE)
target_include_directories(odori_common INTERFACE ${PROJECT_SOURCE_DIR})

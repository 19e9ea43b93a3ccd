# libFuzzer targets for what reads untrusted bytes: the protocol codec, and the importers of
# BVH motion capture, URDF robots, demonstrations (JSON, Webots, Choregraphe) and space exports.
# A project of its own because libFuzzer needs clang while the rest of odori builds with gcc;
# it compiles only the few sources each target reads, with AddressSanitizer and UBSan.
#   cmake -S tests/fuzz -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ && cmake --build build/fuzz
cmake_minimum_required(VERSION 3.25)
project(odori_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "libFuzzer targets need clang (-DCMAKE_CXX_COMPILER=clang++)")
endif()
set(ODORI_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)

set(FUZZ_FLAGS -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
function(odori_fuzzer name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${ODORI_ROOT})
  target_compile_options(${name} PRIVATE ${FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${FUZZ_FLAGS})
endfunction()
# Sources several targets read, compiled once for all of them.
function(odori_fuzz_objects name)
  add_library(${name} OBJECT ${ARGN})
  target_include_directories(${name} PRIVATE ${ODORI_ROOT})
  target_compile_options(${name} PRIVATE ${FUZZ_FLAGS})
endfunction()

odori_fuzzer(codec_fuzz codec_fuzz.cc ${ODORI_ROOT}/protocol/codec.cc
  ${ODORI_ROOT}/protocol/plain_score_frame.cc)
target_link_libraries(codec_fuzz PRIVATE nlohmann_json::nlohmann_json)
odori_fuzzer(bvh_fuzz bvh_fuzz.cc ${ODORI_ROOT}/server/observe/bvh.cc
  ${ODORI_ROOT}/server/observe/skeleton_map.cc ${ODORI_ROOT}/server/observe/skeleton_names.cc
  ${ODORI_ROOT}/server/observe/skeleton_topology.cc)
target_link_libraries(bvh_fuzz PRIVATE Eigen3::Eigen)

# The importers of files people bring: URDF robots, demonstrations, space exports.
find_package(urdfdom REQUIRED)
find_package(console_bridge REQUIRED)
find_package(assimp 5.2 REQUIRED)
set(ROBOT_LIBS Eigen3::Eigen urdfdom::urdfdom_model console_bridge::console_bridge
  nlohmann_json::nlohmann_json assimp::assimp)
odori_fuzz_objects(fuzz_robot ${ODORI_ROOT}/sim/robot/robot_model.cc
  ${ODORI_ROOT}/sim/robot/urdf_loader.cc ${ODORI_ROOT}/sim/robot/kinematics.cc
  ${ODORI_ROOT}/sim/robot/coupling_limits.cc ${ODORI_ROOT}/sim/robot/triangle_mesh.cc
  ${ODORI_ROOT}/sim/robot/mesh_file.cc ${ODORI_ROOT}/sim/robot/mesh_library.cc
  ${ODORI_ROOT}/sim/robot/mesh_paths.cc ${ODORI_ROOT}/sim/robot/link_appearance.cc)
target_link_libraries(fuzz_robot PRIVATE ${ROBOT_LIBS})
odori_fuzz_objects(fuzz_space ${ODORI_ROOT}/server/space/units.cc
  ${ODORI_ROOT}/server/space/element_table.cc ${ODORI_ROOT}/server/space/dance_space.cc
  ${ODORI_ROOT}/server/space/space_config.cc)
target_link_libraries(fuzz_space PRIVATE ${ROBOT_LIBS})
odori_fuzzer(urdf_fuzz urdf_fuzz.cc $<TARGET_OBJECTS:fuzz_robot>)
target_link_libraries(urdf_fuzz PRIVATE ${ROBOT_LIBS})
target_compile_definitions(urdf_fuzz PRIVATE ODORI_FUZZ_MESH_DIR="${CMAKE_CURRENT_SOURCE_DIR}/meshes")
find_package(tinyxml2 REQUIRED)
odori_fuzzer(demonstration_fuzz demonstration_fuzz.cc ${ODORI_ROOT}/server/space/demonstration.cc
  ${ODORI_ROOT}/server/space/demonstration_limits.cc ${ODORI_ROOT}/server/space/choregraphe_xml.cc
  ${ODORI_ROOT}/server/space/choregraphe_curve.cc
  ${ODORI_ROOT}/server/space/choregraphe_behavior.cc
  $<TARGET_OBJECTS:fuzz_space> $<TARGET_OBJECTS:fuzz_robot>)
target_link_libraries(demonstration_fuzz PRIVATE ${ROBOT_LIBS} tinyxml2::tinyxml2)
target_compile_definitions(demonstration_fuzz PRIVATE ODORI_DATA_DIR="${ODORI_ROOT}/data")
odori_fuzzer(space_json_fuzz space_json_fuzz.cc ${ODORI_ROOT}/server/space/space_json.cc
  $<TARGET_OBJECTS:fuzz_space> $<TARGET_OBJECTS:fuzz_robot>)
target_link_libraries(space_json_fuzz PRIVATE ${ROBOT_LIBS})

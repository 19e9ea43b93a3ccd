# server/observe: learning from observation. Motion capture (BVH) and music (libsndfile) in,
# the music's rhythm out.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)

odori_library(odori_observe
  SOURCES audio.cc beat_tracker.cc bvh.cc keyposes.cc motion_beats.cc rhythm.cc leg_tasks.cc
    leg_retarget.cc retarget.cc skeleton_map.cc skeleton_names.cc skeleton_topology.cc
    observation.cc observed_demonstration.cc
  PUBLIC_DEPS odori_common odori_robot odori_motion odori_space Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::SNDFILE)

# server/space: the memory dance space HRDES, imagination, demonstrations in, routines out, store.
odori_library(odori_space
  SOURCES
    units.cc element_table.cc dance_space.cc near_duplicate_index.cc imagination.cc
    demonstration.cc demonstration_limits.cc choregraphe_xml.cc choregraphe_curve.cc
    choregraphe_behavior.cc choregraphe_export.cc learning.cc routine_export.cc space_config.cc
    space_json.cc sqlite_store.cc robot_pose.cc
  PUBLIC_DEPS odori_common odori_robot odori_store
  PRIVATE_DEPS nlohmann_json::nlohmann_json SQLite::SQLite3 tinyxml2::tinyxml2)

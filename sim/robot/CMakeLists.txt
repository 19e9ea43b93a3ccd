# sim/robot: URDF -> kinematic tree, forward kinematics, centre of mass, joint limits.
odori_library(odori_robot
  SOURCES robot_model.cc urdf_loader.cc kinematics.cc coupling_limits.cc inverse_kinematics.cc
  PUBLIC_DEPS odori_common Eigen3::Eigen
  PRIVATE_DEPS urdfdom::urdfdom_model console_bridge::console_bridge nlohmann_json::nlohmann_json)

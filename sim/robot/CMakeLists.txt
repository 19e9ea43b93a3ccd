# sim/robot: URDF -> kinematic tree, forward kinematics, centre of mass, joint limits; mesh
# files through Assimp (only mesh_file.cc includes it).
find_package(assimp 5.2 REQUIRED)
odori_library(odori_robot
  SOURCES robot_model.cc triangle_mesh.cc mesh_file.cc mesh_library.cc mesh_paths.cc
    link_appearance.cc urdf_loader.cc kinematics.cc coupling_limits.cc inverse_kinematics.cc
  PUBLIC_DEPS odori_common Eigen3::Eigen
  PRIVATE_DEPS urdfdom::urdfdom_model console_bridge::console_bridge nlohmann_json::nlohmann_json
    assimp::assimp)

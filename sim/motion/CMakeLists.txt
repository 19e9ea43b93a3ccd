# sim/motion: keyposes to joint trajectories under joint limits (cubic interpolation,
# hierarchical B-spline layers, quintic blending) and retiming to music. No physics here.
odori_library(odori_motion
  SOURCES cubic_interpolation.cc hierarchical_bspline.cc joint_trajectory.cc trajectory_planner.cc retime.cc dance_rhythm.cc
  PUBLIC_DEPS odori_common odori_robot Eigen3::Eigen)

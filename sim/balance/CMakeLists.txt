# sim/balance: support polygons, stances on flat ground, centre of mass and ZMP, and the static
# and dynamic (ZMP) compensation of postures and trajectories. Pure kinematics: no Bullet.
odori_library(odori_balance
  SOURCES support.cc leg_ik.cc compensation.cc
  PUBLIC_DEPS odori_common odori_robot odori_motion Eigen3::Eigen)

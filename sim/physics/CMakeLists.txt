# sim/physics: the robot as a Bullet btMultiBody on a ground plane. The only folder that
# includes Bullet. Debian ships float and double builds; odori links the double one
# (-float64 libraries, BT_USE_DOUBLE_PRECISION) found through CMake's FindBullet module.
foreach(part DYNAMICS:BulletDynamics COLLISION:BulletCollision MATH:LinearMath SOFTBODY:BulletSoftBody)
  string(REPLACE ":" ";" part "${part}")
  list(GET part 0 var)
  list(GET part 1 lib)
  find_library(BULLET_${var}_LIBRARY NAMES ${lib}-float64)
endforeach()
find_package(Bullet REQUIRED MODULE)

odori_library(odori_physics
  SOURCES physics_world.cc
  PUBLIC_DEPS odori_common odori_robot Eigen3::Eigen
  PRIVATE_DEPS ${BULLET_LIBRARIES})
target_include_directories(odori_physics SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
target_compile_definitions(odori_physics PRIVATE BT_USE_DOUBLE_PRECISION)

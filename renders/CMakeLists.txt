# renders/: off-screen rendering of postures (OSMesa, llvmpipe) and images (OpenCV).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)

odori_library(odori_renders
  SOURCES mesh.cc scene.cc gl_context.cc renderer.cc image_io.cc posture_render.cc
  PUBLIC_DEPS odori_common odori_robot Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::OSMESA ${OpenCV_LIBS})
target_include_directories(odori_renders SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

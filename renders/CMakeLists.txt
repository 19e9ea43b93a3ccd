# renders/: off-screen rendering of postures (OSMesa, llvmpipe) and images (OpenCV).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
pkg_check_modules(WEBPMUX REQUIRED IMPORTED_TARGET libwebpmux)

odori_library(odori_renders
  SOURCES mesh.cc scene.cc gl_context.cc renderer.cc image_io.cc png_encoder.cc posture_render.cc render_service.cc
    video_writer.cc routine_render.cc chart.cc
  PUBLIC_DEPS odori_common odori_robot Eigen3::Eigen Threads::Threads
  PRIVATE_DEPS PkgConfig::OSMESA ${OpenCV_LIBS} PkgConfig::LIBDEFLATE PkgConfig::WEBPMUX)
target_include_directories(odori_renders SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

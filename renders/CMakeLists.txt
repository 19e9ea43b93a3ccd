# renders/: off-screen rendering of postures (OSMesa, llvmpipe) and images (OpenCV).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
pkg_check_modules(WEBPMUX REQUIRED IMPORTED_TARGET libwebpmux)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET
  libavformat libavcodec libavutil libswscale libswresample)

# The drawing itself (a GL context, the scene, the passes) and the worker protocol: all that the
# render worker program needs.
odori_library(odori_render_core
  SOURCES mesh.cc scene.cc gl_context.cc renderer.cc render_wire.cc
  PUBLIC_DEPS odori_common odori_robot Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::OSMESA)

# The render worker: one GL context in a process of its own (see render_process.h). The service
# knows where this build puts it; a program finds it beside itself once installed.
add_executable(odori-render-worker render_worker_main.cc)
target_link_libraries(odori-render-worker PRIVATE odori_render_core)
odori_target_defaults(odori-render-worker)

odori_library(odori_renders
  SOURCES image_io.cc png_encoder.cc posture_render.cc render_service.cc render_process.cc
    video_writer.cc media_file.cc routine_render.cc chart.cc
  PUBLIC_DEPS odori_render_core odori_common odori_robot Eigen3::Eigen Threads::Threads
  PRIVATE_DEPS ${OpenCV_LIBS} PkgConfig::LIBDEFLATE PkgConfig::WEBPMUX PkgConfig::FFMPEG)
# Whatever links the service gets a worker program of the same build.
add_dependencies(odori_renders odori-render-worker)
target_compile_definitions(odori_renders PRIVATE
  ODORI_RENDER_WORKER_BUILD_PATH="$<TARGET_FILE:odori-render-worker>")
target_include_directories(odori_renders SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})


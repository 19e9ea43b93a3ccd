#pragma once

namespace odori::renders {

/// How the robot's edges are smoothed: 4x multisampling inside the robot's screen rectangle
/// only, or not at all. The floor's grid is antialiased by its shader either way.
enum class Antialiasing { kNone, kMsaa4 };

/// Picture settings. Sizes from 16 to 4096 pixels a side (the CLI allows 256x256 to 1920x1080).
struct RenderSettings {
  int width = 640;
  int height = 480;
  Antialiasing antialiasing = Antialiasing::kMsaa4;
  bool shadow = true;   ///< contact shadow of the key light on the floor
  bool floor = true;    ///< the floor with its grid
  bool shading = true;  ///< lighting; off draws flat colours (the benchmarks' bare baseline)
};

}  // namespace odori::renders

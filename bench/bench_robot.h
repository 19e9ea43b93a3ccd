#pragma once

#include <cstdlib>
#include <string>

#include "sim/robot/urdf_loader.h"

namespace odori::bench {

/// odori's NAO model, loaded once per benchmark program (aborts if the bundled URDF is broken).
inline const robot::RobotModel& Nao() {
  static const robot::RobotModel model = [] {
    auto loaded = robot::LoadUrdfFile(std::string(ODORI_BENCH_DATA_DIR) + "/robots/nao/nao.urdf");
    if (!loaded.ok()) std::abort();
    return std::move(loaded->model);
  }();
  return model;
}

}  // namespace odori::bench

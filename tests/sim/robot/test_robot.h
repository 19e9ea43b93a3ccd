#pragma once

#include <gtest/gtest.h>

#include <string>

#include "sim/robot/urdf_loader.h"

namespace odori::robot::testing {

inline std::string NaoUrdfPath() {
  return std::string(ODORI_TEST_DATA_DIR) + "/robots/nao/nao.urdf";
}

/// odori's NAO model, loaded once per test binary.
inline const RobotModel& Nao() {
  static const RobotModel model = [] {
    auto loaded = LoadUrdfFile(NaoUrdfPath());
    if (!loaded.ok()) ADD_FAILURE() << loaded.error().ToString();
    return std::move(loaded.value().model);
  }();
  return model;
}

}  // namespace odori::robot::testing

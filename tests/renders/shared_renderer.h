#pragma once

// One renderer (one OSMesa context) for every test of the binary that draws in this process:
// contexts are costly to make, and the tests never draw at once.

#include <gtest/gtest.h>

#include <memory>

#include "renders/renderer.h"

namespace odori::renders::testing {

inline Renderer& SharedRenderer() {
  static std::unique_ptr<Renderer> renderer = [] {
    auto r = Renderer::Create();
    EXPECT_TRUE(r.ok()) << r.error().ToString();
    return std::move(*r);
  }();
  return *renderer;
}

}  // namespace odori::renders::testing

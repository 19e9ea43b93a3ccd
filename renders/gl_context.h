#pragma once

#include <memory>

#include "common/result.h"

namespace odori::renders {

/// An off-screen OpenGL 3.3+ core context (OSMesa, llvmpipe), current on the thread that made it.
/// One per thread: a context is bound to its creating thread for its whole life. The only type
/// that sees OSMesa.
class GlContext {
 public:
  /// Creates the context and makes it current. Error if Mesa cannot provide a 3.3 core profile.
  static Result<std::unique_ptr<GlContext>> Create();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  /// Makes this context current on the calling thread again.
  void MakeCurrent();

 private:
  struct Impl;
  explicit GlContext(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace odori::renders

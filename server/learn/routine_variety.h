#pragma once

#include <functional>
#include <span>

#include "server/learn/sarsa.h"

namespace odori::learn {

/// How much a routine varies: reported beside its rewards, never part of them.
struct RoutineVariety {
  int postures = 0;        ///< in the routine, the start included
  int distinct = 0;        ///< different postures
  int repeats = 0;         ///< steps onto a posture the routine danced before
  double move_mean = 0;    ///< mean size of its moves (as `move_size` measures them)
  double move_spread = 0;  ///< their standard deviation: do moves differ, or all look alike?
};

/// The size of a move from one posture to another (>= 0).
using MoveSize = std::function<double(PostureKey from, PostureKey to)>;

/// The variety of a routine of postures; moves measured by `move_size` (none: 0).
RoutineVariety MeasureVariety(std::span<const PostureKey> routine, const MoveSize& move_size = {});

}  // namespace odori::learn

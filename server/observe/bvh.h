#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "common/result.h"

namespace odori::observe {

/// A BVH channel: a translation or a rotation (degrees in the file) about one axis.
enum class Channel { kXposition, kYposition, kZposition, kXrotation, kYrotation, kZrotation };

/// One joint of a BVH skeleton (End Sites included, with no channels).
struct BvhJoint {
  /// The rest of its JOINT or ROOT line, words joined by one space ("Bip01 L Thigh");
  /// "<parent>_end" for an End Site.
  std::string name;
  int parent = -1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< from the parent, file units
  std::vector<Channel> channels;
  int first_channel = 0;  ///< column of its first channel in a frame
  bool end_site = false;
};

/// A motion capture: the skeleton and one row of channel values per frame.
struct BvhMotion {
  std::vector<BvhJoint> joints;  ///< parents before children, in file order
  double frame_time = 0.0;       ///< s
  Eigen::MatrixXd frames;        ///< frames x channels, file units and degrees
  [[nodiscard]] int channels() const { return static_cast<int>(frames.cols()); }
  [[nodiscard]] double duration() const {
    return frames.rows() > 1 ? frame_time * static_cast<double>(frames.rows() - 1) : 0.0;
  }
  /// Index of a joint by name, or -1.
  [[nodiscard]] int Find(std::string_view name) const;
};

/// Reads BVH text (any skeleton, any channel order). Errors name `source`, the line and what is
/// wrong: a missing HIERARCHY, ROOT or MOTION section, unbalanced braces, an unknown channel or
/// a channel count that does not match its names, a frame count or frame time that is not a
/// positive number, a frame with the wrong number of values, a value that is not a number, or
/// fewer frames than announced.
Result<BvhMotion> ParseBvh(std::string_view text, std::string_view source);
Result<BvhMotion> LoadBvh(const std::filesystem::path& path);

/// World pose of every joint at a frame: each joint's channels applied in file order (rotations
/// composed intrinsically, as BVH means them) after its offset.
std::vector<Eigen::Isometry3d> JointPoses(const BvhMotion& motion, Eigen::Index frame);

/// World pose of every joint in the rest pose (every channel 0): the offsets alone.
std::vector<Eigen::Isometry3d> RestPoses(const BvhMotion& motion);

}  // namespace odori::observe

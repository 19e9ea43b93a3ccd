#include "server/observe/retarget.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "sim/robot/inverse_kinematics.h"

namespace odori::observe {
namespace {

// One chain of NAO joints that should make NAO's bones point along the dancer's.
struct Chain {
  std::vector<int> q;  // q indices
  struct Bone {
    Bone(int link_index, Eigen::Vector3d local_axis, int from_joint, int to_joint)
        : link(link_index), axis(std::move(local_axis)), from(from_joint), to(to_joint) {}
    int link = -1;  // NAO link whose local axis is the bone
    Eigen::Vector3d axis;
    int from = -1, to = -1;  // capture joints
    std::vector<int> path;   // joints from the root down to the link
  };
  std::vector<Bone> bones;
};

int Q(const robot::RobotModel& nao, const char* joint) {
  return nao.FindPosition(joint).value_or(-1);
}
int Link(const robot::RobotModel& nao, const char* link) { return nao.FindLink(link).value_or(-1); }

// Closed-form angles for chain c (0, 1: left, right arm; 2, 3: left, right leg) from its two
// bone directions in the torso frame, clamped to the limits. NAO's arm at zero points along x:
// upper arm = Ry(pitch) Rz(roll) x, forearm in the upper arm's frame = Rx(yaw) Rz(roll) x. Its
// leg points down: thigh = Rx(roll) Ry(pitch) (-z), shin in the thigh's frame = Ry(knee) (-z).
void InitialAngles(const robot::RobotModel& nao, std::size_t c,
                   const std::vector<Eigen::Vector3d>& d, Eigen::VectorXd* q) {
  auto set = [&](const std::string& joint, double value) {
    const int i = Q(nao, joint.c_str());
    const robot::Joint& j = nao.joints()[nao.position_joints()[i]];
    (*q)[i] = std::clamp(value, j.lower, j.upper);
  };
  const bool left = c % 2 == 0;
  const std::string s = left ? "L" : "R";
  if (c < 2) {
    const Eigen::Vector3d& u = d[0];
    const double roll = std::asin(std::clamp(u.y(), -1.0, 1.0));
    const double pitch = std::atan2(-u.z(), u.x());
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()))
                                  .toRotationMatrix();
    const Eigen::Vector3d f = R.transpose() * d[1];
    const double bend = std::acos(std::clamp(f.x(), -1.0, 1.0));
    set(s + "ShoulderPitch", pitch);
    set(s + "ShoulderRoll", roll);
    set(s + "ElbowRoll", left ? -bend : bend);
    // A straight arm leaves the elbow's yaw open: keep the last one.
    if (std::sin(bend) > 1e-3)
      set(s + "ElbowYaw", left ? std::atan2(-f.z(), -f.y()) : std::atan2(f.z(), f.y()));
  } else {
    const Eigen::Vector3d& t = d[0];
    const double pitch = std::asin(std::clamp(-t.x(), -1.0, 1.0));
    const double roll = std::atan2(t.y(), -t.z());
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
                                  .toRotationMatrix();
    const Eigen::Vector3d shin = R.transpose() * d[1];
    set(s + "HipRoll", roll);
    set(s + "HipPitch", pitch);
    set(s + "KneePitch", std::atan2(-shin.x(), -shin.z()));
  }
}

}  // namespace

std::vector<Eigen::VectorXd> Retarget(const BvhMotion& motion, const SkeletonMap& map,
                                      const robot::RobotModel& nao,
                                      const robot::CouplingLimits& couplings,
                                      RetargetReport* report) {
  auto j = [&](const std::string& name) { return motion.Find(name); };
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), down = -Eigen::Vector3d::UnitZ();
  std::vector<Chain> chains = {
      {{Q(nao, "LShoulderPitch"), Q(nao, "LShoulderRoll"), Q(nao, "LElbowYaw"),
        Q(nao, "LElbowRoll")},
       {{Link(nao, "LBicep"), x, j(map.left_upper_arm), j(map.left_forearm)},
        {Link(nao, "LForeArm"), x, j(map.left_forearm), j(map.left_hand)}}},
      {{Q(nao, "RShoulderPitch"), Q(nao, "RShoulderRoll"), Q(nao, "RElbowYaw"),
        Q(nao, "RElbowRoll")},
       {{Link(nao, "RBicep"), x, j(map.right_upper_arm), j(map.right_forearm)},
        {Link(nao, "RForeArm"), x, j(map.right_forearm), j(map.right_hand)}}},
      {{Q(nao, "LHipRoll"), Q(nao, "LHipPitch"), Q(nao, "LKneePitch")},
       {{Link(nao, "LThigh"), down, j(map.left_thigh), j(map.left_shin)},
        {Link(nao, "LTibia"), down, j(map.left_shin), j(map.left_foot)}}},
      {{Q(nao, "RHipRoll"), Q(nao, "RHipPitch"), Q(nao, "RKneePitch")},
       {{Link(nao, "RThigh"), down, j(map.right_thigh), j(map.right_shin)},
        {Link(nao, "RTibia"), down, j(map.right_shin), j(map.right_foot)}}},
  };
  auto limits = [&](int i) -> std::pair<double, double> {
    const robot::Joint& jt = nao.joints()[nao.position_joints()[i]];
    return {jt.lower, jt.upper};
  };
  for (Chain& chain : chains)
    for (Chain::Bone& b : chain.bones) b.path = robot::PathFromRoot(nao, b.link);
  Eigen::VectorXd q = nao.ZeroConfiguration();
  nao.ClampToLimits(&q);
  std::vector<Eigen::VectorXd> out;
  const int hips = j(map.hips), neck = j(map.neck), head = j(map.head),
            lthigh = j(map.left_thigh), rthigh = j(map.right_thigh);
  auto body_frame = [&](const std::vector<Eigen::Isometry3d>& poses) {
    auto at = [&](int joint) { return poses[static_cast<std::size_t>(joint)].translation(); };
    return BodyFrame(at(hips), at(neck), at(lthigh), at(rthigh));
  };
  // The face's direction in the head's frame, from the reference pose (where the figure stands
  // facing forward; at rest every joint frame is the world's).
  const auto reference = ReferencePoses(motion, map);
  const Eigen::Vector3d face_in_head =
      reference[static_cast<std::size_t>(head)].linear().transpose() * body_frame(reference).col(0);
  const int head_yaw = Q(nao, "HeadYaw"), head_pitch = Q(nao, "HeadPitch");
  const std::vector<int> head_path = robot::PathFromRoot(nao, Link(nao, "Head"));
  for (Eigen::Index f = 0; f < motion.frames.rows(); ++f) {
    const auto poses = JointPoses(motion, f);
    auto at = [&](int joint) { return poses[static_cast<std::size_t>(joint)].translation(); };
    const Eigen::Matrix3d R_WB = body_frame(poses);
    // Head: yaw then pitch (NAO's order) to look along the face.
    const Eigen::Vector3d face =
        R_WB.transpose() * (poses[static_cast<std::size_t>(head)].linear() * face_in_head);
    q[head_yaw] =
        std::clamp(std::atan2(face.y(), face.x()), limits(head_yaw).first, limits(head_yaw).second);
    q[head_pitch] = std::clamp(std::atan2(-face.z(), std::hypot(face.x(), face.y())),
                               limits(head_pitch).first, limits(head_pitch).second);
    if (report)
      for (int i : {head_yaw, head_pitch}) {
        const auto [lo, hi] = limits(i);
        if (q[i] <= lo + 1e-9 || q[i] >= hi - 1e-9)
          ++report->frames_at_limit[nao.joints()[nao.position_joints()[i]].name];
      }
    for (std::size_t k = 0; k < chains.size(); ++k) {
      const Chain& chain = chains[k];
      std::vector<Eigen::Vector3d> target;
      for (const Chain::Bone& b : chain.bones)
        target.push_back(R_WB.transpose() * (at(b.to) - at(b.from)).normalized());
      // Start from the closed-form angles (the limits can trap a local search started from the
      // previous frame), then refine numerically against NAO's own kinematics.
      InitialAngles(nao, k, target, &q);
      const auto n = static_cast<Eigen::Index>(chain.q.size());
      auto residual = [&](const Eigen::VectorXd& config) {
        Eigen::VectorXd r(3 * static_cast<Eigen::Index>(chain.bones.size()));
        for (std::size_t b = 0; b < chain.bones.size(); ++b)
          r.segment<3>(3 * static_cast<Eigen::Index>(b)) =
              robot::PoseAlongPath(nao, chain.bones[b].path, config).linear() *
                  chain.bones[b].axis -
              target[b];
        return r;
      };
      // Gauss-Newton within the limits; the closed form is exact when no limit binds.
      for (int it = 0; it < 20; ++it) {
        const Eigen::VectorXd r = residual(q);
        if (r.norm() < 1e-9) break;
        Eigen::MatrixXd J(r.size(), n);
        for (Eigen::Index c = 0; c < n; ++c) {
          Eigen::VectorXd plus = q, minus = q;
          plus[chain.q[static_cast<std::size_t>(c)]] += 1e-6;
          minus[chain.q[static_cast<std::size_t>(c)]] -= 1e-6;
          J.col(c) = (residual(plus) - residual(minus)) / 2e-6;
        }
        Eigen::MatrixXd normal = J.transpose() * J;
        normal.diagonal().array() += 1e-4;
        const Eigen::VectorXd step = normal.ldlt().solve(-J.transpose() * r);
        double moved = 0.0;  // after clamping: a step into a limit moves nothing
        for (Eigen::Index c = 0; c < n; ++c) {
          const int i = chain.q[static_cast<std::size_t>(c)];
          const double before = q[i];
          q[i] = std::clamp(q[i] + step[c], limits(i).first, limits(i).second);
          moved = std::max(moved, std::abs(q[i] - before));
        }
        if (moved < 1e-7) break;
      }
      if (report) {
        const Eigen::VectorXd r = residual(q);
        for (std::size_t b = 0; b < chain.bones.size(); ++b) {
          const Eigen::Vector3d d = r.segment<3>(3 * static_cast<Eigen::Index>(b)) + target[b];
          const double angle = std::acos(std::clamp(d.normalized().dot(target[b]), -1.0, 1.0));
          const std::string& name = nao.links()[static_cast<std::size_t>(chain.bones[b].link)].name;
          report->worst_bone_error[name] = std::max(report->worst_bone_error[name], angle);
        }
        for (int i : chain.q) {
          const auto [lo, hi] = limits(i);
          if (q[i] <= lo + 1e-9 || q[i] >= hi - 1e-9)
            ++report->frames_at_limit[nao.joints()[nao.position_joints()[i]].name];
        }
      }
    }
    // Feet parallel to the torso: the ankles undo the hips and knees.
    for (const char* side : {"L", "R"}) {
      const std::string s(side);
      const int pitch = Q(nao, (s + "AnklePitch").c_str()),
                roll = Q(nao, (s + "AnkleRoll").c_str());
      q[pitch] =
          std::clamp(-(q[Q(nao, (s + "HipPitch").c_str())] + q[Q(nao, (s + "KneePitch").c_str())]),
                     limits(pitch).first, limits(pitch).second);
      q[roll] =
          std::clamp(-q[Q(nao, (s + "HipRoll").c_str())], limits(roll).first, limits(roll).second);
    }
    for (const robot::CouplingViolation& v : couplings.Clamp(nao, &q))
      if (report) ++report->frames_coupled[v.driven];
    if (report) {
      const Eigen::Vector3d looks = robot::PoseAlongPath(nao, head_path, q).linear().col(0);
      double& worst = report->worst_bone_error["Head"];
      worst = std::max(worst, std::acos(std::clamp(looks.dot(face), -1.0, 1.0)));
    }
    nao.ApplyMimic(&q);
    out.push_back(q);
  }
  return out;
}

}  // namespace odori::observe

// The NAO URDF that ROS users load (ros-naoqi/nao_robot, in the shared corpus beside the
// checkout) has the kinematics of odori's own NAO, with its meshes absent.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "sim/robot/kinematics.h"
#include "sim/robot/urdf_loader.h"
#include "tests/sim/robot/test_robot.h"

namespace odori::robot {
namespace {

using ::testing::HasSubstr;
using testing::Nao;

// Where the corpus file is, or empty when this checkout has none beside it.
std::filesystem::path RosNaoPath() {
  const std::filesystem::path corpus = ODORI_TEST_CORPUS_DIR;
  if (corpus.empty()) return {};
  const std::filesystem::path path = corpus / "robots" / "nao_ros_v50.urdf";
  return std::filesystem::exists(path) ? path : std::filesystem::path{};
}

const LoadedRobot& RosNao() {
  static const LoadedRobot loaded = [] {
    UrdfOptions options;
    options.ros_package_path = false;  // the meshes are absent, whatever this machine has
    auto r = LoadUrdfFile(RosNaoPath(), options);
    if (!r.ok()) ADD_FAILURE() << r.error().ToString();
    return std::move(r.value());
  }();
  return loaded;
}

#define SKIP_WITHOUT_CORPUS() \
  if (RosNaoPath().empty())   \
  GTEST_SKIP() << "the shared corpus (robots/nao_ros_v50.urdf) is not beside this checkout"

// The same configuration on both models: every joint odori's NAO has, by name.
Eigen::VectorXd SameConfiguration(const RobotModel& model, const RobotModel& from,
                                  const Eigen::VectorXd& q_from) {
  std::vector<std::pair<std::string, double>> values;
  for (int i = 0; i < from.num_positions(); ++i) {
    const Joint& j = from.joints()[from.position_joints()[i]];
    if (!j.mimic) values.emplace_back(j.name, q_from[i]);
  }
  auto q = model.ConfigurationFrom(values);
  EXPECT_TRUE(q.ok()) << q.error().ToString();
  return *q;
}

TEST(RosNaoTest, LoadsWithEveryMeshMissingAndASkeletonToDraw) {
  SKIP_WITHOUT_CORPUS();
  const LoadedRobot& ros = RosNao();
  EXPECT_EQ(ros.model.name(), "NaoH25V50");
  EXPECT_EQ(ros.meshes.not_found, ros.meshes.files);
  EXPECT_GT(ros.meshes.files, 70);
  EXPECT_EQ(ros.meshes.missing_packages, std::set<std::string>{"nao_meshes"});
  EXPECT_GT(ros.meshes.links_as_skeleton, 30);
  ASSERT_EQ(ros.warnings.size(), 1u) << "one summary line, not one a mesh";
  EXPECT_THAT(ros.warnings[0],
              HasSubstr(std::to_string(ros.meshes.files) + " of " +
                        std::to_string(ros.meshes.files) + " mesh files not found"));
  int drawn = 0;
  for (const Link& link : ros.model.links()) drawn += static_cast<int>(link.drawn.size());
  EXPECT_GT(drawn, 50);
}

TEST(RosNaoTest, MassAndSolesMatchOdorisNao) {
  SKIP_WITHOUT_CORPUS();
  const RobotModel& ros = RosNao().model;
  EXPECT_NEAR(ros.total_mass(), 5.305, 1e-3);
  EXPECT_NEAR(Nao().total_mass(), 5.305, 1e-3);
  for (const char* joint : {"HeadYaw", "LShoulderPitch", "LElbowRoll", "LHand", "RHipYawPitch",
                            "LAnklePitch", "RAnkleRoll"}) {
    ASSERT_TRUE(ros.FindJoint(joint)) << joint;
    const Joint& a = ros.joints()[*ros.FindJoint(joint)];
    const Joint& b = Nao().joints()[*Nao().FindJoint(joint)];
    EXPECT_NEAR(a.lower, b.lower, 1e-9) << joint;
    EXPECT_NEAR(a.upper, b.upper, 1e-9) << joint;
  }

  // The zero configuration and a few others, each with the torso at the origin of both.
  std::vector<Eigen::VectorXd> postures = {Nao().ZeroConfiguration()};
  Eigen::VectorXd q = Nao().ZeroConfiguration();
  auto set = [&](const char* joint, double value) { q[*Nao().FindPosition(joint)] = value; };
  set("LHipYawPitch", -0.4);
  set("LKneePitch", 1.2);
  set("LAnklePitch", -0.6);
  set("RHipRoll", -0.3);
  set("RAnkleRoll", 0.2);
  Nao().ApplyMimic(&q);
  postures.push_back(q);
  set("LHipPitch", -0.8);
  set("RKneePitch", 2.0);
  set("RAnklePitch", -1.1);
  set("HeadYaw", 1.0);
  set("LShoulderPitch", -1.0);
  Nao().ApplyMimic(&q);
  postures.push_back(q);

  KinematicsData nao_data(Nao()), ros_data(ros);
  for (std::size_t p = 0; p < postures.size(); ++p) {
    ForwardKinematics(Nao(), postures[p], &nao_data);
    ForwardKinematics(ros, SameConfiguration(ros, Nao(), postures[p]), &ros_data);
    // ROS roots the tree at base_link, which is the torso.
    const Eigen::Isometry3d X_RT = LinkPose(ros, ros_data, "torso");
    const Eigen::Isometry3d X_NT = LinkPose(Nao(), nao_data, "torso");
    for (const char* frame : {"l_sole", "r_sole", "Head", "l_gripper"}) {
      const Eigen::Isometry3d a = X_NT.inverse() * LinkPose(Nao(), nao_data, frame);
      const Eigen::Isometry3d b = X_RT.inverse() * LinkPose(ros, ros_data, frame);
      EXPECT_LT((a.translation() - b.translation()).norm(), 1e-6)
          << frame << " in posture " << p << ": " << a.translation().transpose() << " vs "
          << b.translation().transpose();
      EXPECT_TRUE(a.linear().isApprox(b.linear(), 1e-9)) << frame << " in posture " << p;
    }
  }
}

TEST(RosNaoTest, FingersAreContinuousJointsThatFollowTheHands) {
  SKIP_WITHOUT_CORPUS();
  const RobotModel& ros = RosNao().model;
  int fingers = 0;
  for (const Joint& j : ros.joints()) {
    if (j.type != JointType::kContinuous) continue;
    ++fingers;
    ASSERT_TRUE(j.mimic) << j.name;
    const std::string master = ros.joints()[j.mimic->master].name;
    EXPECT_EQ(master, j.name[0] == 'L' ? "LHand" : "RHand") << j.name;
    EXPECT_NEAR(j.mimic->multiplier, 0.999899, 1e-9) << j.name;
  }
  EXPECT_EQ(fingers, 16);
  // Closing the left hand turns its fingers, and only its fingers.
  auto open = ros.ConfigurationFrom({{"LHand", 0.0}});
  auto closed = ros.ConfigurationFrom({{"LHand", 0.8}});
  ASSERT_TRUE(open.ok() && closed.ok());
  const int finger = *ros.FindJoint("LFinger13");
  EXPECT_NEAR(ros.EffectivePosition(finger, *closed), 0.8 * 0.999899, 1e-12);
  KinematicsData a(ros), b(ros);
  ForwardKinematics(ros, *open, &a);
  ForwardKinematics(ros, *closed, &b);
  const auto moved = [&](const char* link) {
    return (LinkPose(ros, a, link).translation() - LinkPose(ros, b, link).translation()).norm();
  };
  EXPECT_GT(moved("LFinger13_link"), 1e-3);
  EXPECT_GT(moved("LThumb2_link"), 1e-3);
  EXPECT_LT(moved("RFinger13_link"), 1e-12);
  EXPECT_LT(moved("l_wrist"), 1e-12);
}

}  // namespace
}  // namespace odori::robot

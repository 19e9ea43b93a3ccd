#include "server/observe/skeleton_map.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numbers>
#include <regex>

#include "tests/server/observe/synthetic_skeleton.h"

namespace odori::observe {
namespace {

using ::testing::HasSubstr;
using testing::NameOf;
using testing::Numbered;
using testing::SkeletonBvh;
using testing::SlotNames;
using Names = std::function<std::string(const std::string&, int)>;

constexpr double kPi = std::numbers::pi;

BvhMotion Parse(const std::string& text) {
  auto m = ParseBvh(text, "skeleton.bvh");
  EXPECT_TRUE(m.ok()) << m.error().ToString();
  return m.ok() ? std::move(*m) : BvhMotion{};
}

// Every role on the joint its slot says, found the way `how` says (for every role).
void ExpectRoles(const SkeletonMap& map, const Names& name, const std::string& how,
                 bool mirrored = false) {
  for (int r = 0; r < kRoleCount; ++r) {
    std::string slot = testing::RoleSlots()[static_cast<std::size_t>(r)];
    if (mirrored && slot.rfind("l_", 0) == 0)
      slot = "r_" + slot.substr(2);
    else if (mirrored && slot.rfind("r_", 0) == 0)
      slot = "l_" + slot.substr(2);
    const auto role = static_cast<Role>(r);
    EXPECT_EQ(map.joint(role), NameOf(name, slot)) << RoleName(role);
    EXPECT_EQ(map.found[static_cast<std::size_t>(r)].Describe(), how) << RoleName(role);
  }
}

std::string Swap(std::string name, const std::string& from, const std::string& to) {
  const auto at = name.find(from);
  return at == std::string::npos ? name : name.replace(at, from.size(), to);
}

struct SchemeCase {
  std::string scheme;
  SlotNames names;
};

// Each naming scheme's own names on the human (its extras "Extra<n>"), as exporters write them.
std::vector<SchemeCase> SchemeCases() {
  auto left_right = [](const std::string& n) { return Swap(n, "Left", "Right"); };
  auto lower_lr = [](const std::string& n) { return "r" + n.substr(1); };
  auto upper_lr = [](const std::string& n) { return "R" + n.substr(1); };
  auto dot_lr = [](const std::string& n) { return Swap(n, ".L", ".R"); };
  return {
      {"MotionBuilder/Mixamo",
       {{{"hips", "Hips"},
         {"spine", "Spine"},
         {"chest", "Spine1"},
         {"chest2", "Spine2"},
         {"neck", "Neck"},
         {"upper_neck", "Neck1"},
         {"head", "Head"},
         {"eye", "LeftEye"},
         {"clavicle", "LeftShoulder"},
         {"upper_arm", "LeftArm"},
         {"arm_roll", "LeftArmRoll"},
         {"forearm", "LeftForeArm"},
         {"forearm_roll", "LeftForeArmRoll"},
         {"hand", "LeftHand"},
         {"thumb1", "LeftHandThumb1"},
         {"index1", "LeftHandIndex1"},
         {"middle1", "LeftHandMiddle1"},
         {"thigh", "LeftUpLeg"},
         {"shin", "LeftLeg"},
         {"foot", "LeftFoot"},
         {"toe", "LeftToeBase"}},
        left_right,
        "mixamorig:"}},
      // Perception Neuron's Axis export: the same names, no prefix, its in-hand joints.
      {"MotionBuilder/Mixamo",
       {{{"hips", "Hips"},
         {"spine", "Spine1"},
         {"chest", "Spine2"},
         {"chest2", "Spine3"},
         {"neck", "Neck"},
         {"upper_neck", "Neck1"},
         {"head", "Head"},
         {"clavicle", "LeftShoulder"},
         {"upper_arm", "LeftArm"},
         {"forearm", "LeftForeArm"},
         {"hand", "LeftHand"},
         {"index1", "LeftInHandIndex"},
         {"thigh", "LeftUpLeg"},
         {"shin", "LeftLeg"},
         {"foot", "LeftFoot"}},
        left_right,
        ""}},
      {"CMU cgspeed/Biovision",
       {{{"hips", "Hips"},
         {"hipjoint", "LHipJoint"},
         {"thigh", "LeftHip"},
         {"shin", "LeftKnee"},
         {"foot", "LeftAnkle"},
         {"toe", "LeftToe"},
         {"spine", "lowerback"},
         {"chest", "Chest"},
         {"chest2", "Chest2"},
         {"neck", "lowerneck"},
         {"upper_neck", "Neck"},
         {"head", "Head"},
         {"clavicle", "LeftCollar"},
         {"upper_arm", "LeftShoulder"},
         {"forearm", "LeftElbow"},
         {"hand", "LeftWrist"},
         {"middle1", "lhand"},
         {"thumb1", "LThumb"}},
        [](const std::string& n) {
          if (n == "lhand") return std::string("rhand");
          if (n[0] == 'L' && n.rfind("Left", 0) != 0) return "R" + n.substr(1);
          return Swap(n, "Left", "Right");
        },
        ""}},
      {"CMU ASF/Acclaim",
       {{{"hips", "root"},
         {"hipjoint", "lhipjoint"},
         {"thigh", "lfemur"},
         {"shin", "ltibia"},
         {"foot", "lfoot"},
         {"toe", "ltoes"},
         {"spine", "lowerback"},
         {"chest", "upperback"},
         {"chest2", "thorax"},
         {"neck", "lowerneck"},
         {"upper_neck", "upperneck"},
         {"head", "head"},
         {"clavicle", "lclavicle"},
         {"upper_arm", "lhumerus"},
         {"forearm", "lradius"},
         {"hand", "lwrist"},
         {"middle1", "lhand"},
         {"thumb1", "lthumb"},
         {"index1", "lfingers"}},
        lower_lr,
        ""}},
      {"Xsens MVN",
       {{{"hips", "Pelvis"},
         {"spine", "L5"},
         {"chest", "L3"},
         {"chest2", "T8"},
         {"neck", "Neck"},
         {"head", "Head"},
         {"clavicle", "LeftShoulder"},
         {"upper_arm", "LeftUpperArm"},
         {"forearm", "LeftForeArm"},
         {"hand", "LeftHand"},
         {"thigh", "LeftUpperLeg"},
         {"shin", "LeftLowerLeg"},
         {"foot", "LeftFoot"},
         {"toe", "LeftToe"}},
        left_right,
        ""}},
      {"Unity/VRM",
       {{{"hips", "Hips"},
         {"spine", "Spine"},
         {"chest", "Chest"},
         {"chest2", "UpperChest"},
         {"neck", "Neck"},
         {"head", "Head"},
         {"eye", "LeftEye"},
         {"clavicle", "LeftShoulder"},
         {"upper_arm", "LeftUpperArm"},
         {"forearm", "LeftLowerArm"},
         {"hand", "LeftHand"},
         {"thigh", "LeftUpperLeg"},
         {"shin", "LeftLowerLeg"},
         {"foot", "LeftFoot"},
         {"toe", "LeftToes"}},
        left_right,
        ""}},
      {"Rokoko Studio",
       {{{"hips", "hip"},
         {"spine", "spine"},
         {"chest", "chest"},
         {"neck", "neck"},
         {"head", "head"},
         {"clavicle", "leftShoulder"},
         {"upper_arm", "leftUpperArm"},
         {"forearm", "leftLowerArm"},
         {"hand", "leftHand"},
         {"thigh", "leftUpLeg"},
         {"shin", "leftLeg"},
         {"foot", "leftFoot"},
         {"toe", "leftToe"}},
        [](const std::string& n) { return Swap(n, "left", "right"); },
        ""}},
      {"OptiTrack Motive",
       {{{"hips", "Hip"},
         {"spine", "Ab"},
         {"chest", "Chest"},
         {"neck", "Neck"},
         {"head", "Head"},
         {"clavicle", "LShoulder"},
         {"upper_arm", "LUArm"},
         {"forearm", "LFArm"},
         {"hand", "LHand"},
         {"thigh", "LThigh"},
         {"shin", "LShin"},
         {"foot", "LFoot"},
         {"toe", "LToe"}},
        upper_lr,
        "Skeleton_"}},
      {"Blender Rigify",
       {{{"hips", "spine"},
         {"spine", "spine.001"},
         {"chest", "spine.002"},
         {"chest2", "spine.003"},
         {"neck", "spine.004"},
         {"upper_neck", "spine.005"},
         {"head", "spine.006"},
         {"hipjoint", "pelvis.L"},
         {"eye", "eye.L"},
         {"clavicle", "shoulder.L"},
         {"upper_arm", "upper_arm.L"},
         {"forearm", "forearm.L"},
         {"hand", "hand.L"},
         {"thigh", "thigh.L"},
         {"shin", "shin.L"},
         {"foot", "foot.L"},
         {"toe", "toe.L"}},
        dot_lr,
        ""}},
      {"Poser/DAZ",
       {{{"hips", "hip"},
         {"hipjoint", "lButtock"},
         {"spine", "abdomen"},
         {"chest", "chest"},
         {"neck", "neck"},
         {"head", "head"},
         {"clavicle", "lCollar"},
         {"upper_arm", "lShldr"},
         {"forearm", "lForeArm"},
         {"hand", "lHand"},
         {"thigh", "lThigh"},
         {"shin", "lShin"},
         {"foot", "lFoot"}},
        lower_lr,
        ""}},
      // 3ds Max writes its Biped's names with spaces.
      {"3ds Max Biped/Unreal",
       {{{"hips", "Pelvis"},
         {"spine", "Spine"},
         {"chest", "Spine1"},
         {"chest2", "Spine2"},
         {"neck", "Neck"},
         {"head", "Head"},
         {"clavicle", "L Clavicle"},
         {"upper_arm", "L UpperArm"},
         {"forearm", "L Forearm"},
         {"hand", "L Hand"},
         {"index1", "L Finger1"},
         {"thigh", "L Thigh"},
         {"shin", "L Calf"},
         {"foot", "L Foot"},
         {"toe", "L Toe0"}},
        upper_lr,
        "Bip01 "}},
      {"3ds Max Biped/Unreal",
       {{{"hips", "pelvis"},
         {"spine", "spine_01"},
         {"chest", "spine_02"},
         {"chest2", "spine_03"},
         {"neck", "neck_01"},
         {"head", "head"},
         {"clavicle", "clavicle_l"},
         {"upper_arm", "upperarm_l"},
         {"arm_roll", "upperarm_twist_01_l"},
         {"forearm", "lowerarm_l"},
         {"hand", "hand_l"},
         {"thigh", "thigh_l"},
         {"shin", "calf_l"},
         {"foot", "foot_l"},
         {"toe", "ball_l"}},
        [](const std::string& n) { return n.substr(0, n.size() - 1) + "r"; },
        ""}},
  };
}

TEST(SkeletonMapTest, EachNamingSchemeNamesEveryRole) {
  for (const SchemeCase& c : SchemeCases()) {
    SCOPED_TRACE(c.scheme + " " + c.names("l_upper_arm", 0));
    const Names name = [&](const std::string& key, int i) { return c.names(key, i); };
    auto map = MapSkeleton(Parse(SkeletonBvh(name)));
    ASSERT_TRUE(map.ok()) << map.error().ToString();
    ExpectRoles(*map, name, "named (" + c.scheme + ")");
    EXPECT_EQ(map->reference_frame, -1);
  }
}

TEST(SkeletonMapTest, NamesAreReadWhateverTheirCaseAndJointOrder) {
  // Upper case, and every joint's children written in reverse (arms before the neck, the spine
  // before the legs, the right before the left).
  SlotNames upper = SchemeCases()[0].names;
  for (auto& [slot, n] : upper.left)
    for (char& ch : n) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  upper.right = [](const std::string& n) { return Swap(n, "LEFT", "RIGHT"); };
  const Names name = [&](const std::string& key, int i) { return upper(key, i); };
  testing::SkeletonLayout reversed;
  reversed.children_reversed = true;
  auto map = MapSkeleton(Parse(SkeletonBvh(name, reversed)));
  ASSERT_TRUE(map.ok()) << map.error().ToString();
  EXPECT_EQ(map->left_forearm, "mixamorig:LEFTFOREARM");
  EXPECT_EQ(map->right_thigh, "mixamorig:RIGHTUPLEG");
}

TEST(SkeletonMapTest, RenamedJointsAreMappedByTheirShape) {
  auto map = MapSkeleton(Parse(SkeletonBvh(Numbered)));
  ASSERT_TRUE(map.ok()) << map.error().ToString();
  ExpectRoles(*map, Numbered, "topology");
  // The forearm is the elbow, not the roll joint 3 mm from it; the upper arm not the collarbone.
  EXPECT_EQ(map->left_forearm, NameOf(Numbered, "l_forearm"));
  EXPECT_EQ(map->left_upper_arm, NameOf(Numbered, "l_upper_arm"));
}

TEST(SkeletonMapTest, TopologyDoesNotCareWhichChildComesFirst) {
  testing::SkeletonLayout reversed;
  reversed.children_reversed = true;
  auto map = MapSkeleton(Parse(SkeletonBvh(testing::Stable, reversed)));
  ASSERT_TRUE(map.ok()) << map.error().ToString();
  ExpectRoles(*map, testing::Stable, "topology");
}

TEST(SkeletonMapTest, TheGroundIsLevelUnderACrookedSpine) {
  // The spine leans 20 degrees forward at rest: up is still the world's, forward level.
  const SlotNames names = SchemeCases()[0].names;
  BvhMotion motion =
      Parse(SkeletonBvh([&](const std::string& key, int i) { return names(key, i); }));
  motion.joints[static_cast<std::size_t>(motion.Find("mixamorig:Spine"))].offset =
      Eigen::Vector3d(0, 10, 0) + 47 * std::tan(20 * kPi / 180) * Eigen::Vector3d::UnitZ();
  auto map = MapSkeleton(motion);
  ASSERT_TRUE(map.ok()) << map.error().ToString();
  const Eigen::Matrix3d G = GroundFrame(motion, *map);
  EXPECT_TRUE(G.col(2).isApprox(Eigen::Vector3d::UnitY(), 1e-12)) << G;
  EXPECT_TRUE(G.col(0).isApprox(Eigen::Vector3d::UnitZ(), 1e-12)) << G;
  EXPECT_TRUE(G.col(1).isApprox(Eigen::Vector3d::UnitX(), 1e-12)) << G;
}

TEST(SkeletonMapTest, AMirroredSkeletonSwapsLeftAndRight) {
  testing::SkeletonLayout mirrored;
  mirrored.mirror = true;
  auto map = MapSkeleton(Parse(SkeletonBvh(Numbered, mirrored)));
  ASSERT_TRUE(map.ok()) << map.error().ToString();
  ExpectRoles(*map, Numbered, "topology", /*mirrored=*/true);
}

TEST(SkeletonMapTest, TopologyFindsLeftWhicheverWayTheSkeletonFacesAndStands) {
  const Eigen::Matrix3d y_up_facing_minus_z =
      Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d y_up_facing_x =
      Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  // y becomes z: z up, facing -y; then turned to face +x.
  const Eigen::Matrix3d z_up_facing_minus_y =
      Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d z_up_facing_x =
      Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix() * z_up_facing_minus_y;
  int turn = 0;
  for (const Eigen::Matrix3d& R :
       {y_up_facing_minus_z, y_up_facing_x, z_up_facing_minus_y, z_up_facing_x}) {
    SCOPED_TRACE(turn++);
    testing::SkeletonLayout layout;
    layout.R = R;
    const BvhMotion motion = Parse(SkeletonBvh(Numbered, layout));
    auto map = MapSkeleton(motion);
    ASSERT_TRUE(map.ok()) << map.error().ToString();
    ExpectRoles(*map, Numbered, "topology");
    // The ground frame stands on the world axis the skeleton stands on.
    const Eigen::Matrix3d G = GroundFrame(motion, *map);
    EXPECT_TRUE(G.col(2).isApprox(R * Eigen::Vector3d::UnitY(), 1e-12)) << G;
    EXPECT_TRUE(G.col(1).isApprox(R * Eigen::Vector3d::UnitX(), 1e-2)) << G;
  }
}

TEST(SkeletonMapTest, SidesNamedAnywhereDecideWhereTheShapeCannot) {
  // No toes, no eyes, straight knees: nothing shows which way the figure faces. Renamed, it
  // cannot be mapped; with the left leg's thigh given, the shape finds the rest and their sides.
  const Names keyed = testing::Stable;
  auto j = [&](const std::string& key) { return NameOf(keyed, key); };
  testing::SkeletonLayout blind_layout;
  blind_layout.without = {"l_toe", "r_toe", "l_eye", "r_eye"};
  std::string text = SkeletonBvh(keyed, blind_layout);
  text = std::regex_replace(text, std::regex("OFFSET (-?)0 -42 1"), "OFFSET 0 -42 0");
  text = std::regex_replace(text, std::regex("OFFSET (-?)0 -41 -2"), "OFFSET 0 -41 0");
  BvhMotion motion = Parse(text);
  ASSERT_EQ(motion.Find(j("l_toe")), -1);
  auto blind = MapSkeleton(motion);
  ASSERT_FALSE(blind.ok());
  EXPECT_THAT(blind.error().message, HasSubstr("left cannot be told from right"));
  EXPECT_THAT(blind.error().message, HasSubstr("cannot find left_upper_arm"));

  // Knees bent in a frame (30 degrees about the left axis sends the feet back) show forward.
  BvhMotion kneeling = motion;
  for (const char* shin : {"l_shin", "r_shin"})
    kneeling.frames(
        1, kneeling.joints[static_cast<std::size_t>(kneeling.Find(j(shin)))].first_channel + 2) =
        30.0;  // Zrotation Yrotation Xrotation
  auto bent = MapSkeleton(kneeling);
  ASSERT_TRUE(bent.ok()) << bent.error().ToString();
  EXPECT_EQ(bent->left_shin, j("l_shin"));
  EXPECT_EQ(bent->right_hand, j("r_hand"));
  // Bent the other way they would be backwards knees: the figure faces the other way.
  for (const char* shin : {"l_shin", "r_shin"})
    kneeling.frames(
        1, kneeling.joints[static_cast<std::size_t>(kneeling.Find(j(shin)))].first_channel + 2) =
        -30.0;
  auto backwards = MapSkeleton(kneeling);
  ASSERT_TRUE(backwards.ok()) << backwards.error().ToString();
  EXPECT_EQ(backwards->left_shin, j("r_shin"));
  auto anchored = MapSkeleton(motion, {{"left_thigh", j("l_thigh")}});
  ASSERT_TRUE(anchored.ok()) << anchored.error().ToString();
  EXPECT_EQ(anchored->found[static_cast<std::size_t>(Role::kLeftThigh)].Describe(), "your map");
  EXPECT_EQ(anchored->right_shin, j("r_shin"));
  EXPECT_EQ(anchored->left_hand, j("l_hand"));
  EXPECT_EQ(anchored->right_upper_arm, j("r_upper_arm"));
  EXPECT_EQ(anchored->found[static_cast<std::size_t>(Role::kRightUpperArm)].Describe(), "topology");
  // Given on the other side, the same thigh turns the whole figure round.
  auto turned = MapSkeleton(motion, {{"right_thigh", j("l_thigh")}});
  ASSERT_TRUE(turned.ok()) << turned.error().ToString();
  EXPECT_EQ(turned->left_shin, j("r_shin"));
  EXPECT_EQ(turned->left_hand, j("r_hand"));
}

TEST(SkeletonMapTest, TopologyFillsWhatTheNamesLeaveAndNamesKeepTheirSides) {
  // Mixamo names, the right arm renamed: named where named, the right arm by its shape.
  SlotNames names = SchemeCases()[0].names;
  const Names name = [&](const std::string& key, int i) {
    if (key.rfind("r_", 0) == 0 && key.find("arm") != std::string::npos) return "r" + key;
    if (key == "r_hand") return std::string("paw");
    return names(key, i);
  };
  auto map = MapSkeleton(Parse(SkeletonBvh(name)));
  ASSERT_TRUE(map.ok()) << map.error().ToString();
  EXPECT_EQ(map->right_upper_arm, "rr_upper_arm");
  EXPECT_EQ(map->right_forearm, "rr_forearm");
  EXPECT_EQ(map->right_hand, "paw");
  EXPECT_EQ(map->found[static_cast<std::size_t>(Role::kRightHand)].Describe(), "topology");
  EXPECT_EQ(map->left_hand, "mixamorig:LeftHand");
  EXPECT_EQ(map->found[static_cast<std::size_t>(Role::kLeftHand)].Describe(),
            "named (MotionBuilder/Mixamo)");
}

TEST(SkeletonMapTest, AMirroredNamedSkeletonKeepsItsNames) {
  // Names say which side is which even where the offsets disagree.
  const SlotNames names = SchemeCases()[0].names;
  const Names name = [&](const std::string& key, int i) { return names(key, i); };
  testing::SkeletonLayout mirrored;
  mirrored.mirror = true;
  auto map = MapSkeleton(Parse(SkeletonBvh(name, mirrored)));
  ASSERT_TRUE(map.ok()) << map.error().ToString();
  EXPECT_EQ(map->left_hand, "mixamorig:LeftHand");
}

TEST(SkeletonMapTest, AYourMapOverridesAnyRoles) {
  const SlotNames names = SchemeCases()[0].names;
  const Names name = [&](const std::string& key, int i) { return names(key, i); };
  const BvhMotion motion = Parse(SkeletonBvh(name));
  auto map = MapSkeleton(motion, {{"neck", "mixamorig:Neck1"}, {"head", "mixamorig:Head"}});
  ASSERT_TRUE(map.ok()) << map.error().ToString();
  EXPECT_EQ(map->neck, "mixamorig:Neck1");
  EXPECT_EQ(map->found[static_cast<std::size_t>(Role::kNeck)].Describe(), "your map");
  EXPECT_EQ(map->found[static_cast<std::size_t>(Role::kHips)].Describe(),
            "named (MotionBuilder/Mixamo)");

  auto not_a_role = MapSkeleton(motion, {{"tail", "mixamorig:Hips"}});
  ASSERT_FALSE(not_a_role.ok());
  EXPECT_EQ(not_a_role.error().where, "skeleton map, tail");
  EXPECT_THAT(not_a_role.error().message, HasSubstr("left_upper_arm"));
  auto no_joint = MapSkeleton(motion, {{"left_hand", "LeftPaw"}});
  ASSERT_FALSE(no_joint.ok());
  EXPECT_EQ(no_joint.error().where, "skeleton map, left_hand");
  EXPECT_THAT(no_joint.error().message, HasSubstr("'LeftPaw'"));
  // A hand above its forearm is refused, naming both and how they were found.
  auto upside_down = MapSkeleton(motion, {{"left_hand", "mixamorig:LeftShoulder"}});
  ASSERT_FALSE(upside_down.ok());
  EXPECT_THAT(upside_down.error().message,
              HasSubstr("'mixamorig:LeftShoulder' (your map) is not below left_forearm "
                        "'mixamorig:LeftForeArm' (named (MotionBuilder/Mixamo))"));
  auto twice = MapSkeleton(
      motion, {{"left_hand", "mixamorig:LeftHand"}, {"right_hand", "mixamorig:LeftHand"}});
  ASSERT_FALSE(twice.ok());
  EXPECT_THAT(twice.error().message, HasSubstr("plays both left_hand and right_hand"));
}

TEST(SkeletonMapTest, WhatCannotBeMappedIsRefusedNamingTheRolesAndWhy) {
  // A root alone.
  auto lone =
      MapSkeleton(Parse("HIERARCHY\nROOT Pelvis\n{\n OFFSET 0 0 0\n CHANNELS 0\n}\n"
                        "MOTION\nFrames: 1\nFrame Time: 0.01\n\n"));
  ASSERT_FALSE(lone.ok());
  EXPECT_EQ(lone.error().where, "skeleton");
  EXPECT_THAT(lone.error().message, HasSubstr("cannot find neck, head, left_upper_arm"));
  EXPECT_THAT(lone.error().message, HasSubstr("no two sibling chains mirror each other"));
  EXPECT_THAT(lone.error().message,
              HasSubstr("the closest, CMU ASF/Acclaim, names 1 of 15 roles; it lacks lowerneck, "
                        "head, lhumerus"));
  // One leg: the arms are the only mirrored pair.
  const Names keyed = testing::Stable;
  testing::SkeletonLayout one_leg;
  one_leg.without = {"r_hipjoint"};
  auto legless = MapSkeleton(Parse(SkeletonBvh(keyed, one_leg)));
  ASSERT_FALSE(legless.ok());
  EXPECT_THAT(legless.error().message,
              HasSubstr("only one pair of mirrored chains hangs from it (below '" +
                        NameOf(keyed, "chest2") + "')"));
  // A left forearm of a millimetre: the arms no longer mirror each other.
  const std::string stub =
      std::regex_replace(SkeletonBvh(keyed), std::regex("OFFSET 28 0 0"), "OFFSET 0.1 0 0");
  auto armless = MapSkeleton(Parse(stub));
  ASSERT_FALSE(armless.ok());
  EXPECT_THAT(armless.error().message, HasSubstr("left_upper_arm"));
}

TEST(SkeletonMapTest, ARoleNeedsAJointWithANameOfItsOwn) {
  // The left toe and the left hand share a name: the hand is found by its shape, but readers
  // that look it up by name would get the toe.
  const Names name = [](const std::string& key, int i) {
    return key == "l_toe" || key == "l_hand" ? std::string("dup") : testing::Stable(key, i);
  };
  auto map = MapSkeleton(Parse(SkeletonBvh(name)));
  ASSERT_FALSE(map.ok());
  EXPECT_EQ(map.error().where, "skeleton, left_hand");
  EXPECT_THAT(map.error().message, HasSubstr("two joints are named 'dup'"));
}

TEST(SkeletonMapTest, ARestPoseThatDoesNotStandIsReadInTheFirstFrameThatDoes) {
  // Rokoko's exports: every bone along x at rest, the figure stood up by its channels.
  const BvhMotion motion = Parse(testing::RotatedFramesBvh(Numbered));
  auto map = MapSkeleton(motion);
  ASSERT_TRUE(map.ok()) << map.error().ToString();
  EXPECT_EQ(map->reference_frame, 0);
  ExpectRoles(*map, Numbered, "topology");
  const Eigen::Matrix3d G = GroundFrame(motion, *map);
  EXPECT_TRUE(G.col(2).isApprox(Eigen::Vector3d::UnitY(), 1e-12)) << G;
  EXPECT_TRUE(G.col(0).isApprox(Eigen::Vector3d::UnitZ(), 1e-2)) << G;
}

}  // namespace
}  // namespace odori::observe

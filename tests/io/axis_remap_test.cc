#include "io/axis_remap.h"

#include <gtest/gtest.h>

namespace azt {
namespace {

TEST(AxisRemap, IdentityAndUpsideDown) {
  Eigen::Matrix3d C;
  std::string error;
  ASSERT_TRUE(ParseAxisRemap({"x", "y", "z"}, &C, &error)) << error;
  EXPECT_EQ(C, Eigen::Matrix3d::Identity());
  // Sensor turned 180 deg about x: case y = -sensor y, case z = -sensor z.
  ASSERT_TRUE(ParseAxisRemap({"x", "-y", "-z"}, &C, &error)) << error;
  EXPECT_EQ(C, Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix());
  // A sensor reading +1 g on its z when mounted upside down reads +1 g on
  // case z after the remap.
  EXPECT_EQ((C * Eigen::Vector3d(0, 0, -9.8)).z(), 9.8);
  EXPECT_EQ(AxisRemapToString(C), "[x, -y, -z]");
}

TEST(AxisRemap, PermutationIsRotation) {
  Eigen::Matrix3d C;
  std::string error;
  ASSERT_TRUE(ParseAxisRemap({"Y", "-X", "+z"}, &C, &error)) << error;
  EXPECT_DOUBLE_EQ(C.determinant(), 1.0);
  EXPECT_TRUE((C * C.transpose()).isIdentity());
  // Case x is sensor y.
  EXPECT_EQ(C * Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(1, 0, 0));
}

TEST(AxisRemap, RefusesLeftHanded) {
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  std::string error;
  EXPECT_FALSE(ParseAxisRemap({"y", "x", "z"}, &C, &error));
  EXPECT_NE(error.find("left-handed"), std::string::npos) << error;
  EXPECT_FALSE(ParseAxisRemap({"x", "y", "-z"}, &C, &error));
  EXPECT_NE(error.find("determinant -1"), std::string::npos) << error;
}

TEST(AxisRemap, RefusesRepeatedAndMalformed) {
  Eigen::Matrix3d C;
  std::string error;
  EXPECT_FALSE(ParseAxisRemap({"x", "-x", "z"}, &C, &error));
  EXPECT_NE(error.find("sensor axis x twice"), std::string::npos) << error;
  EXPECT_FALSE(ParseAxisRemap({"x", "w", "z"}, &C, &error));
  EXPECT_NE(error.find("entry 2"), std::string::npos) << error;
  EXPECT_FALSE(ParseAxisRemap({"x", "y"}, &C, &error));
  EXPECT_NE(error.find("3 entries"), std::string::npos) << error;
}

}  // namespace
}  // namespace azt

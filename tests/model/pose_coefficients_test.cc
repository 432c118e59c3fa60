#include "handpose/model/pose_coefficients.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "handpose/core/error.h"
#include "testing/test_data.h"

namespace handpose {
namespace {

TEST(PoseCoefficients, TableEqualsTheSharedCsv) {
  const auto path = testing::SharedDataFile("libhand/coefficients.csv");
  if (!path) GTEST_SKIP() << testing::MissingSharedData("libhand/coefficients.csv");
  std::ifstream in(*path);
  std::string line;
  std::getline(in, line);  // header
  int index = 0;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string field[5];
    for (auto& f : field) std::getline(row, f, ',');
    ASSERT_LT(index, kPoseCoefficientCount);
    const CoefficientInfo& info = PoseCoefficientTable()[static_cast<std::size_t>(index)];
    EXPECT_EQ(std::stoi(field[0]), index);
    EXPECT_EQ(field[1], info.name);
    EXPECT_EQ(std::stod(field[2]), info.lower) << info.name;
    EXPECT_EQ(std::stod(field[3]), info.upper) << info.name;
    EXPECT_EQ(std::stod(field[4]), info.penalty_weight) << info.name;
    ++index;
  }
  EXPECT_EQ(index, kPoseCoefficientCount);
}

TEST(PoseCoefficients, NamedIndicesMatchTheTable) {
  EXPECT_EQ(FindPoseCoefficient("F0_KNUCKLE_MID"), coeff::FingerKnuckleMid(0));
  EXPECT_EQ(FindPoseCoefficient("F3_TWIST"), coeff::FingerTwist(3));
  EXPECT_EQ(FindPoseCoefficient("THUMB_K2_PHI"), coeff::kThumbK2Phi);
  EXPECT_EQ(FindPoseCoefficient("F2_ROOT_PHI"), coeff::FingerRootPhi(2));
  EXPECT_EQ(FindPoseCoefficient("NOPE"), -1);
}

TEST(BoundPenalty, ZeroInsideLinearOutside) {
  PoseCoefficients c = PoseCoefficients::Zero();
  c[coeff::kPositionZ] = 5000;  // position is unbounded
  EXPECT_EQ(BoundPenalty(c), 0.0);
  const double upper = PoseCoefficientTable()[coeff::kWristPhi].upper;
  c[coeff::kWristPhi] = upper - 1e-6;
  EXPECT_EQ(BoundPenalty(c), 0.0);
  c[coeff::kWristPhi] = upper + 0.1;
  EXPECT_NEAR(BoundPenalty(c), 100 * 0.1, 1e-9);
  c[coeff::kWristPhi] = upper + 0.3;
  EXPECT_NEAR(BoundPenalty(c), 100 * 0.3, 1e-9);
  c[coeff::FingerKnuckleEnd(1)] = PoseCoefficientTable()[static_cast<std::size_t>(coeff::FingerKnuckleEnd(1))].lower - 0.2;
  EXPECT_NEAR(BoundPenalty(c), 100 * 0.5, 1e-9);
}

TEST(PoseCoefficients, NanIsRejectedWithItsName) {
  PoseCoefficients c = PoseCoefficients::Zero();
  c[coeff::kThumbPhi] = std::nan("");
  try {
    CheckPoseCoefficients(c, "pose 3");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("THUMB_PHI"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace handpose

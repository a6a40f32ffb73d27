// Angle lists and ranges → test matrix.
#include <gtest/gtest.h>

#include "aero/test_matrix.hpp"
#include "core/error.hpp"

using namespace fast::aero;

TEST(TestMatrix, RangesListsAndSingleValues) {
  EXPECT_EQ(parse_angle_list("60:120:10", "--alpha"), (std::vector<double>{60, 70, 80, 90, 100, 110, 120}));
  EXPECT_EQ(parse_angle_list("0", "--beta"), (std::vector<double>{0}));
  EXPECT_EQ(parse_angle_list("-5,0,5", "--beta"), (std::vector<double>{-5, 0, 5}));
  EXPECT_EQ(parse_angle_list("10:0:-5", "--beta"), (std::vector<double>{10, 5, 0}));
  // A stop off the step grid is not reached; overlapping items are not repeated.
  EXPECT_EQ(parse_angle_list("0:1:0.4, 0.8, 2", "--alpha"), (std::vector<double>{0, 0.4, 0.8, 2}));
  // 0.1 steps accumulate no error: 0:1:0.1 has 11 values ending at 1.
  auto v = parse_angle_list("0:1:0.1", "--alpha");
  ASSERT_EQ(v.size(), 11u);
  EXPECT_NEAR(v.back(), 1.0, 1e-12);
}

TEST(TestMatrix, BadListsAreInputErrors) {
  for (const char* bad : {"", "a", "60:120", "60:120:0", "60:120:-10", "1,,2", "1:2:3:4", "0:1e6:1"})
    EXPECT_THROW(parse_angle_list(bad, "--alpha"), fast::InputError) << bad;
  try {
    parse_angle_list("60:x:10", "--alpha");
    FAIL();
  } catch (const fast::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--alpha"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("'x' is not a number"), std::string::npos);
  }
  EXPECT_THROW(parse_test_matrix("90", "95"), fast::InputError);  // |beta| must be < 90
}

TEST(TestMatrix, CartesianProductAndLabels) {
  auto m = parse_test_matrix("80:100:10", "-5,5");
  ASSERT_EQ(m.points.size(), 6u);
  EXPECT_DOUBLE_EQ(m.points[0].alpha_deg, 80);
  EXPECT_DOUBLE_EQ(m.points[0].beta_deg, -5);
  EXPECT_DOUBLE_EQ(m.points[5].alpha_deg, 100);
  EXPECT_DOUBLE_EQ(m.points[5].beta_deg, 5);
  EXPECT_DOUBLE_EQ(m.alpha_min(), 80);
  EXPECT_DOUBLE_EQ(m.beta_max(), 5);
  EXPECT_EQ(run_label({60, 0}), "a+060.0_b+000.0");
  EXPECT_EQ(run_label({-5, -2.5}), "a-005.0_b-002.5");
  EXPECT_NE(run_label({60.001, 0}), run_label({60.0, 0}));
}

TEST(TestMatrix, RateListsAndRateRuns) {
  auto v = parse_rate_list("q=-0.05,0.05; p=-0.1:0.1:0.1", "--rates");
  ASSERT_EQ(v.size(), 4u);  // p = 0 is the static run: dropped
  EXPECT_EQ(v[0].axis, 1);
  EXPECT_DOUBLE_EQ(v[0].value, -0.05);
  EXPECT_EQ(v[2].axis, 0);
  EXPECT_DOUBLE_EQ(v[3].value, 0.1);
  // rad/s → non-dimensional: q̂ = q c / 2V, p̂ = p b / 2V
  auto h = rate_values_to_hat(parse_rate_list("q=1;p=2", "--rates-rad-s", true), 50, 1.8, 0.7, "--rates-rad-s");
  EXPECT_DOUBLE_EQ(h[0].value, 1 * 1.8 / 100);
  EXPECT_DOUBLE_EQ(h[1].value, 2 * 0.7 / 100);

  auto m = parse_test_matrix("80:100:10", "-5,0,5");
  add_rate_runs(m, v, {90});
  ASSERT_EQ(m.points.size(), 9u + 4u);
  for (std::size_t k = 9; k < m.points.size(); ++k) {
    EXPECT_DOUBLE_EQ(m.points[k].alpha_deg, 90);
    EXPECT_DOUBLE_EQ(m.points[k].beta_deg, 0);  // the β nearest 0
    EXPECT_TRUE(m.points[k].is_rate_run());
  }
  EXPECT_EQ(run_label(m.points[9]), "a+090.0_b+000.0_q-0.050");
  EXPECT_EQ(run_label(m.points[11]), "a+090.0_b+000.0_p-0.100");
  EXPECT_EQ(run_label(RunPoint{90, 0, {0, 0, 0.0175}}), "a+090.0_b+000.0_r+0.017500");
  // Default: every α of the matrix.
  auto all = parse_test_matrix("80:100:10", "0");
  add_rate_runs(all, v, {});
  EXPECT_EQ(all.points.size(), 3u + 3u * 4u);
}

TEST(TestMatrix, BadRateListsNameTheOption) {
  for (const char* bad : {"", "q", "q=", "w=0.1", "q=0.1;q=0.2", "q=0", "q=1.5", "q=0.1,x", "p=0.1:0.2"}) {
    try {
      parse_rate_list(bad, "--rates");
      ADD_FAILURE() << "accepted " << bad;
    } catch (const fast::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--rates"), std::string::npos) << e.what();
    }
  }
  // Large rad/s values pass the parser and are refused once made non-dimensional.
  EXPECT_NO_THROW(parse_rate_list("q=50", "--rates-rad-s", true));
  EXPECT_THROW(rate_values_to_hat({{1, 50.0}}, 10, 1.8, 0.7, "--rates-rad-s"), fast::InputError);
  auto m = parse_test_matrix("80:100:10", "0");
  EXPECT_THROW(add_rate_runs(m, {{1, 0.05}}, {85}), fast::InputError);  // 85° is not a static run
}

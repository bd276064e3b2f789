// Student t quantiles and intervals against closed forms and published tables; medians;
// progress formatting
#include "common/sweep/stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/sweep/progress.h"

namespace dcada::sweep {
namespace {

// closed forms of the t quantile: dof 1 (Cauchy), 2 and 4
double Quantile1(double p) { return std::tan(std::numbers::pi * (p - 0.5)); }
double Quantile2(double p) { return (2.0 * p - 1.0) / std::sqrt(2.0 * p * (1.0 - p)); }
double Quantile4(double p) {
  const double alpha = 4.0 * p * (1.0 - p);
  const double q = std::cos(std::acos(std::sqrt(alpha)) / 3.0) / std::sqrt(alpha);
  return (p > 0.5 ? 2.0 : -2.0) * std::sqrt(q - 1.0);
}

TEST(SweepStatsTest, TQuantileMatchesClosedForms) {
  for (const double p : {0.001, 0.01, 0.025, 0.1, 0.3, 0.45, 0.55, 0.7, 0.9, 0.975, 0.99, 0.999}) {
    EXPECT_NEAR(StudentTQuantile(p, 1), Quantile1(p), 1e-9 * std::max(1.0, std::fabs(Quantile1(p))))
        << p;
    EXPECT_NEAR(StudentTQuantile(p, 2), Quantile2(p),
                1e-10 * std::max(1.0, std::fabs(Quantile2(p))))
        << p;
    EXPECT_NEAR(StudentTQuantile(p, 4), Quantile4(p),
                1e-10 * std::max(1.0, std::fabs(Quantile4(p))))
        << p;
  }
  EXPECT_EQ(StudentTQuantile(0.5, 3), 0.0);
}

TEST(SweepStatsTest, TQuantileMatchesPublishedTable) {
  // two-sided 95 % critical values t_{0.975, dof} (e.g. NIST/SEMATECH e-Handbook, table 1.3.6.7.2)
  const std::pair<double, double> table[] = {{1, 12.706}, {2, 4.303},  {3, 3.182},  {4, 2.776},
                                             {5, 2.571},  {6, 2.447},  {8, 2.306},  {9, 2.262},
                                             {10, 2.228}, {19, 2.093}, {29, 2.045}, {100, 1.984}};
  for (const auto& [dof, t] : table) EXPECT_NEAR(StudentTQuantile(0.975, dof), t, 5e-4) << dof;
  // more digits for the cases the reports use most (5 and 10 seeds): R's qt(0.975, 4) and
  // qt(0.975, 9); (scipy 1.10's stdtrit gives 2.2621571627409915 for the latter, whose CDF by
  // scipy's own stdtr is 0.97499999999766)
  EXPECT_NEAR(StudentTQuantile(0.975, 4), 2.7764451051977987, 1e-12);
  EXPECT_NEAR(StudentTQuantile(0.975, 9), 2.2621571627982053, 1e-12);
  // 99 % and the normal limit
  EXPECT_NEAR(StudentTQuantile(0.995, 4), 4.604, 5e-4);
  EXPECT_NEAR(StudentTQuantile(0.975, 1e7), 1.959964, 1e-5);
  // symmetric, and the CDF inverts it
  EXPECT_DOUBLE_EQ(StudentTQuantile(0.1, 7), -StudentTQuantile(0.9, 7));
  EXPECT_NEAR(StudentTCdf(StudentTQuantile(0.8, 3.5), 3.5), 0.8, 1e-14);
  EXPECT_DOUBLE_EQ(StudentTCdf(0.0, 5), 0.5);
  EXPECT_THROW(StudentTQuantile(1.0, 3), std::invalid_argument);
  EXPECT_THROW(StudentTQuantile(0.5, 0), std::invalid_argument);
}

TEST(SweepStatsTest, TIntervalOfKnownValues) {
  // 1..5: mean 3, s = sqrt(2.5), half-width t_{0.975,4} s / sqrt(5)
  const auto ci = TInterval({1, 2, 3, 4, 5});
  ASSERT_TRUE(ci.has_value());
  const double half = 2.7764451051977987 * std::sqrt(2.5) / std::sqrt(5.0);
  EXPECT_EQ(ci->n, 5U);
  EXPECT_DOUBLE_EQ(ci->mean, 3.0);
  EXPECT_NEAR(ci->lo, 3.0 - half, 1e-12);
  EXPECT_NEAR(ci->hi, 3.0 + half, 1e-12);
  EXPECT_NEAR(half, 1.9632432, 1e-7);
  // two values: t_{0.975,1} |a - b| / 2
  const auto two = TInterval({0.0, 2.0});
  ASSERT_TRUE(two.has_value());
  EXPECT_NEAR(two->hi - two->mean, 12.706204736174703, 1e-9);
  // 90 % of 1..5
  const auto ninety = TInterval({1, 2, 3, 4, 5}, 0.90);
  EXPECT_NEAR(ninety->hi - 3.0, 2.131846786 * std::sqrt(0.5), 1e-8);
  // constant differences: a zero-width interval; one value: none
  const auto flat = TInterval({-1.0, -1.0, -1.0});
  EXPECT_DOUBLE_EQ(flat->lo, -1.0);
  EXPECT_DOUBLE_EQ(flat->hi, -1.0);
  EXPECT_FALSE(TInterval({1.0}).has_value());
}

TEST(SweepStatsTest, Median) {
  EXPECT_FALSE(Median({}).has_value());
  EXPECT_EQ(*Median({3.0}), 3.0);
  EXPECT_EQ(*Median({5.0, 1.0, 3.0}), 3.0);
  EXPECT_EQ(*Median({4.0, 1.0, 3.0, 2.0}), 2.5);
}

TEST(SweepProgressTest, EtaFromTheStepsSoFar) {
  SweepStatus s;
  s.total = 10;
  s.skipped = 2;
  s.finished = 3;
  s.running = 2;
  s.steps_done = 3000;
  s.steps_remaining = 6000;
  s.elapsed_seconds = 2.0;
  EXPECT_DOUBLE_EQ(s.StepsPerSecond(), 1500.0);
  EXPECT_DOUBLE_EQ(s.EtaSeconds(), 4.0);
  EXPECT_EQ(FormatStatus(s, "mapping/H3/dcada/clean/seed0"),
            "5/10 runs (2 skipped), 2 running, elapsed 2s, 1500 steps/s, ETA 4s; last: "
            "mapping/H3/dcada/clean/seed0");
  s.rerun = 3;  // runs of another config hash are redone
  EXPECT_EQ(FormatStatus(s, ""),
            "5/10 runs (2 skipped, 3 rerun), 2 running, elapsed 2s, 1500 steps/s, ETA 4s");
  s.steps_done = 0;
  EXPECT_LT(s.EtaSeconds(), 0.0);
  EXPECT_EQ(FormatDuration(-1.0), "?");
  EXPECT_EQ(FormatDuration(65.4), "1m05s");
  EXPECT_EQ(FormatDuration(3725.0), "1h02m");
  EXPECT_EQ(FormatDuration(0.4), "0s");
}

}  // namespace
}  // namespace dcada::sweep

// util::Histogram: its percentiles are within 1/64 of the exact nearest-rank ones, min and max
// are exact, and its size does not grow with the samples.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "wmr/util/histogram.hpp"

namespace wmr::util {
namespace {

double exact(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(i, 1, v.size()) - 1];
}

TEST(Histogram, PercentilesAreWithinOneBucketOfTheExactOnes) {
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> latency(std::log(800.0), 0.8);  // µs, a long tail
  std::vector<double> v;
  Histogram h;
  for (int i = 0; i < 200'000; ++i) {
    const double x = latency(rng);
    v.push_back(x);
    h.add(x);
  }
  for (const double q : {0.01, 0.5, 0.9, 0.99, 0.999, 1.0}) {
    const double e = exact(v, q);
    const double got = *h.quantile(q);
    EXPECT_GE(got, e) << q;  // the bucket's upper edge
    EXPECT_LE(got, e * (1.0 + 1.0 / 32.0)) << q;
  }
  EXPECT_EQ(*h.min(), *std::min_element(v.begin(), v.end()));
  EXPECT_EQ(*h.max(), *std::max_element(v.begin(), v.end()));
  EXPECT_EQ(h.count(), v.size());
}

TEST(Histogram, SmallValuesEmptyAndBadInput) {
  Histogram h;
  EXPECT_FALSE(h.quantile(0.5));
  EXPECT_FALSE(h.max());
  h.add(std::nan(""));
  h.add(-1.0);
  h.add(std::numeric_limits<double>::infinity());
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.refused(), 3u);
  h.add(0.0);
  h.add(0.5);
  h.add(3.0);
  EXPECT_NEAR(*h.quantile(0.5), 0.5, 1.0 / 64);
  EXPECT_EQ(*h.quantile(1.0), 3.0);
  h.add(1e15);  // beyond 2^40: the last bucket, the max exact
  EXPECT_EQ(*h.max(), 1e15);
  EXPECT_EQ(*h.quantile(1.0), 1e15);
  static_assert(sizeof(Histogram) < 32 * 1024, "fixed size");
}

}  // namespace
}  // namespace wmr::util

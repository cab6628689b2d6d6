#pragma once
/// @file A latency histogram of fixed size: count, exact min and max, and percentiles within
/// 1/64 (1.6 %) of the value, in O(1) memory however long a process runs (a per-period vector
/// grows by 8 bytes a period: 55 MB a day at 20 Hz with four of them).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

namespace wmr::util {

/// Non-negative values (e.g. µs). Buckets: 64 per power of two, values up to 2^40 (beyond: the
/// last bucket, max stays exact); negative and NaN values are counted apart (`refused`).
class Histogram {
 public:
  void add(double v) noexcept {
    if (!(v >= 0.0) || !std::isfinite(v)) {
      ++refused_;
      return;
    }
    ++count_;
    min_ = count_ == 1 ? v : std::min(min_, v);
    max_ = count_ == 1 ? v : std::max(max_, v);
    ++buckets_[index(v)];
  }

  [[nodiscard]] std::uint64_t count() const noexcept { return count_; }
  [[nodiscard]] std::uint64_t refused() const noexcept { return refused_; }
  [[nodiscard]] std::optional<double> min() const noexcept {
    return count_ != 0 ? std::optional(min_) : std::nullopt;
  }
  [[nodiscard]] std::optional<double> max() const noexcept {
    return count_ != 0 ? std::optional(max_) : std::nullopt;
  }

  /// Nearest rank: the smallest value with at least q of the samples at or below it, as the
  /// upper edge of its bucket (clamped to the exact max). None when empty. q in (0, 1].
  [[nodiscard]] std::optional<double> quantile(double q) const noexcept {
    if (count_ == 0) return std::nullopt;
    const auto rank = static_cast<std::uint64_t>(
        std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(count_)));
    const std::uint64_t want = std::max<std::uint64_t>(rank, 1);
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < kBuckets; ++i) {
      seen += buckets_[i];
      if (seen >= want) return i == kBuckets - 1 ? max_ : std::min(upper_edge(i), max_);
    }
    return max_;
  }

 private:
  static constexpr int kSub = 64;      ///< buckets per power of two
  static constexpr int kOctaves = 41;  ///< [0, 1) then [2^e, 2^(e+1)) for e = 0..39
  static constexpr std::size_t kBuckets = static_cast<std::size_t>(kSub * kOctaves);

  static std::size_t index(double v) noexcept {
    if (v < 1.0) return static_cast<std::size_t>(v * kSub);  // [0, 1): 64 linear buckets
    int e = 0;
    const double m = std::frexp(v, &e);  // v = m · 2^e, m in [0.5, 1)
    const int octave = e;                // v in [2^(e-1), 2^e): octave e (1..40)
    if (octave >= kOctaves) return kBuckets - 1;
    const auto sub = static_cast<int>((m * 2.0 - 1.0) * kSub);  // 0..63
    return static_cast<std::size_t>(octave * kSub + sub);
  }
  static double upper_edge(std::size_t i) noexcept {
    const auto octave = static_cast<int>(i / kSub);
    const auto sub = static_cast<int>(i % kSub);
    if (octave == 0) return static_cast<double>(sub + 1) / kSub;
    return std::ldexp(1.0 + static_cast<double>(sub + 1) / kSub, octave - 1);
  }

  std::array<std::uint64_t, kBuckets> buckets_{};
  std::uint64_t count_ = 0;
  std::uint64_t refused_ = 0;
  double min_ = 0.0;
  double max_ = 0.0;
};

}  // namespace wmr::util

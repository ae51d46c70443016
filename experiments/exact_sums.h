/// Exact accumulation of per-frame sums over trials (docs/design.md sections 6 and 10).
///
/// Per-frame sums over trials are kept as 128-bit integers counting units of 2^-72
/// (kFixedFractionBits): every term x is rounded once, alone, to round(x 2^72), so the sum of a
/// set of trials is the same integer in whatever order or grouping it is added (threads, shards,
/// resume). The resolution 2e-22 keeps ~10 significant digits of a 1e-12 term (squared rotation
/// errors of 1e-6 rad). Terms are clamped to |x| <= 2^32 = 4.3e9 (position errors stop near the
/// 100 m divergence threshold, so e e^T of a healthy frame is far below; a diverging frame's
/// clamped terms still mark it as huge; NEES above 4.3e9 is clamped too), which leaves 2^23 = 8e6
/// trials of headroom below 2^127. A frame whose error vector is not finite is left out of the
/// error sums (its count is not incremented); a frame whose NEES is not finite is left out of the
/// NEES sums (their own count).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "evaluation/consistency.h"

namespace viomc::experiments {

/// A fixed-point number: an integer count of 2^-kFixedFractionBits.
using Fixed = __int128;
constexpr int kFixedFractionBits = 72;
/// Largest |term| accumulated; larger terms are clamped to it.
constexpr double kFixedTermLimit = 4294967296.0;  // 2^32

/// round(x 2^72) of x clamped to [-2^32, 2^32]; x must be finite.
Fixed ToFixed(double x);
/// The nearest double of f 2^-72.
double FromFixed(Fixed f);
/// Decimal text of f, and back (throws core::InvalidInput naming `where`).
std::string FixedToText(Fixed f);
Fixed FixedFromText(const std::string& text, const std::string& where);

/// Exact sums of one frame over the trials that reached it.
struct FrameSums {
  int64_t error_count = 0;          ///< trials with a finite error at this frame
  std::array<Fixed, 45> sum_eeT{};  ///< upper triangle of sum e e^T, row by row
  int64_t nees_count = 0;           ///< trials with a finite NEES (pose and state) here
  Fixed sum_nees_pose = 0;
  Fixed sum_nees_state = 0;
};

/// The 49 comma-separated fields of a frame's sums (count, 45 sums, NEES count, 2 NEES sums), as
/// checkpoints and stats/ files hold them; and back (throws core::InvalidInput naming `where`).
std::string FrameSumsText(const FrameSums& s);
FrameSums ParseFrameSums(const std::string& line, const std::string& where);

/// Per-frame exact sums of one setting and estimator (mergeable by integer addition).
struct ExactSums {
  std::vector<FrameSums> frames;

  /// The contribution of one trial: its per-frame errors and NEES (same length).
  static ExactSums OfTrial(const std::vector<evaluation::Vec9>& errors,
                           const std::vector<evaluation::Nees>& nees);
  /// Adds another set of sums frame by frame (the longer length wins).
  void Add(const ExactSums& other);
  /// The same sums as doubles, for sample covariances.
  evaluation::ErrorMomentSums ToErrorMoments() const;
  /// The NEES sums as doubles, for average NEES.
  evaluation::NeesSums ToNeesSums() const;
  bool operator==(const ExactSums& other) const;
};

}  // namespace viomc::experiments

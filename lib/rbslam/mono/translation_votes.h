// TranslationVotes: the vote table over translation directions of Tomono (ICRA 2007), Eq. 5-6.
//
// For one rotation R, every pair i < j of epipolar-plane normals n_i = q1_i × R q2_i (Eq. 4)
// votes for t ∝ n_i × n_j (Eq. 5); the peak bin's count is the score G (Eq. 6, D0 a delta).
//
// Binning (no atan2, no normalisation, sign-free): a cube map folded by t ~ -t. The face is
// the axis of the largest |t_k| (3 faces); the two other components divided by the major
// one give u, v ∈ [-1, 1], which are invariant to the sign AND the length of t. They are
// warped to equal angles, u' = atan(u)·4/π (a polynomial, |error| < 0.1°), and quantised to
// `side` cells per face axis: a bin is about (90° / side)² on every face.
// Extra "skip" bins [3·side², 3·side² + 16): pairs with nearly parallel normals, or with a
// point explained by R alone (|n_i| tiny: its plane, hence t, is undefined); never a peak.
//
// The table stays all-zero between calls: VotePairs increments the bins it touches (tracking
// the running peak) and then clears them: exactly the touched bins, or the whole table by
// memset when that takes fewer (~32-byte) stores than one store per pair would.
// Kernel: pass 1 computes all pair bins branch-free in blocks of kVoteBlock over zero-padded
// arrays (auto-vectorised; on x86-64 Linux (GCC) also built for AVX2 and, by hand with 512-bit
// intrinsics, for AVX-512, dispatched with __builtin_cpu_supports; every version gives the same
// bins bit for bit; optimised builds only); pass 2 is the scalar histogram.
// Size: 24,612 bytes (3·64² + 16 uint16 counts + the side).
#pragma once

#include <cstdint>

#include "rbslam/base/status.h"
#include "rbslam/geometry/types.h"

namespace rbslam::mono {

/// Inner-loop block of the vote kernel [pairs].
inline constexpr std::int32_t kVoteBlock = 16;
/// Every NormalSet array must be readable (finite values) up to index count + kVotePad - 1,
/// and pair_bins writable up to count·(count-1)/2 + kVotePad - 1 [entries].
inline constexpr std::int32_t kVotePad = kVoteBlock;

/// Normals of one rotation, structure-of-arrays (count ≤ 64), padded by kVotePad.
struct NormalSet {
  const float* x = nullptr;         ///< n_i x components [-]
  const float* y = nullptr;         ///< n_i y components [-]
  const float* z = nullptr;         ///< n_i z components [-]
  const float* squared = nullptr;   ///< |n_i|² [-]
  const std::int32_t* zero = nullptr;  ///< 1 if |n_i| is below the parallax floor (skip), else 0 [-]
  std::int32_t count = 0;           ///< number of points [-]
  float parallel_sin_sq = 0.0f;     ///< skip pairs with sin²(angle(n_i, n_j)) below this [-]
};

/// Peak of one vote.
struct VotePeak {
  std::uint16_t count = 0;  ///< votes in the peak bin, G [pairs]
  std::uint16_t bin = 0;    ///< its index [-]
};

class TranslationVotes {
 public:
  static constexpr std::int32_t kMaxSide = 64;  ///< cells per face axis, at most [-]
  static constexpr std::int32_t kMinSide = 4;   ///< cells per face axis, at least [-]
  static constexpr std::uint32_t kMaxBins = 3u * kMaxSide * kMaxSide + 16u;  // + skip bins

  TranslationVotes();

  /// Sets the face side (cells per axis) from a bin width [rad]: ceil((π/2) / width),
  /// clamped to [kMinSide, kMaxSide]. InvalidArgument if the width is not finite and > 0.
  Status ConfigureBinWidth(float bin_rad);
  /// Sets the face side directly; InvalidArgument outside [kMinSide, kMaxSide].
  Status ConfigureSide(std::int32_t side);

  [[nodiscard]] std::int32_t side() const { return side_; }
  /// The first skip bin; every bin index ≥ skip_bin() is a skip bin.
  [[nodiscard]] std::uint16_t skip_bin() const { return static_cast<std::uint16_t>(3 * side_ * side_); }

  /// Votes every pair i < j of `normals` (Eq. 5) and returns the peak (skip bins excluded;
  /// ties: the bin that reached the count first). pair_bins receives the bin of each pair, i-major order
  /// ((0,1), (0,2), ..., (1,2), ...); it must hold count·(count-1)/2 + kVotePad entries.
  VotePeak VotePairs(const NormalSet& normals, std::uint16_t* pair_bins);

  /// Bin of direction t (t ≠ 0; the sign of t does not matter).
  [[nodiscard]] std::uint16_t BinOf(const Vec3f& t) const;
  /// Unit direction of a bin's centre (one of its two signs); zero for the skip bin.
  [[nodiscard]] Vec3f BinDirection(std::uint16_t bin) const;

 private:
  std::uint16_t counts_[kMaxBins];
  std::int32_t side_ = 45;
};
namespace internal {
/// Pass 1 of VotePairs in its portable form (the baseline ISA's code): the reference the
/// dispatched kernels are tested against. Returns the number of pairs.
std::int32_t PairBinsPortable(const NormalSet& normals, std::int32_t side,
                              std::uint16_t* pair_bins);
/// Pass 1 as VotePairs runs it (the version picked for this CPU), for tests and benchmarks.
std::int32_t PairBinsDispatched(const NormalSet& normals, std::int32_t side,
                                std::uint16_t* pair_bins);
/// Name of the version PairBinsDispatched runs on this CPU.
const char* PairBinsIsa();
}  // namespace internal

static_assert(sizeof(TranslationVotes) <= 24612, "TranslationVotes budget: 24,612 bytes");

}  // namespace rbslam::mono

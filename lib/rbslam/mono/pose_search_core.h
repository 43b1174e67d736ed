// PoseSearchCore: the capacity-independent engine of PoseSearch (pose_search.h). It owns the
// vote table and the per-cell score array; the per-point and per-hypothesis buffers are
// supplied by PoseSearch<kMaxPoints, kMaxHypotheses> through PoseSearchBuffers, so every
// capacity shares this code (the IVector idea).
// Size: 24,612 (TranslationVotes) + 2·kMaxRotationCells (scores: 32 KB on hosts, 8 KB on
// bare metal) + 26 KB (coarse-to-fine lists) + 16 bytes: 84,012 bytes on x86-64 hosts.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rbslam/base/span.h"
#include "rbslam/base/status.h"
#include "rbslam/geometry/types.h"
#include "rbslam/mono/motion_hypothesis.h"
#include "rbslam/mono/pose_search_config.h"
#include "rbslam/mono/rotation_grid.h"
#include "rbslam/mono/translation_votes.h"

namespace rbslam::mono {

/// Most grid cells one full-grid search may have (the ±10° / 1° grid has 9,261).
#if defined(RBSLAM_BARE_METAL) && RBSLAM_BARE_METAL
inline constexpr std::uint32_t kMaxRotationCells = 4096;
#else
inline constexpr std::uint32_t kMaxRotationCells = 16384;
#endif

/// Fewest correspondences a search accepts (5 DoF).
inline constexpr std::size_t kPoseSearchMinPoints = 5;

/// Float buffer lanes per point (SoA): q1 xyz, q2 xyz, n xyz, |n|².
inline constexpr std::size_t kPoseSearchFloatsPerPoint = 10;

/// Caller-owned buffers (views into PoseSearch's arrays).
struct PoseSearchBuffers {
  float* floats = nullptr;              ///< kPoseSearchFloatsPerPoint × lane_stride [-]
  std::int32_t* zero = nullptr;         ///< lane_stride flags [-]
  std::uint16_t* pair_bins = nullptr;   ///< point_capacity·(point_capacity-1)/2 + kVotePad [-]
  std::size_t point_capacity = 0;       ///< ≤ 64 [points]
  std::size_t lane_stride = 0;          ///< point_capacity + kVotePad [floats]
  RotationCandidate* candidates = nullptr;  ///< hypothesis_capacity entries [-]
  MotionHypothesis* hypotheses = nullptr;   ///< hypothesis_capacity entries [-]
  std::size_t hypothesis_capacity = 0;      ///< [-]
};

class PoseSearchCore {
 public:
  /// Full grid (steps 1-6). On success fills buffers.candidates[0, *candidate_count) (raw
  /// step-3 output, best score first) and buffers.hypotheses[0, *hypothesis_count) (lowest
  /// robust_cost first).
  /// Status: OutOfRange (N > capacity or grid too large), InvalidArgument (N < 5, NaN/inf or
  /// zero-length bearings, bad config/region), NotFound (maximum score < min_score, or no
  /// hypothesis keeps min_inliers inliers: e.g. all outliers). On error the caller's published
  /// results are not touched (only the scratch buffers are).
  Status Search(Span<const Vec3f> q1, Span<const Vec3f> q2, const RotationSearchRegion& region,
                const PoseSearchConfig& config, const PoseSearchBuffers& buffers,
                std::size_t* candidate_count, std::size_t* hypothesis_count);

  /// Coarse-to-fine variant (see CoarseToFineConfig); same contract.
  Status SearchCoarseToFine(Span<const Vec3f> q1, Span<const Vec3f> q2,
                            const RotationSearchRegion& region, const PoseSearchConfig& config,
                            const CoarseToFineConfig& c2f, const PoseSearchBuffers& buffers,
                            std::size_t* candidate_count, std::size_t* hypothesis_count);

  /// Rotations scored by the last successful search (9,261 for the default full grid).
  [[nodiscard]] std::uint32_t rotations_scored() const { return rotations_scored_; }

  /// A scored lattice cell: offsets from the grid centre and score G.
  struct Scored {
    std::int16_t offset[3];  ///< roll, pitch, yaw offsets [grid steps; half steps in c2f]
    std::uint16_t score;     ///< G [pairs]
  };
  /// Most cells one coarse-to-fine level may score (level 0, or blocks + half steps).
  static constexpr std::uint32_t kMaxSparseCells = 1536;

 private:
  Status Validate(Span<const Vec3f> q1, Span<const Vec3f> q2, const PoseSearchConfig& config,
                  const PoseSearchBuffers& buffers) const;
  /// Loads `count` of the matches (all, or an evenly spread subset) into the SoA lanes.
  void Load(Span<const Vec3f> q1, Span<const Vec3f> q2, const PoseSearchBuffers& buffers,
            std::size_t count);
  VotePeak ScoreRotation(const Mat3f& camera1_R_camera2, float zero_parallax_rad,
                         float parallel_sin_sq, const PoseSearchBuffers& buffers);
  Status Prepare(Span<const Vec3f> q1, Span<const Vec3f> q2, const RotationSearchRegion& region,
                 const PoseSearchConfig& config, const PoseSearchBuffers& buffers,
                 RotationGrid* grid);
  /// Steps 3-6 for best[0, count): the first `n_above` (above h1) are refined fully, the
  /// others (refine_local_maxima) are dropped after the first pass if they keep fewer than
  /// min_inliers inliers. buffers.hypotheses[0, kept) already holds hypotheses of the cells
  /// done[0, n_done), which are not refined again. Returns the hypothesis count.
  std::size_t Finish(const RotationGrid& grid, const PoseSearchConfig& config,
                     const PoseSearchBuffers& buffers, const Scored* best, std::size_t count,
                     std::int32_t offset_den, std::size_t n_above, std::size_t kept = 0,
                     const Scored* done = nullptr, std::size_t n_done = 0);

  TranslationVotes votes_;
  std::uint16_t cell_scores_[kMaxRotationCells];
  Scored sparse_[2][kMaxSparseCells];
  Scored best_[256];
  std::int32_t n_ = 0;
  std::uint32_t rotations_scored_ = 0;
};
static_assert(sizeof(PoseSearchCore) <= sizeof(TranslationVotes) + 2 * kMaxRotationCells +
                                            2 * 8 * PoseSearchCore::kMaxSparseCells + 8 * 256 + 16,
              "PoseSearchCore budget");

}  // namespace rbslam::mono

// PoseSearchCore::Finish: steps 3-6 for each candidate (re-vote, refine, outliers,
// cheirality, degeneracy, flags, ranking).
#include "rbslam/mono/pose_search_core.h"

#include <algorithm>
#include <cmath>

#include "rbslam/geometry/numeric.h"
#include "rbslam/mono/bearing_set.h"
#include "rbslam/mono/cheirality.h"
#include "rbslam/mono/epipolar_error.h"
#include "rbslam/mono/hypothesis_refinement.h"
#include "rbslam/mono/pose_search_internal.h"

namespace rbslam::mono {

using namespace internal;  // NOLINT: the internal helpers of this module

namespace {

// Two refined hypotheses closer than this are one motion (neighbouring cells refined into the
// same optimum): the worse one is dropped, so that a Gaussian-mixture motion model does not count
// it twice. 0.05° is far below the grid step and the refinement's precision (σ ≈ 0.1-0.3°).
constexpr float kDuplicateRotationRad = 0.05f * Constants<float>::kPi / 180.0f;
constexpr float kDuplicateTranslationCos = 0.99996f;  // cos(0.5°)

bool SameMotion(const MotionHypothesis& a, const MotionHypothesis& b) {
  if (((a.flags ^ b.flags) & kHypothesisDegenerate) != 0) return false;
  const float angle = (a.camera1_R_camera2.Inverse() * b.camera1_R_camera2).Log().norm();
  if (!(angle < kDuplicateRotationRad)) return false;
  return (a.flags & kHypothesisDegenerate) != 0 ||
         a.camera1_t_camera2.dot(b.camera1_t_camera2) > kDuplicateTranslationCos;
}

// Inserts `hyp` into list[0, *count), kept sorted by MSAC cost (lowest first; ties keep the
// vote order) and free of duplicates (SameMotion: the cheaper one stays, with the union of
// their kHypothesisAtRegionEdge flags: the motion was reached from a boundary cell), at most
// `cap` long.
void InsertByCost(const MotionHypothesis& hyp_in, MotionHypothesis* list, std::size_t* count,
                  std::size_t cap) {
  MotionHypothesis hyp = hyp_in;
  for (std::size_t j = 0; j < *count; ++j) {
    if (!SameMotion(list[j], hyp)) continue;
    const std::uint8_t edge = (list[j].flags | hyp.flags) & kHypothesisAtRegionEdge;
    if (list[j].robust_cost <= hyp.robust_cost) {  // a cheaper duplicate is listed
      list[j].flags = static_cast<std::uint8_t>(list[j].flags | edge);
      return;
    }
    hyp.flags = static_cast<std::uint8_t>(hyp.flags | edge);
    for (std::size_t k = j + 1; k < *count; ++k) list[k - 1] = list[k];  // replaced below
    --*count;
    break;
  }
  std::size_t pos = *count;
  while (pos > 0 && list[pos - 1].robust_cost > hyp.robust_cost) --pos;
  if (pos >= cap) return;
  const std::size_t last = *count < cap ? *count : cap - 1;
  for (std::size_t k = last; k > pos; --k) list[k] = list[k - 1];
  list[pos] = hyp;
  if (*count < cap) ++*count;
}

}  // namespace

std::size_t PoseSearchCore::Finish(const RotationGrid& grid, const PoseSearchConfig& config,
                                   const PoseSearchBuffers& buffers, const Scored* best,
                                   std::size_t count, std::int32_t offset_den,
                                   std::size_t n_above, std::size_t kept, const Scored* done,
                                   std::size_t n_done) {
  RBSLAM_ASSERT(offset_den >= 1);
  const float inv_den = 1.0f / static_cast<float>(offset_den);
  const BearingSet bearings = Bearings(buffers, n_);
  votes_.ConfigureBinWidth(config.translation_bin_rad).IgnoreError();  // validated before
  const float zero_parallax = config.zero_parallax_steps * grid.step_rad;
  const float par = Square(std::sin(config.min_normal_angle_rad));
  const float* nx = LanePtr(buffers, kNx);
  const float* ny = LanePtr(buffers, kNy);
  const float* nz = LanePtr(buffers, kNz);
  // Up to `count` cells are refined (more than the capacity with refine_local_maxima); the
  // cheapest `cap` distinct hypotheses are kept.
  const std::size_t cap = std::min<std::size_t>(config.max_hypotheses, buffers.hypothesis_capacity);
  std::size_t written = std::min(kept, cap);
  for (std::size_t h = 0; h < count; ++h) {
    const Vec3f off = inv_den * Vec3f(static_cast<float>(best[h].offset[0]),
                                      static_cast<float>(best[h].offset[1]),
                                      static_cast<float>(best[h].offset[2]));
    const Vec3f rpy = grid.RollPitchYawAt(off);
    const So3f R_grid = So3f::FromRollPitchYaw(rpy[0], rpy[1], rpy[2]);
    const Mat3f Rm = R_grid.matrix();
    // Re-vote this rotation to recover its peak bin, the pairs in it and their mean direction.
    const VotePeak peak = ScoreRotation(Rm, zero_parallax, par, buffers);
    std::int32_t participation[64] = {};
    const Vec3f bin_dir = votes_.BinDirection(peak.bin);
    Vec3f t_sum = Vec3f::Zero();
    std::int32_t k = 0;
    for (std::int32_t i = 0; i + 1 < n_; ++i) {
      for (std::int32_t j = i + 1; j < n_; ++j, ++k) {
        if (buffers.pair_bins[k] != peak.bin) continue;
        ++participation[i];
        ++participation[j];
        const Vec3f t = Vec3f(nx[i], ny[i], nz[i]).cross(Vec3f(nx[j], ny[j], nz[j])).normalized();
        t_sum += t.dot(bin_dir) >= 0.0f ? t : Vec3f(-t);
      }
    }
    std::uint64_t vote_mask = 0;
    for (std::int32_t i = 0; i < n_; ++i) {
      if (participation[i] >= 2) vote_mask |= Bit(i);
    }
    const Vec3f t_vote = t_sum.squaredNorm() > 0.0f ? Vec3f(t_sum.normalized()) : bin_dir;

    if (h < buffers.hypothesis_capacity) {  // the published step-3 list: the best by score
      RotationCandidate& cand = buffers.candidates[h];
      cand.camera1_R_camera2 = R_grid;
      cand.roll_pitch_yaw = rpy;
      cand.camera1_t_camera2 = t_vote;
      cand.score = peak.count;
      cand.peak_bin = peak.bin;
    }

    bool refined_before = false;
    for (std::size_t d = 0; d < n_done && !refined_before; ++d) {
      refined_before = done[d].offset[0] == best[h].offset[0] &&
                       done[d].offset[1] == best[h].offset[1] &&
                       done[d].offset[2] == best[h].offset[2];
    }
    if (refined_before) continue;  // its hypothesis is in the list already (or was dropped)
    const bool extra = h >= n_above;  // below h1: listed by refine_local_maxima only

    MotionHypothesis hyp;
    hyp.score = best[h].score;
    hyp.camera1_R_camera2 = R_grid;
    hyp.camera1_t_camera2 = t_vote;
    std::uint64_t mask = vote_mask;
    // Unrefined covariance: the grid and bin quantisation (uniform: width² / 12).
    hyp.covariance.setZero();
    for (int d = 0; d < 3; ++d) hyp.covariance(d, d) = grid.step_rad * grid.step_rad / 12.0f;
    for (int d = 3; d < 5; ++d) {
      hyp.covariance(d, d) = config.translation_bin_rad * config.translation_bin_rad / 12.0f;
    }
    // The refinement's start: the peak bin's points, or (seed_threshold_scale > 0) the points
    // near their epipolar planes at this cell's rotation and the peak's direction, which at
    // 50-70 % outliers holds more of the inliers than the peak bin (mostly outlier pairs).
    // A cell above h1 is refined from both starts (the wider one can also take in outliers
    // near the epipolar lines and settle in a wrong basin), the cheaper result kept; a cell
    // below h1 (refine_local_maxima) only from the wider one.
    std::uint64_t starts[2] = {vote_mask, 0};
    int n_starts = 1;
    if (config.seed_threshold_scale > 0) {
      const std::uint64_t near = SelectInliers(
          bearings, Rm, t_vote,
          static_cast<float>(config.seed_threshold_scale) * config.outlier_threshold_rad);
      if (PopCount(near) >= 5 && near != vote_mask) {
        if (extra) {
          starts[0] = near;
        } else {
          starts[1] = near;
          n_starts = 2;
        }
      }
    }
    if (extra && PopCount(starts[0]) < 5) continue;  // nothing to refine: cannot qualify
    if (config.refine) {
      const MotionHypothesis start = hyp;
      MotionHypothesis kept_hyp = hyp;
      std::uint64_t kept_mask = vote_mask;
      float kept_cost = 0.0f;
      bool have = false;
      for (int si = 0; si < n_starts; ++si) {
        hyp = start;
        std::uint64_t m = starts[si];
        bool hopeless = false;
        for (int pass = 0; pass < 3 && PopCount(m) >= 5; ++pass) {
          RefinedMotion rm;
          // An extra candidate's first pass is a screen: at most 5 iterations.
          const std::int32_t iterations =
              extra && pass == 0 ? std::min<std::int32_t>(config.refinement_iterations, 5)
                                 : config.refinement_iterations;
          const Status st = RefineMotion(bearings, m, hyp.camera1_R_camera2,
                                         hyp.camera1_t_camera2, iterations,
                                         config.bearing_sigma_rad, &rm);
          if (!st.ok() && st.code() != StatusCode::kInternal) break;
          hyp.camera1_R_camera2 = rm.camera1_R_camera2;
          hyp.camera1_t_camera2 = rm.camera1_t_camera2;
          if (st.ok()) hyp.covariance = rm.covariance;
          hyp.flags |= kHypothesisRefined;
          // Step 5: outliers by Sampson error over all points.
          const std::uint64_t next = SelectInliers(bearings, rm.camera1_R_camera2.matrix(),
                                                   rm.camera1_t_camera2,
                                                   config.outlier_threshold_rad, &hyp.rms_error);
          const bool same = next == m;
          m = next;
          // An extra candidate that keeps too few inliers after a pass is not pursued (cost).
          hopeless = extra && PopCount(m) < config.min_inliers;
          if (same || hopeless) break;
        }
        if (hopeless) continue;
        const float cost =
            n_starts > 1 ? RobustCost(bearings, hyp.camera1_R_camera2.matrix(),
                                      hyp.camera1_t_camera2, config.outlier_threshold_rad, false)
                         : 0.0f;
        if (!have || cost < kept_cost) {
          have = true;
          kept_cost = cost;
          kept_hyp = hyp;
          kept_mask = m;
        }
      }
      if (!have) continue;
      hyp = kept_hyp;
      mask = kept_mask;
    }
    hyp.median_parallax = MedianParallax(bearings, mask, hyp.camera1_R_camera2.matrix());
    // With the wider start: a low-parallax hypothesis whose inliers a pure rotation explains
    // (median parallax at the best rotation alone within degenerate_parallax_rad) is
    // degenerate too. On near-still matches the wider start otherwise lets a rotation off by a
    // few tenths of a degree plus a translation fitted to the noise pass the parallax test at
    // its own R and outrank the pure rotation.
    if (config.seed_threshold_scale > 0 && config.refine &&
        hyp.median_parallax > config.degenerate_parallax_rad &&
        hyp.median_parallax < config.low_parallax_rad && PopCount(mask) >= 2) {
      RefinedMotion rr;
      if (RefineRotation(bearings, mask, hyp.camera1_R_camera2, config.refinement_iterations,
                         config.bearing_sigma_rad, &rr).ok()) {
        const float p = MedianParallax(bearings, mask, rr.camera1_R_camera2.matrix());
        if (p <= config.degenerate_parallax_rad) {
          hyp.camera1_R_camera2 = rr.camera1_R_camera2;
          hyp.median_parallax = p;
        }
      }
    }
    if (hyp.median_parallax <= config.degenerate_parallax_rad) {
      // Pure rotation: the inliers are explained by R alone, t is undefined (not returned).
      hyp.flags |= kHypothesisDegenerate;
      hyp.camera1_t_camera2 = Vec3f::Zero();
      hyp.covariance(3, 3) = kUndefinedDirectionVariance;
      hyp.covariance(4, 4) = kUndefinedDirectionVariance;
      for (int d = 0; d < 3; ++d) {
        hyp.covariance(d, 3) = hyp.covariance(3, d) = 0.0f;
        hyp.covariance(d, 4) = hyp.covariance(4, d) = 0.0f;
      }
      hyp.covariance(3, 4) = hyp.covariance(4, 3) = 0.0f;
      if (config.refine) {
        std::uint64_t m = SelectRotationInliers(bearings, hyp.camera1_R_camera2.matrix(),
                                                config.outlier_threshold_rad);
        for (int pass = 0; pass < 2 && PopCount(m) >= 2; ++pass) {
          RefinedMotion rm;
          if (!RefineRotation(bearings, m, hyp.camera1_R_camera2, config.refinement_iterations,
                              config.bearing_sigma_rad, &rm).ok()) {
            break;
          }
          hyp.camera1_R_camera2 = rm.camera1_R_camera2;
          hyp.covariance = rm.covariance;
          hyp.flags |= kHypothesisRefined;
          m = SelectRotationInliers(bearings, rm.camera1_R_camera2.matrix(),
                                    config.outlier_threshold_rad, &hyp.rms_error);
          mask = m;
        }
      }
      hyp.median_parallax = MedianParallax(bearings, mask, hyp.camera1_R_camera2.matrix());
    } else {
      // Cheirality fixes the sign of t.
      const CheiralityCount cc =
          CountInFront(bearings, mask, hyp.camera1_R_camera2.matrix(), hyp.camera1_t_camera2);
      if (cc.negative > cc.positive) {
        hyp.camera1_t_camera2 = -hyp.camera1_t_camera2;
        // TangentBasis(-t) = [-b1, b2]: flip the sign of the dτ1 row and column.
        hyp.covariance.row(3) *= -1.0f;
        hyp.covariance.col(3) *= -1.0f;
      }
      if (2 * std::max(cc.positive, cc.negative) < cc.tested || cc.tested == 0) {
        hyp.flags |= kHypothesisCheiralityFailed;
      }
      if (hyp.median_parallax < config.low_parallax_rad) hyp.flags |= kHypothesisLowParallax;
    }
    hyp.inlier_mask = mask;
    hyp.inlier_count = static_cast<std::uint8_t>(PopCount(mask));
    if (hyp.inlier_count < config.min_inliers) continue;  // not a motion: dropped
    if (config.drop_cheirality_failed && (hyp.flags & kHypothesisCheiralityFailed) != 0) continue;
    hyp.robust_cost = RobustCost(bearings, hyp.camera1_R_camera2.matrix(), hyp.camera1_t_camera2,
                                 config.outlier_threshold_rad,
                                 (hyp.flags & kHypothesisDegenerate) != 0);
    bool at_edge = false;
    for (int d = 0; d < 3; ++d) {
      const std::int32_t edge = grid.half_count[d] * offset_den;
      at_edge = at_edge || (edge > 0 && (best[h].offset[d] >= edge || best[h].offset[d] <= -edge));
    }
    if (at_edge) hyp.flags |= kHypothesisAtRegionEdge;
    // A cell below h1 (refine_local_maxima) adds a hypothesis only if it is cheaper than every
    // one so far: it can take the lead, but does not pad the list with secondary modes.
    if (extra && written > 0 && !(hyp.robust_cost < buffers.hypotheses[0].robust_cost)) continue;
    InsertByCost(hyp, buffers.hypotheses, &written, cap);
  }
  return written;
}

}  // namespace rbslam::mono

// Parameters of PoseSearch (Tomono, ICRA 2007, Sec. III). Defaults are the paper's unless a field says otherwise.
// Size: PoseSearchConfig 48 bytes (budget; 44 used), CoarseToFineConfig 20 bytes.
#pragma once

#include <cstdint>

#include "rbslam/mono/rotation_grid.h"

namespace rbslam::mono {

struct PoseSearchConfig {
  float h1 = 0.7f;  ///< keep rotations whose score exceeds h1 × the maximum score (step 3), (0, 1) [-]
  /// Width of a translation-direction bin (cube-map face of 90° split in equal angles, see
  /// translation_votes.h); the face side is ceil(90° / width), clamped to [4, 64] cells [rad].
  /// 2° is kept for the 1° grid: 3-4° bins (or 2×2 soft splatting) lifted low-parallax
  /// scenes by a few points but lowered wide-parallax ones at 70 % outliers (more chance
  /// clusters). Step 3 is limited by the grid step against the parallax, not by the bin.
  float translation_bin_rad = DegToRad(2.0f);
  std::uint16_t min_score = 10;  ///< a maximum score below this → NotFound (10 = C(5,2)) [pairs]
  /// Hypotheses with fewer inliers after step 5 are dropped; none left → NotFound. (Random
  /// matches do reach vote scores of ~30 for N = 50: their normals cluster.) A 5-DoF model fits
  /// any 5 matches exactly and 40 random matches left 8 within the outlier threshold, so 12. [-]
  std::uint8_t min_inliers = 12;
  std::uint8_t max_hypotheses = 16;  ///< hypotheses kept (≤ the PoseSearch capacity) [-]
  /// Step 3 also hands the best `refine_local_maxima` local maxima to steps 4-5 whatever their
  /// score against h1 (0: only those above h1, as the paper). Such a cell is screened (first
  /// pass of at most 5 iterations, dropped below min_inliers) and its hypothesis is kept only
  /// if its MSAC cost is lower than that of every hypothesis so far (it can become the best;
  /// it does not add secondary modes). At 40-60 % outliers the true rotation's local maximum
  /// is often below h1 but among the first few dozen (examples/fig3/README.md) [-].
  std::uint8_t refine_local_maxima = 24;
  /// The full grid (PoseSearch::Search) refines max(refine_local_maxima, this) local maxima
  /// when refine_local_maxima > 0 (0 there keeps the paper's step 3 for both searches). Its
  /// list of local maxima is longer than the coarse-to-fine search's, and the true rotation's
  /// cell ranks lower in it at 50-70 % outliers: 64 lifted its best refined hypothesis by 14-19
  /// points at 50-60 % outliers for ~1 % of its time (examples/fig3/README.md) [-].
  std::uint8_t full_grid_local_maxima = 255;
  std::uint8_t nms_radius_cells = 1;  ///< NMS over a (2r+1)³ cell neighbourhood [cells]
  /// Steps 4-5 of a cell start from the points of its peak bin (0, the paper) or, with K > 0,
  /// also from the points whose Sampson error at the cell's rotation and its peak's mean
  /// direction is at most K × outlier_threshold_rad (when at least 5): a cell above h1 is
  /// refined from both starts and keeps the cheaper result, a cell below h1
  /// (refine_local_maxima) only from the wider one; and a low-parallax hypothesis whose
  /// inliers a pure rotation explains is made degenerate. At 50-70 % outliers the truth's peak
  /// bin holds mostly pairs with an outlier while its direction keeps most inliers within
  /// 4 × 0.005 rad: with 4, Fig. 3 gains 4-19 points at 50-70 % outliers (full grid and
  /// coarse-to-fine). Off by default: it costs the coarse-to-fine search 5-8 % more time, and
  /// on New Tsukuba at 640×480 it made both filters worse (mean ATE of seeds 1-8: +0.06 %
  /// coarse-to-fine, +0.05 % full grid) (examples/fig3/README.md) [-].
  std::uint8_t seed_threshold_scale = 0;
  /// Pairs whose epipolar-plane normals are closer than this angle are skipped (Eq. 5 is
  /// ill-conditioned) [rad].
  float min_normal_angle_rad = DegToRad(3.0f);
  /// A point whose angle between q1 and R q2 is below zero_parallax_steps × grid step has an
  /// undefined epipolar plane at this R: its pairs are skipped [grid steps].
  float zero_parallax_steps = 0.5f;
  float outlier_threshold_rad = 0.005f;  ///< Sampson error above this → outlier (step 5) [rad]
  float bearing_sigma_rad = 0.0017f;     ///< std of one bearing's error, for the covariance [rad]
  float low_parallax_rad = DegToRad(1.0f);  ///< median inlier parallax below → kLowParallax [rad]
  /// Median inlier parallax (angle between q1 and R q2) at or below this → the inliers are
  /// explained by R alone: kHypothesisDegenerate, t not returned [rad].
  float degenerate_parallax_rad = 0.005f;
  std::uint8_t refinement_iterations = 10;  ///< Gauss-Newton/LM iterations per pass (step 4) [-]
  bool refine = true;  ///< run steps 4-5 (false: grid rotation + bin direction, inliers by vote) [-]
  /// Drop hypotheses whose inliers do not triangulate in front of both cameras for either
  /// sign of t (kHypothesisCheiralityFailed): not a physical motion [-].
  bool drop_cheirality_failed = true;
};
static_assert(sizeof(PoseSearchConfig) <= 48, "PoseSearchConfig budget: 48 bytes");

/// Coarse-to-fine (PoseSearch::SearchCoarseToFine). Level 0 scores the region's lattice at
/// spacing 2^(levels-1) steps (11³ = 1,331 cells at 2° for ±10° at 1°, levels = 2; 5³ = 125
/// at 4° for levels = 3); each next level scores the 3×3×3 block at half the spacing around
/// each of the best `cells_per_level` cells of the level above (`last_level_cells` into the
/// last one); the last integer level has the region's step, so every cell it scores is a cell
/// of the full grid, voted with the same bins (the score can differ by a vote or two: Search
/// builds R by an angle-addition recurrence, this by FromRollPitchYaw). Optionally the 26
/// half-step neighbours of its best `half_step_cells` cells are scored too (same bins). A
/// level at spacing 2^k steps votes with bins coarse_bin_scale^k and a parallax floor
/// coarse_zero_parallax_scale^k times the fine ones. Every level votes with all N(N-1)/2
/// pairs unless coarse_points < N (then the levels above the last use an evenly spread
/// subset; measured: 25 of 50 saves 1/3 of the time but loses up to 15 points at 30-50 %
/// outliers, so it is off by default).
/// Then (refined_blocks > 0) the 3³ lattice blocks around the nearest cells of the best
/// refined hypotheses are scored, and step 3 and the refinement run again over the extended
/// list: this places fine cells where the refinement, not the coarse vote, says the pose is
/// (measured: step-3 success ×1.2-2, best refined +1-3 points, +0.3 ms).
/// With 2 levels the level-0 local maxima after the first cells_per_level (at most
/// lattice_maxima) are also scored alone with the fine bins and refined (PoseSearchConfig::
/// refine_local_maxima + lattice_maxima local maxima go to steps 4-5): at 50-70 % outliers the
/// true rotation's lattice node is often a low-ranked local maximum, and one vote plus a
/// screened refinement reaches it for less than a 27-cell block (examples/fig3/README.md).
/// Worst-case rotations scored (each cell at most once per level):
///   cells(level 0) + (levels - 2) × cells_per_level × 27 + last × 27 + half_step_cells × 26
///   + refined_blocks × 27 + (levels == 2 ? lattice_maxima : 0),
/// last = last_level_cells or cells_per_level. On ±10° at 1° (9,261 cells):
///   default (2 levels, 24 local maxima)  1,331 + 24·27 + 27 = 2,006  (~1/4.6 of the full grid)
///   HighOutliers() (16 + ≤ 100 alone)    1,331 + 16·27 + 27 + 100 = 1,890
///   Balanced() (3 levels, 24 by score)     125 + 2·24·27 + 27 = 1,448
///   Fast() (3 levels, 4 local maxima)      125 + 2·4·27 + 27 = 368.
/// How they differ from the full grid (examples/fig3, 200 trials per cell, see its README): a
/// 1° maximum whose coarse ancestors do not rank is never scored. At ~2° parallax the vote is
/// sharp in rotation, so a 4° lattice (Balanced) says little about where the 1° maximum is:
/// its best-refined success is within a few points of the full grid's at σ = 0.5 px but up to
/// ~10 points below at σ = 0, 30-50 % outliers. The default's 2° lattice (its 24 best local
/// maxima: NMS spreads them over distinct modes; by score alone they crowd around 2-3 outlier
/// clusters at 60-70 % outliers) is level with the full grid at 10-30 % outliers and up to 46
/// points below it at 40-70 %, where the full grid refines 255 local maxima; HighOutliers()
/// halves that gap (examples/fig3/README.md).
/// Step 3 lists more candidates than the full grid (h1 0.5, NMS over scored cells only), so its
/// step-3 row is not comparable one to one.
/// Level 0 must fit PoseSearchCore::kMaxSparseCells (1,536), else OutOfRange: the default's
/// 2-step lattice covers regions up to ±11 steps per axis (11³ = 1,331 cells; ±12 has 13³);
/// Balanced() and Fast() (a 4-step lattice) cover every cubic region the grid allows; only long
/// single-axis regions on the host (e.g. ±3,000 steps of yaw alone) exceed them. Both searches
/// index the score array over the whole region, so on bare metal a region must fit
/// kMaxRotationCells (4,096: ±7° at 1°; the ±10° default is OutOfRange there).
/// Size: 20 bytes.
struct CoarseToFineConfig {
  std::uint8_t levels = 2;            ///< number of integer-step levels, 2..6 [-]
  std::uint8_t cells_per_level = 24;  ///< cells refined from one level to the next [-]
  std::uint8_t last_level_cells = 0;  ///< cells refined into the last level (0: cells_per_level) [-]
  std::uint8_t half_step_cells = 0;   ///< last-level cells whose half-step neighbours are scored [-]
  /// Best refined hypotheses whose nearest lattice cell gets its 3³ block scored, followed by
  /// step 3 and the refinement again over the extended list (0: none) [-].
  std::uint8_t refined_blocks = 1;
  /// Matches voting on the levels above the last (an evenly spread subset; 0 or ≥ N: all) [-].
  std::uint8_t coarse_points = 0;
  /// Level-0 local maxima after the first cells_per_level (2 levels only: level 0 is then the
  /// lattice of the last level's step) that are scored as single cells with the fine bins,
  /// and the step-3 list refines refine_local_maxima + lattice_maxima local maxima (at most
  /// 255; 0: neither). Off by default (HighOutliers() turns it on): it lifts 40-70 % outliers
  /// on Fig. 3, but moved the monocular filter's ATE on New Tsukuba (640×480) from
  /// 0.28-0.42 % to 0.42-0.93 % [-].
  std::uint8_t lattice_maxima = 0;
  /// Pick each level's best cells among its local maxima (NMS over one spacing, true; level 0
  /// by index neighbours, LatticeNms) or by score alone (false: neighbouring cells can all be
  /// refined) [-].
  bool coarse_nms = true;
  float coarse_bin_scale = 1.5f;  ///< bin width factor per doubling of the spacing, 1..4 [-]
  /// Parallax-floor (zero_parallax_steps) factor per doubling of the spacing, 0..4 [-].
  float coarse_zero_parallax_scale = 1.0f;
  /// Step-3 threshold h1 on the last level's cells, [0, 1) (0: PoseSearchConfig::h1) [-].
  float final_h1 = 0.5f;

  /// The default with the level-0 lattice maxima (16 blocks + at most 100 lattice cells alone):
  /// at most 1,890 rotations on ±10° (about the default's time); on Fig. 3 +9-19 points at
  /// 40-60 % outliers, none lost at 10-30 % (examples/fig3/README.md).
  static CoarseToFineConfig HighOutliers() {
    CoarseToFineConfig c;
    c.cells_per_level = 16;
    c.lattice_maxima = 100;
    return c;
  }

  /// The earlier default: the 4° lattice (3 levels), best cells by score alone. At most 1,448
  /// rotations on ±10°; up to ~10 points below the full grid's best refined at σ = 0.
  static CoarseToFineConfig Balanced() {
    CoarseToFineConfig c;
    c.levels = 3;
    c.coarse_nms = false;
    return c;
  }

  /// The first coarse-to-fine setting (4 local maxima per level, bins and parallax floor doubled per level,
  /// h1 = 0.7) plus one refined block: at most 368 rotations on ±10° (~1 ms), but up to ~35
  /// points below the full grid's best refined at ~2° parallax (Fig. 3, σ = 0, 50 % outliers).
  static CoarseToFineConfig Fast() {
    CoarseToFineConfig c;
    c.levels = 3;
    c.cells_per_level = 4;
    c.coarse_nms = true;
    c.coarse_bin_scale = 2.0f;
    c.coarse_zero_parallax_scale = 2.0f;
    c.final_h1 = 0.0f;
    return c;
  }
};
static_assert(sizeof(CoarseToFineConfig) <= 20, "CoarseToFineConfig budget: 20 bytes");

}  // namespace rbslam::mono

// Parameters of MonoSlam (Tomono, ICRA 2007, Sec. V). Defaults are the paper's where it gives
// them (20 particles, the ±10° / 1° pose search) and documented choices elsewhere.
// Size: MonoSlamParams ≤ 256 bytes (static_assert below).
#pragma once

#include <cstdint>

#include "rbslam/base/status.h"
#include "rbslam/mono/pose_search_config.h"
#include "rbslam/mono/rotation_grid.h"

namespace rbslam::mono_slam {

/// How landmarks are estimated (Sec. V-D).
enum class LandmarkUpdate : std::uint8_t {
  /// The paper's rule: triangulate from the first two views with enough parallax, then
  /// re-triangulate (anchor view, current view) at each key frame and keep the result when
  /// its covariance is smaller (trace).
  kTriangulation = 0,
  /// Inverse-depth EKF (Montiel et al. 2006) in the anchor camera (inverse_depth.h).
  kInverseDepth = 1,
};

/// What the motion model is made of.
enum class MotionModel : std::uint8_t {
  kMixture = 0,   ///< every hypothesis of the search (the paper's Gaussian mixture)
  kBestOnly = 1,  ///< only the best hypothesis (the ablation of the paper's claim)
};

/// How a candidate is drawn from its mixture component.
enum class Proposal : std::uint8_t {
  /// The paper's (FastSLAM 1.0): a draw from the component N(x_i, Σ_xi), weighed by Eq. 7.
  kMotion = 0,
  /// Beyond the paper (FastSLAM 2.0's idea): the component combined with the particle's
  /// landmarks by Gauss-Newton before the draw, weighed by the component's evidence
  /// (map_refined_proposal.h).
  kMapRefined = 1,
};

enum class SearchMode : std::uint8_t {
  kCoarseToFine = 0,  ///< PoseSearch::SearchCoarseToFine (default CoarseToFineConfig)
  kFullGrid = 1,      ///< PoseSearch::Search over the whole grid
};

/// When a frame becomes a key frame.
enum class KeyframeMode : std::uint8_t {
  /// The paper's: the initial baseline is frame k after the first, then every n-th frame.
  kFixed = 0,
  /// From the tracks: a key frame when the parallax proxy — the median deviation of the
  /// tracks' image motion since the last key frame from their median motion, in normalised
  /// coordinates (≈ rad; a rotation moves all tracks alike and does not count) — reaches a
  /// threshold, or when too few of the last key frame's tracks are still tracked (new
  /// landmarks need anchoring), or after max_gap frames.
  kAutomatic = 1,
};

struct KeyframePolicy {
  KeyframeMode mode = KeyframeMode::kAutomatic;  ///< [-]
  std::int32_t init_gap = 10;      ///< kFixed: k, frames between key frames 1 and 2 [frames]
  std::int32_t every = 5;          ///< kFixed: n, frames between later key frames [frames]
  float init_parallax_rad = 0.04f;  ///< kAutomatic: parallax proxy for initialising (12 px at f = 300) [rad]
  float parallax_rad = 0.025f;     ///< kAutomatic: parallax proxy for a key frame (7.5 px at f = 300) [rad]
  float min_tracked_fraction = 0.6f;  ///< kAutomatic: fewer of the last key frame's tracks → key frame [-]
  std::int32_t max_gap = 30;       ///< kAutomatic: a key frame at the latest after this many frames [frames]
};

/// Localisation of the frames between key frames (beyond the paper, which estimates key frames
/// only): Gauss-Newton on the reprojection of the best particle's landmarks in view
/// (map_refined_proposal.h) from the previous frame's pose at constant velocity, with a weak
/// prior. The filter's state is not changed by it.
struct FrameLocalisation {
  bool enabled = true;              ///< [-]
  std::int32_t min_landmarks = 6;   ///< fewer landmarks inside the gate → not localised [-]
  float min_inlier_fraction = 0.5f;  ///< of the landmarks in view, inside the gate [-]
  std::int32_t iterations = 6;      ///< Gauss-Newton iterations, 1..20 [-]
  float prior_rotation_rad = 0.05f;  ///< σ per axis of the prior on the rotation [rad]
  /// σ per axis of the prior on the translation, relative to the best particle's last key-frame
  /// step length [-].
  float prior_translation = 1.0f;
};

struct MonoSlamParams {
  std::int32_t particles = 20;       ///< N ≤ Config::kParticles (the paper: 20) [-]
  std::int32_t max_hypotheses = 8;   ///< hypotheses used per key frame ≤ Config::kMaxHypotheses [-]
  MotionModel motion_model = MotionModel::kMixture;   ///< [-]
  LandmarkUpdate landmark_update = LandmarkUpdate::kTriangulation;  ///< [-]
  Proposal proposal = Proposal::kMotion;  ///< [-]
  SearchMode search_mode = SearchMode::kCoarseToFine;  ///< [-]
  KeyframePolicy keyframes;          ///< [-]
  /// σ of a measured feature position [px]; with the camera's focal length it gives σ of the
  /// normalised coordinates (0.5 px: the paper's simulation noise).
  float pixel_sigma = 0.5f;
  /// ε: probability that an observation is an outlier (the paper's simulation: 20 %) [-].
  float outlier_probability = 0.2f;
  /// Observations with innovation νᵀS⁻¹ν above this are outliers for the landmark update
  /// (χ²(2) 99 %) [-].
  float gate_mahalanobis2 = 9.21f;
  /// Landmarks gated out at this many consecutive key frames are dropped from the particle [-].
  std::int32_t max_outlier_streak = 3;
  float min_parallax_rad = 0.035f;   ///< triangulation needs this angle between rays (2°) [rad]
  /// Inverse-depth prior ρ0 and σ_ρ, relative to the scale unit (|t| = 1 at initialisation) [1/units].
  float inverse_depth_rho = 0.1f;
  float inverse_depth_rho_sigma = 0.1f;  ///< [1/units]
  /// A landmark enters the scale estimate when its σ along the worst axis is below this
  /// fraction of its distance to the camera (kInverseDepth: σ_ρ / ρ below it) [-].
  float max_relative_depth_sigma = 0.3f;
  float proposal_inflation = 1.0f;   ///< factor on the hypothesis σ when sampling [-]
  /// Add the particle's constant-velocity prediction as one more mixture component (beyond
  /// the paper): when every hypothesis of the search is false (high outlier rates, low
  /// parallax) the landmarks can still pick the prediction [-].
  bool velocity_component = true;
  /// A key frame whose best candidate has fewer of its landmarks in view inside the gate than
  /// this fraction fails (NotFound, state unchanged): the map is not corrupted by a false
  /// motion; the next frame retries from the same key frame [-].
  float min_landmark_inlier_fraction = 0.3f;
  /// The constant-velocity component: σ of its rotation (per axis) and of its translation
  /// direction (per tangent axis) [rad].
  float motion_prior_rotation_rad = 0.035f;
  float motion_prior_direction_rad = 0.1f;
  /// When the scale cannot be estimated (too few landmarks in view): the particle's previous
  /// step length with this relative σ (constant velocity) [-].
  float fallback_scale_sigma = 0.3f;
  /// Initialisation uses only hypotheses whose inliers are at least this fraction of the
  /// matches (a false two-view solution explains few of them); none → Degenerate, and the
  /// next key frame retries with a longer baseline [-].
  float init_min_inlier_fraction = 0.5f;
  /// ... and at least this many of its inliers with min_parallax_rad between the rays (the
  /// landmarks the new map can triangulate; a camera turning in place has none) [-].
  std::int32_t init_min_landmarks = 8;
  std::int32_t min_matches = 12;     ///< fewer tracks common with the last key frame → loss [-]
  std::int32_t min_scale_landmarks = 4;  ///< landmarks needed for the scale estimate [-]
  /// After this many consecutive failed key frames the next frame re-initialises [-].
  std::int32_t reinit_after_failures = 3;
  float search_half_range_deg = 10.0f;  ///< rotation search ±range per axis [deg]
  float search_step_deg = 1.0f;         ///< rotation grid step [deg]
  FrameLocalisation localisation;       ///< frames between key frames [-]
  mono::PoseSearchConfig search;        ///< the pose search's own parameters [-]
  mono::CoarseToFineConfig coarse_to_fine;  ///< [-]
  std::uint64_t seed = 1;               ///< the filter's Pcg32 seed [-]

  /// InvalidArgument for a value out of its documented range (not for the capacities: the
  /// filter checks those, OutOfRange).
  [[nodiscard]] Status Validate() const;
};
static_assert(sizeof(MonoSlamParams) <= 256, "MonoSlamParams budget: 256 bytes");

}  // namespace rbslam::mono_slam

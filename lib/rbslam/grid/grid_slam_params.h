// Runtime parameters and per-step telemetry of the grid RBPF (grid_slam.h).
#pragma once

#include <cstdint>

#include "rbslam/base/status.h"
#include "rbslam/geometry/se2.h"
#include "rbslam/grid/look_ahead.h"
#include "rbslam/grid/observation_model.h"
#include "rbslam/grid/occupancy_grid.h"
#include "rbslam/grid/odometry_model.h"
#include "rbslam/grid/scan_integration.h"
#include "rbslam/grid/scan_matcher.h"

namespace rbslam {

/// How each mapping particle's next pose is proposed.
enum class Proposal : std::uint8_t {
  kOdometry,      ///< OP: sample the motion model, weight by p(z | x, m).
  kScanMatching,  ///< SMP: GMapping-style improved proposal around a scan match.
  kLookAhead,     ///< LP: Grzonka et al. 2007 (look_ahead.h); runs k scans behind.
};
const char* ProposalName(Proposal proposal);

/// Start of the SMP scan matcher (GridSlamParams::smp_start).
enum class SmpStart : std::uint8_t { kPrediction, kSample, kSampleThenPrediction, kBoth };

enum class ResamplingScheme : std::uint8_t { kSystematic, kStratified, kResidual };

struct GridSlamParams {
  Proposal proposal = Proposal::kScanMatching;
  std::int32_t particles = 0;       ///< Mapping particles N (0 = the compile-time maximum).
  std::uint64_t seed = 1;           ///< Seed of the filter's Pcg32.
  GridGeometry map;                 ///< Map extent/resolution (<= compile-time table).
  Se2f robot_T_laser;               ///< [m, m, rad] laser mounting in the robot frame.
  OdometryNoise motion;
  MapUpdateParams map_update;
  ObservationParams observation;
  ScanMatcherParams matcher;
  /// SMP: scale of the proposal around the match. The tau stencil is +-2 sigma along each axis;
  /// the std-devs of the Gaussian drawn from are floored at sigma / 2.
  float smp_sigma_xy = 0.02f;       ///< [m]
  float smp_sigma_theta = 0.01f;    ///< [rad]
  /// SMP: where each particle's scan matcher starts. kPrediction: the odometry prediction.
  /// kSample: a draw of the motion model with its std-devs scaled by smp_start_scale
  /// (GMapping draws from the motion model before its optimize). kSampleThenPrediction (the
  /// default): a draw, and the prediction again when that match is poor. kBoth: both climbs,
  /// the higher objective J kept (twice the matcher's work). The matcher's prior
  /// and the proposal's motion term stay centred on the prediction. Measured on the seven shared
  /// logs, five seeds each (README, "Real buildings"): starting every particle at the prediction,
  /// fhw diverged in 2 of 5 runs at either update rule (a scan every ~1 m and 30-60 degree turns:
  /// the climb from the prediction misses the basin) and Intel in 1 of 5 at the 1 m rule; drawn
  /// starts give the particles different basins and the weights pick. A full-width draw alone
  /// (kSample, scale 1) lands far off: thousands of poor matches fell back to the motion
  /// model and acapulco got worse (0.27 -> 0.75 m at d = 100).
  SmpStart smp_start = SmpStart::kSampleThenPrediction;
  float smp_start_scale = 0.5f;  ///< SMP: std-dev scale of the start's draw, (0, 100] [-].
  LookAheadParams look_ahead;
  /// Tempering of the importance weights only (GMapping's 1 / ogain, ogain = 3): every log-weight
  /// increment (OP: log p(z | x, m); SMP: log eta; LP: log of the look-ahead evidence) is
  /// multiplied by this, the proposals are not (observation.scale shapes both). The beams of a
  /// scan are not independent, so the product of 180-360 beam likelihoods makes the weights far
  /// too peaked: on real logs Neff fell to 1-10 of 30 at most steps at 1 (see README, "Real
  /// buildings"; 0.15 with sigma_hit 0.05 m is about GMapping's 1/3 at lsigma 0.075 m). (0, 1].
  float weight_scale = 0.15f;
  ResamplingScheme resampling = ResamplingScheme::kSystematic;
  float resample_threshold = 0.5f;  ///< Resample when Neff < this * N (0..1].
  /// A scan is processed only after the robot moved this far since the last processed scan
  /// (GMapping's linearUpdate / angularUpdate); skipped scans only accumulate odometry.
  float min_translation = 0.0f;     ///< [m]
  float min_rotation = 0.0f;        ///< [rad]
  /// Odometry increments beyond these bounds are rejected (InvalidArgument, state unchanged;
  /// ScanCheck::problem = kOdometryJump). Defaults for real logs: a scan every 1-1.4 m is
  /// common, and a robot may turn on the spot between two scans (1.885 rad seen in a log), so
  /// the rotation bound is above pi (every normalised turn passes) and the translation bound 5 m
  /// (it was 2 m / 1.6 rad).
  float max_translation_increment = 5.0f;  ///< [m]
  float max_rotation_increment = 3.5f;     ///< [rad]

  [[nodiscard]] Status Validate() const;
};

static_assert(sizeof(GridSlamParams) <= 256, "GridSlamParams budget: 256 bytes");

/// What the last Update()/Flush() did. Counters named total_* accumulate since Init().
struct StepTelemetry {
  std::uint32_t update_index = 0;   ///< 0-based count of the Update() call reported.
  bool processed = false;           ///< A filter step ran (false: gated or LP buffering).
  std::int32_t processed_scan = -1; ///< Update index of the scan that step integrated.
  std::int32_t pending_scans = 0;   ///< Scans buffered for the look-ahead.
  float neff = 0.0f;                ///< Effective sample size before resampling [particles].
  bool resampled = false;
  std::int32_t best_particle = 0;   ///< Highest weight after the step.
  std::int32_t patches_in_use = 0;  ///< Pool use after the step [patches].
  std::int32_t patch_capacity = 0;  ///< [patches]
  std::int32_t patches_peak = 0;    ///< Highest pool use since Init() [patches].
  std::int32_t not_integrated = 0;  ///< Particles whose scan was not integrated (pool or
                                    ///< directory full).
  std::int32_t directory_full = 0;  ///< Of those, particles whose map directory was full.
  /// SMP: particles that fell back to OP (poor match). LP kScanMatched: look-ahead steps
  /// without a guide (sampled from the motion model), summed over the mapping particles.
  std::int32_t smp_fallbacks = 0;
  /// SMP and LP kScanMatched: scan-matcher score evaluations, all particles.
  std::int32_t smp_evaluations = 0;
  std::int32_t lp_resamplings = 0;  ///< LP: resamplings of the localisation filters, all particles.
  std::int32_t trajectory_nodes_in_use = 0;
  std::int32_t trajectory_gaps = 0; ///< Particles whose pose was not recorded (node pool full).
  std::uint32_t total_steps = 0;    ///< Filter steps since Init().
  std::uint32_t total_resamplings = 0;
  std::uint32_t total_not_integrated = 0;
  std::uint32_t total_directory_full = 0;
  std::uint32_t total_trajectory_gaps = 0;
};
static_assert(sizeof(StepTelemetry) <= 104, "StepTelemetry budget: 104 bytes");

}  // namespace rbslam

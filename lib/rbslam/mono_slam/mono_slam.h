// MonoSlam: monocular SLAM with a Rao-Blackwellised particle filter fed by the exhaustive
// pose-space search (Tomono, "Monocular SLAM Using a Rao-Blackwellised Particle Filter with
// Exhaustive Pose Space Search", ICRA 2007, Sec. V). Heap-free, fixed capacity.
//
// Use (the filter is big: put it in static storage):
//   using Config = MonoSlamConfig<>;                 // 20 particles, 64 features, ...
//   static MonoSlam<Config> slam;
//   RBSLAM_TRY(slam.Init(params, camera));
//   for each frame: slam.AddFrame(observations /* (track id, pixel) */, timestamp_s);
//   slam.best_particle(), slam.pose(i), slam.CopyTrajectory(i, out), slam.CopyLandmarks(i, out)
//
// Frames and key frames: AddFrame takes every tracked frame; the key-frame policy
// (mono_slam_params.h) picks the key frames the filter works on; others return Ok with
// telemetry().keyframe == false.
// Initialisation (Sec. V-E (a)): between key frame 1 (the world frame) and key frame 2, the pose
// search (identity or gyro prior) gives hypotheses; the N particles are shared among them in
// proportion to their vote scores (largest remainder, every hypothesis at least one while
// N allows; the first particle of each takes the hypothesis mean, the others a draw from its
// Gaussian); per particle, the inliers of its hypothesis are triangulated (|t| = 1 fixes the
// scale) and the other tracks become candidates.
// Sequential step (Sec. V-E (b)), at each later key frame t:
//   1. the pose search between key frames t-1 and t; prior: the best particle's last relative
//      rotation (constant velocity) or the integrated gyro;
//   2. every particle j paired with every hypothesis i (N·H candidates): (R, t̂) drawn from
//      hypothesis i's Gaussian, the length s of the translation from particle j's landmarks
//      (scale_estimation.h; constant-velocity fallback when too few are in view) drawn from
//      N(s, σ_s²): x = x_j ⊕ (R, s t̂) (motion_proposal.h);
//   3. weight by Eq. 7 (FastSLAM 1.0) over the particle's landmarks seen at t, with the outlier
//      mixture (observation_model.h); resampled back to N (systematic, base/resampling.h);
//   4. landmark update per particle (Sec. V-D; landmark.h, triangulation.h, inverse_depth.h):
//      gate (νᵀS⁻¹ν), re-triangulate and keep the smaller covariance (or the EKF update),
//      promote candidates with enough parallax, add candidates for new tracks.
// Copy-on-write: particles hold tables of landmark ids (landmark_table.h) into one shared pool
// (base/shared_pool.h); resampling copies tables; a landmark is cloned only when a particle
// writes into a shared one. A full pool: the new landmark is not created (telemetry), the
// filter carries on; a full table: the landmark seen longest ago is evicted first.
// Tracking loss (fewer than min_matches tracks common with the last key frame, NotFound from
// the search, no usable hypothesis): the Status is returned, the filter is unchanged but for
// telemetry; after reinit_after_failures consecutive failures (or Reinitialize()) the next
// frames re-initialise from the best particle's last pose as a new map segment (new scale).
// Bad input (NaN/inf pixels or bearings, duplicate track ids, more observations than
// kMaxFeatures, calls before Init, a non-finite gyro rotation): InvalidArgument / OutOfRange /
// FailedPrecondition, state unchanged.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rbslam/base/random.h"
#include "rbslam/base/shared_pool.h"
#include "rbslam/base/span.h"
#include "rbslam/base/static_vector.h"
#include "rbslam/base/status.h"
#include "rbslam/base/trajectory_tree.h"
#include "rbslam/geometry/pinhole_camera.h"
#include "rbslam/geometry/se3.h"
#include "rbslam/mono/motion_hypothesis.h"
#include "rbslam/mono/pose_search.h"
#include "rbslam/mono_slam/inverse_depth.h"
#include "rbslam/mono_slam/landmark.h"
#include "rbslam/mono_slam/landmark_table.h"
#include "rbslam/mono_slam/mono_slam_params.h"
#include "rbslam/mono_slam/observation_model.h"
#include "rbslam/mono_slam/scale_estimation.h"
#include "rbslam/mono_slam/triangulation.h"

namespace rbslam::mono_slam {

/// Compile-time capacities of a MonoSlam.
template <int kParticles_ = 20, int kMaxFeatures_ = 64, int kMaxLandmarks_ = 256,
          int kPoolLandmarks_ = 4096, int kTrajectoryNodes_ = 4096, int kMaxHypotheses_ = 8>
struct MonoSlamConfig {
  static constexpr int kParticles = kParticles_;          ///< max particles N
  static constexpr int kMaxFeatures = kMaxFeatures_;      ///< max observations per frame
  static constexpr int kMaxLandmarks = kMaxLandmarks_;    ///< max landmarks per particle (table)
  static constexpr int kPoolLandmarks = kPoolLandmarks_;  ///< shared landmark pool (112 B each)
  static constexpr int kTrajectoryNodes = kTrajectoryNodes_;  ///< shared trajectory nodes
  static constexpr int kMaxHypotheses = kMaxHypotheses_;  ///< hypotheses per key frame H
  static_assert(kParticles >= 1 && kParticles <= 1024, "particles: 1..1024");
  static_assert(kMaxFeatures >= 8 && kMaxFeatures <= 1024, "features: 8..1024");
  static_assert(kMaxLandmarks >= 8 && kPoolLandmarks >= 8 && kPoolLandmarks <= kMaxSharedItems,
                "landmarks: at least 8; pool ids are 16 bits");
  static_assert(kTrajectoryNodes >= 2 && kMaxHypotheses >= 1 && kMaxHypotheses <= 64,
                "trajectory nodes >= 2, hypotheses 1..64");
};

/// One tracked feature in a frame: its track id and its (distorted) pixel. Size: 12 bytes.
struct TrackObservation {
  std::uint32_t track_id = 0;     ///< stable across frames [-]
  Vec2f pixel = Vec2f::Zero();    ///< [px], OpenCV convention (pinhole_camera.h)
};

/// The same as a bearing (already undistorted, camera frame, any nonzero length). 16 bytes.
struct BearingObservation {
  std::uint32_t track_id = 0;       ///< [-]
  Vec3f bearing = Vec3f::Zero();    ///< [-]
};

/// One key frame of a particle's trajectory. Size: 48 bytes.
struct KeyframePoint {
  Se3f world_T_camera;            ///< camera-to-world [-, scale units]
  double timestamp_s = 0.0;       ///< AddFrame's timestamp [s]
  std::uint32_t keyframe = 0;     ///< 0-based key-frame index [-]
  std::uint32_t frame = 0;        ///< 0-based AddFrame index [-]
  std::uint32_t segment = 0;      ///< map segment (grows at each re-initialisation) [-]
};

/// One landmark of a particle copied out. Size: 48 bytes.
struct LandmarkPoint {
  Vec3f world_p = Vec3f::Zero();  ///< [scale units]
  SymMat3f covariance;            ///< of world_p [units²]
  std::uint32_t track_id = 0;     ///< [-]
  std::uint16_t views = 0;        ///< key frames that observed it [-]
  LandmarkState state = LandmarkState::kTriangulated;  ///< kTriangulated or kInverseDepth [-]
};

/// Where a key frame failed (MonoSlamTelemetry::failure_stage).
enum class FailureStage : std::uint8_t {
  kNone = 0,             ///< the last key frame succeeded (or none was attempted yet)
  kTooFewMatches = 1,    ///< fewer than min_matches tracks common with the last key frame
  kSearch = 2,           ///< the pose search found no hypothesis (NotFound / Degenerate)
  kNoUsableHypothesis = 3,  ///< hypotheses found, none usable (initialisation inlier share, pure rotation)
  kMapInconsistent = 4,  ///< the best candidate explains too few landmarks (the map check)
  kResampling = 5,       ///< no finite candidate weight
};
/// A short name ("none", "too_few_matches", "search", "no_usable_hypothesis",
/// "map_inconsistent", "resampling").
const char* FailureStageName(FailureStage stage);

/// What the last AddFrame did. Size: ≤ 136 bytes.
struct MonoSlamTelemetry {
  bool keyframe = false;            ///< the last frame was processed as a key frame [-]
  bool initialised = false;         ///< a map exists [-]
  bool frame_localised = false;     ///< the last frame has a pose (frame_pose()) [-]
  FailureStage failure_stage = FailureStage::kNone;  ///< of the last key frame [-]
  Status last_status;               ///< of the last key frame [-]
  std::int32_t frame_inliers = 0;   ///< landmarks inside the gate at the frame's pose [-]
  std::uint32_t frames = 0;         ///< AddFrame calls accepted [-]
  std::uint32_t keyframes = 0;      ///< key frames processed successfully [-]
  std::uint32_t segments = 0;       ///< map segments started (initialisations) [-]
  std::int32_t matches = 0;         ///< tracks common with the last key frame [-]
  std::int32_t hypotheses = 0;      ///< hypotheses used at the last key frame [-]
  std::int32_t candidates = 0;      ///< N·H candidates weighed [-]
  float neff = 0.0f;                ///< effective sample size of the candidates' weights [-]
  std::int32_t landmarks = 0;       ///< landmarks (non-candidates) of the best particle [-]
  std::int32_t pool_in_use = 0;     ///< landmark pool items in use [-]
  std::int32_t pool_peak = 0;       ///< its peak [-]
  float scale = 0.0f;               ///< the best particle's last translation length [units]
  std::uint32_t scale_fallbacks = 0;  ///< candidates whose scale came from constant velocity [-]
  std::uint32_t pool_exhausted = 0;   ///< landmarks not created: pool full (cumulative) [-]
  std::uint32_t table_evictions = 0;  ///< landmarks evicted from full tables (cumulative) [-]
  std::uint32_t trajectory_gaps = 0;  ///< key frames not recorded: trajectory pool full [-]
  std::uint32_t failures = 0;         ///< consecutive failed key frames [-]
  std::uint32_t rotations_scored = 0;  ///< by the last search [-]
  /// Time of each part of the last key frame, when a clock is set (SetClock) [ns]:
  std::uint64_t time_search_ns = 0;     ///< the pose search
  std::uint64_t time_propose_ns = 0;    ///< N·H candidates: scale, draw, Eq. 7 / evidence
  std::uint64_t time_resample_ns = 0;   ///< resampling and the table copies
  std::uint64_t time_landmarks_ns = 0;  ///< landmark update of every particle
};
static_assert(sizeof(MonoSlamTelemetry) <= 136, "MonoSlamTelemetry budget: 136 bytes");

/// One particle.
struct MonoParticle {
  Se3f world_T_camera;            ///< pose at the last key frame [-, units]
  Se3f previous_T_camera;         ///< relative motion of the last step (constant velocity) [-]
  float log_weight = 0.0f;        ///< [-]
  std::int32_t landmark_count = 0;  ///< entries in its table [-]
  TrajectoryNodeId trajectory = kNoNode;  ///< head in the trajectory pool [-]
  std::int32_t hypothesis = -1;   ///< hypothesis index of the last step [-]
};

/// A candidate of the sequential step (particle j ⊕ hypothesis i).
struct MonoCandidate {
  Se3f world_T_camera;            ///< sampled pose [-, units]
  Se3f previous_T_camera;         ///< its relative motion [-, units]
  float log_weight = 0.0f;        ///< Eq. 7 [-]
  std::int16_t parent = 0;        ///< j [-]
  std::int16_t hypothesis = 0;    ///< i [-]
  std::int16_t inliers = 0;       ///< landmarks inside the gate at the candidate [-]
  std::int16_t seen = 0;          ///< landmarks (non-candidates) of the parent in view [-]
};

/// Pointers to the storage of a MonoSlam<Config>.
struct MonoSlamStorage {
  SharedPoolOf<Landmark>* pool;
  TrajectoryPoolBase<KeyframePoint>* trajectories;
  Span<MonoParticle> particles;
  Span<MonoParticle> next_particles;
  Span<LandmarkRef> tables;          ///< particles * max_landmarks
  Span<LandmarkRef> next_tables;     ///< particles * max_landmarks
  std::int32_t max_landmarks;
  Span<MonoCandidate> candidates;    ///< particles * (max_hypotheses + 1)
  Span<float> candidate_weights;     ///< particles * (max_hypotheses + 1)
  Span<std::uint32_t> indices;       ///< particles
  Span<BearingObservation> frame;    ///< max_features (sorted by track id)
  Span<Vec2f> frame_z;               ///< max_features (normalised)
  Span<BearingObservation> keyframe; ///< max_features
  Span<Vec3f> q1;                    ///< 64
  Span<Vec3f> q2;                    ///< 64
  Span<std::int32_t> q_frame;        ///< 64: index in `frame` of each match
  Span<MapObservation> map_obs;  ///< max_features
  Span<std::int32_t> map_obs_frame;  ///< max_features
  Span<float> scratch;               ///< max_features
  Span<std::uint8_t> seen;           ///< max_landmarks
  IVector<mono::MotionHypothesis>* hypotheses;
};

/// Runs the pose search (type-erased over the PoseSearch capacities).
class PoseSearchRunner {
 public:
  virtual Status Run(Span<const Vec3f> q1, Span<const Vec3f> q2,
                     const mono::RotationSearchRegion& region, const MonoSlamParams& params,
                     IVector<mono::MotionHypothesis>* out, std::uint32_t* rotations) = 0;

 protected:
  ~PoseSearchRunner() = default;
};

/// The capacity-independent filter (all algorithms; storage supplied by MonoSlam<Config>).
class MonoSlamCore {
 public:
  MonoSlamCore(const MonoSlamCore&) = delete;
  MonoSlamCore& operator=(const MonoSlamCore&) = delete;

  /// Validates `params` (InvalidArgument) against the capacities (OutOfRange), then resets
  /// the filter (empty map, no particles). `camera` converts pixels and gives σ in
  /// normalised units (pixel_sigma / mean focal length) and the outlier density.
  [[nodiscard]] Status Init(const MonoSlamParams& params, const PinholeCamera<float>& camera);

  /// One tracked frame. `gyro_previous_R_current` (optional): the rotation of this frame in
  /// the previous frame's camera axes from the integrated gyro (used as the search prior).
  [[nodiscard]] Status AddFrame(Span<const TrackObservation> observations, double timestamp_s,
                                const So3f* gyro_previous_R_current = nullptr);
  /// The same with undistorted bearings.
  [[nodiscard]] Status AddFrameBearings(Span<const BearingObservation> observations,
                                        double timestamp_s,
                                        const So3f* gyro_previous_R_current = nullptr);
  /// As AddFrameBearings on a key frame, but with the caller's motion hypotheses between the
  /// last key frame and this frame instead of the pose search (e.g. RANSAC's), best first; also
  /// for the initialisation. The frame is always a key frame (the policy is not consulted),
  /// except the very first frame of a segment, which becomes the reference.
  [[nodiscard]] Status AddKeyframeWithHypotheses(Span<const BearingObservation> observations,
                                                 double timestamp_s,
                                                 Span<const mono::MotionHypothesis> hypotheses);
  /// Starts a new map segment at the next frame (after a loss, or on request).
  void Reinitialize();
  /// A monotonic clock [ns] (e.g. a cycle counter scaled on a board) for the per-part times in
  /// the telemetry; nullptr (default) turns the timing off.
  void SetClock(std::uint64_t (*clock_ns)()) { clock_ns_ = clock_ns; }
  /// Replaces the source of the motion hypotheses (e.g. RansacHypotheses, ransac_hypotheses.h;
  /// the object must outlive its use); nullptr restores the built-in pose search.
  void SetPoseSearch(PoseSearchRunner* runner) { search_ = runner != nullptr ? runner : builtin_search_; }

  [[nodiscard]] bool initialized() const { return initialized_; }
  [[nodiscard]] bool has_map() const { return has_map_; }
  [[nodiscard]] const MonoSlamParams& params() const { return params_; }
  [[nodiscard]] const MonoSlamTelemetry& telemetry() const { return telemetry_; }
  [[nodiscard]] int particle_count() const { return has_map_ ? particle_count_ : 0; }
  [[nodiscard]] int best_particle() const { return best_; }
  [[nodiscard]] const Se3f& pose(int i) const { return particle(i).world_T_camera; }
  [[nodiscard]] float log_weight(int i) const { return particle(i).log_weight; }
  /// Landmark table size of particle i (candidates included).
  [[nodiscard]] int table_size(int i) const { return particle(i).landmark_count; }
  /// Particle i's key frames oldest-first (the newest out.size() if longer). Returns the count.
  int CopyTrajectory(int i, Span<KeyframePoint> out) const;
  [[nodiscard]] int TrajectoryLength(int i) const;
  /// The best particle's key frames; also while the filter re-initialises after a loss (no
  /// particles then): the previous segment's best trajectory, which the next segment continues.
  int CopyBestTrajectory(Span<KeyframePoint> out) const;
  [[nodiscard]] int BestTrajectoryLength() const;
  /// The pose of the last frame (camera-to-world) when telemetry().frame_localised: at a key
  /// frame the best particle's, between key frames from the best particle's landmarks
  /// (MonoSlamParams::localisation).
  [[nodiscard]] const Se3f& frame_pose() const { return frame_pose_; }
  /// Localises any frame's observations in the best particle's current map (the same
  /// Gauss-Newton as the frame poses, from `world_T_guess`), e.g. the frames a tool kept from
  /// before the initialisation. Nothing of the filter changes. FailedPrecondition before Init or
  /// without a map; InvalidArgument / OutOfRange for bad observations (as AddFrame);
  /// NotFound when too few landmarks fit. `inliers` (optional): landmarks inside the gate.
  [[nodiscard]] Status LocaliseObservations(Span<const TrackObservation> observations,
                                            const Se3f& world_T_guess, Se3f* world_T_camera,
                                            std::int32_t* inliers = nullptr);
  /// Particle i's landmarks with a position (candidates left out). Returns the count written.
  int CopyLandmarks(int i, Span<LandmarkPoint> out) const;
  [[nodiscard]] const SharedPoolBase& landmark_pool() const { return *storage_.pool; }
  [[nodiscard]] const TrajectoryTreeBase& trajectories() const { return *storage_.trajectories; }
  /// The hypotheses of the last key frame's search (or those given to AddKeyframeWithHypotheses).
  [[nodiscard]] Span<const mono::MotionHypothesis> last_hypotheses() const;

 protected:
  MonoSlamCore(const MonoSlamStorage& storage, PoseSearchRunner* search);
  ~MonoSlamCore() = default;

 private:
  enum class Phase : std::uint8_t { kNoReference, kInitialising, kTracking };

  const MonoParticle& particle(int i) const;
  Span<LandmarkRef> table(int i) { return TableOf(storage_.tables, i); }
  Span<const LandmarkRef> table(int i) const;
  Span<LandmarkRef> TableOf(Span<LandmarkRef> tables, int i) const;
  Status LoadFrame(Span<const BearingObservation> observations);
  Status LoadPixels(Span<const TrackObservation> observations);
  Status FinishFrame(std::int32_t n);
  Status CheckFrameArguments(double timestamp_s, const So3f* gyro) const;
  bool UpdateInverseDepthEntry(int i, int e, const Vec2f& z);
  InverseDepthPrior InverseDepthPriorParams() const;
  bool InverseDepthWorld(const Landmark& lm, Vec3f* world_p, Mat3f* covariance) const;
  Status ProcessLoadedFrame(double timestamp_s, const So3f* gyro,
                            Span<const mono::MotionHypothesis> external, bool force_keyframe);
  bool IsKeyframe(bool initialising) const;
  Vec2f Flow(std::int32_t m) const;
  int MatchWithKeyframe();
  void StoreKeyframe(double timestamp_s);  ///< the current frame becomes the key frame
  Status Initialise(double timestamp_s, Span<const mono::MotionHypothesis> external);
  Status UseExternalHypotheses(Span<const mono::MotionHypothesis> external, bool initialising);
  void KeepUsableHypotheses(bool initialising);
  int ParallaxInliers(const mono::MotionHypothesis& h) const;
  void ShareParticles(int h, int n, std::int32_t* share) const;
  void InitialiseLandmarks(int i);
  bool CreateTwoViewLandmark(int i, const Se3f& world_T_anchor, const Vec3f& q_anchor, int b,
                             const TriangulationParams& tp);
  bool InsertNewLandmark(int i, const Landmark& lm);
  Status Step(double timestamp_s, Span<const mono::MotionHypothesis> external);
  Status RunSearch(bool initialising);
  void ReleaseAll();
  int GatherMapObservations(int j);
  void ProposeCandidates(int hypotheses);
  void EstimateStepLength(const MonoParticle& p, const So3f& R, const Vec3f& t,
                          Span<const MapObservation> obs, float* s, float* sigma_s);
  const mono::MotionHypothesis& ConstantVelocityHypothesis(const MonoParticle& p);
  bool ProposeRefined(int j, const mono::MotionHypothesis& hyp, Span<const MapObservation> obs,
                      MonoCandidate* c);
  float WeighCandidate(int j, const Se3f& world_T_camera, MonoCandidate* c) const;
  Status ResampleCandidates();
  Status CheckMapConsistency() const;
  void UpdateLandmarks(int i);
  void UpdateOne(int i, int e, int b, const TriangulationParams& tp);
  static int FindInsertPosition(Span<const LandmarkRef> t, int count, std::uint32_t track);
  void AddNewLandmark(int i, int frame_index);
  bool MakeEntryWritable(int i, int entry);
  void EvictOldest(int i);
  std::uint16_t ReleaseEntry(int i, int entry);
  bool UsableForScale(const Landmark& lm, const Se3f& world_T_camera) const;
  void RecordTrajectory(MonoParticle* p, double timestamp_s);
  TrajectoryNodeId BestTrajectoryHead() const;
  void LocaliseFrame();
  void KeyframeLocalised();
  bool RefineInMap(const Se3f& predicted, Se3f* world_T_camera, std::int32_t* inliers);
  void FinishTelemetry();
  std::uint64_t Now() const { return clock_ns_ != nullptr ? clock_ns_() : 0u; }

  MonoSlamStorage storage_;
  PoseSearchRunner* search_;
  PoseSearchRunner* builtin_search_;
  std::uint64_t (*clock_ns_)() = nullptr;
  MonoSlamParams params_;
  PinholeCamera<float> camera_;
  ObservationNoise noise_;
  MonoSlamTelemetry telemetry_;
  mono::MotionHypothesis velocity_hypothesis_;  ///< scratch: the constant-velocity component
  Pcg32 rng_;
  Se3f segment_origin_;            ///< world pose of the current segment's first key frame
  Se3f frame_pose_;                ///< world_T_camera of the last localised frame
  Se3f frame_velocity_;            ///< previous frame_T_frame of the last two localised frames
  So3f gyro_since_keyframe_;       ///< integrated gyro since the last key frame
  double keyframe_timestamp_ = 0.0;
  std::uint32_t keyframe_frame_ = 0;  ///< AddFrame index of the last key frame
  std::int32_t frame_count_ = 0;   ///< observations loaded in `frame`
  std::int32_t keyframe_count_ = 0;  ///< observations stored in `keyframe`
  std::int32_t match_count_ = 0;
  std::int32_t map_obs_count_ = 0;
  std::int32_t particle_count_ = 0;
  std::int32_t best_ = 0;
  std::int32_t hypothesis_count_ = 0;
  std::int32_t candidate_count_ = 0;
  std::uint32_t frames_since_keyframe_ = 0;
  std::uint32_t frame_index_ = 0;
  std::uint32_t keyframe_index_ = 0;
  std::uint32_t segment_ = 0;      ///< map segment of the current map (0-based)
  TrajectoryNodeId segment_parent_ = kNoNode;  ///< the last segment's best head, continued by the next
  Phase phase_ = Phase::kNoReference;
  bool initialized_ = false;
  bool has_map_ = false;
  bool gyro_valid_ = false;
  bool reinit_requested_ = false;
  bool frame_localised_previous_ = false;  ///< the last frame had a pose (frame_velocity_ valid)
};
static_assert(sizeof(MonoSlamCore) <= 1792, "MonoSlamCore budget: 1.75 KB (storage lives outside)");

namespace internal {

template <int kHypotheses>
class PoseSearchRunnerImpl final : public PoseSearchRunner {
 public:
  Status Run(Span<const Vec3f> q1, Span<const Vec3f> q2, const mono::RotationSearchRegion& region,
             const MonoSlamParams& params, IVector<mono::MotionHypothesis>* out,
             std::uint32_t* rotations) override {
    const Status s = params.search_mode == SearchMode::kFullGrid
                         ? search_.Search(q1, q2, region, params.search, out)
                         : search_.SearchCoarseToFine(q1, q2, region, params.search,
                                                      params.coarse_to_fine, out);
    *rotations = search_.rotations_scored();
    return s;
  }

 private:
  mono::PoseSearch<64, kHypotheses> search_;
};

/// The storage half of MonoSlam<Config> (constructed before the core: base-from-member).
template <class Config>
struct MonoSlamArrays {
  static constexpr std::size_t kN = static_cast<std::size_t>(Config::kParticles);
  static constexpr std::size_t kF = static_cast<std::size_t>(Config::kMaxFeatures);
  static constexpr std::size_t kL = static_cast<std::size_t>(Config::kMaxLandmarks);
  static constexpr std::size_t kH = static_cast<std::size_t>(Config::kMaxHypotheses);
  SharedPool<Landmark, Config::kPoolLandmarks> a_pool;
  TrajectoryPool<KeyframePoint, Config::kTrajectoryNodes> a_trajectories;
  PoseSearchRunnerImpl<Config::kMaxHypotheses> a_search;
  StaticVector<mono::MotionHypothesis, kH> a_hypotheses;
  MonoParticle a_particles[kN];
  MonoParticle a_next_particles[kN];
  LandmarkRef a_tables[kN * kL];
  LandmarkRef a_next_tables[kN * kL];
  MonoCandidate a_candidates[kN * (kH + 1)];
  float a_candidate_weights[kN * (kH + 1)];
  std::uint32_t a_indices[kN];
  BearingObservation a_frame[kF];
  Vec2f a_frame_z[kF];
  BearingObservation a_keyframe[kF];
  Vec3f a_q1[64];
  Vec3f a_q2[64];
  std::int32_t a_q_frame[64];
  MapObservation a_map_obs[kF];
  std::int32_t a_map_obs_frame[kF];
  float a_scratch[kF];
  std::uint8_t a_seen[kL];

  MonoSlamStorage refs() {
    MonoSlamStorage s;
    s.pool = &a_pool;
    s.trajectories = &a_trajectories;
    s.particles = Span<MonoParticle>(a_particles);
    s.next_particles = Span<MonoParticle>(a_next_particles);
    s.tables = Span<LandmarkRef>(a_tables);
    s.next_tables = Span<LandmarkRef>(a_next_tables);
    s.max_landmarks = Config::kMaxLandmarks;
    s.candidates = Span<MonoCandidate>(a_candidates);
    s.candidate_weights = Span<float>(a_candidate_weights);
    s.indices = Span<std::uint32_t>(a_indices);
    s.frame = Span<BearingObservation>(a_frame);
    s.frame_z = Span<Vec2f>(a_frame_z);
    s.keyframe = Span<BearingObservation>(a_keyframe);
    s.q1 = Span<Vec3f>(a_q1);
    s.q2 = Span<Vec3f>(a_q2);
    s.q_frame = Span<std::int32_t>(a_q_frame);
    s.map_obs = Span<MapObservation>(a_map_obs);
    s.map_obs_frame = Span<std::int32_t>(a_map_obs_frame);
    s.scratch = Span<float>(a_scratch);
    s.seen = Span<std::uint8_t>(a_seen);
    s.hypotheses = &a_hypotheses;
    return s;
  }
};

}  // namespace internal

/// The filter with its storage inline (static storage only: never on the stack).
/// sizeof(MonoSlam<Config>) ≈ kPoolLandmarks · 116 + kTrajectoryNodes · 60
///   + kParticles · (24 · kMaxLandmarks + 176 + 84 · kMaxHypotheses) + kMaxFeatures · 100
///   + sizeof(PoseSearch<64, kMaxHypotheses>) (~96 KB) + ~3 KB; measured figures in the README.
template <class Config>
class MonoSlam : private internal::MonoSlamArrays<Config>, public MonoSlamCore {
 public:
  using ConfigType = Config;
  MonoSlam() : internal::MonoSlamArrays<Config>(), MonoSlamCore(this->refs(), &this->a_search) {}
};

}  // namespace rbslam::mono_slam

// C interface of the grid laser SLAM filter (grid.h): rbslam::GridSlam<Config> in caller
// storage. Storage = header (pointers into the body) + GridBox<Config>; every call goes through
// the size-erased GridSlamCore.
#include "rbslam/c/grid.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <new>

#include "rbslam/base/span.h"
#include "rbslam/c/glue.h"
#include "rbslam/grid/grid_slam.h"

using rbslam::GridSlamCore;
using rbslam::GridSlamParams;
using rbslam::Se2f;
using rbslam::Span;
using rbslam::Status;
using rbslam::c_api::Finite;
using rbslam::c_api::IsBool;
using rbslam::c_api::ToC;

namespace {

using SmallConfig = rbslam::GridSlamConfig<8, 181, 64, 128, 1024, 100, 5>;
using HostConfig = rbslam::GridSlamConfig<30, 361, 1024, 6000, 60000, 100, 8>;

/// The filter and a buffer for scans that need their ranges rewritten (policy != STORED).
template <class Config>
struct GridBox {
  rbslam::GridSlam<Config> slam;
  float ranges[static_cast<std::size_t>(Config::kMaxBeams)];
};

}  // namespace

struct rbslam_grid {
  std::uint32_t magic;
  rbslam_grid_preset preset;
  GridSlamCore* core;
  float* ranges;              ///< max_beams floats in the body.
  std::int32_t max_beams;
  std::int32_t max_particles;
  std::int32_t table_patches;  ///< Map table capacity [patches].
};

namespace {

using SmallLayout = rbslam::c_api::Layout<rbslam_grid, GridBox<SmallConfig>>;
using HostLayout = rbslam::c_api::Layout<rbslam_grid, GridBox<HostConfig>>;
static_assert(SmallLayout::kSize <= RBSLAM_GRID_SMALL_STORAGE_BYTES,
              "RBSLAM_GRID_SMALL_STORAGE_BYTES below the C++ size");
static_assert(HostLayout::kSize <= RBSLAM_GRID_HOST_STORAGE_BYTES,
              "RBSLAM_GRID_HOST_STORAGE_BYTES below the C++ size");
static_assert(RBSLAM_GRID_SMALL_STORAGE_BYTES - SmallLayout::kSize <= 8192,
              "RBSLAM_GRID_SMALL_STORAGE_BYTES: more than 8 KB above the C++ size");
static_assert(RBSLAM_GRID_HOST_STORAGE_BYTES - HostLayout::kSize <= 8192,
              "RBSLAM_GRID_HOST_STORAGE_BYTES: more than 8 KB above the C++ size");
static_assert(SmallLayout::kAlign <= RBSLAM_STORAGE_ALIGN &&
                  HostLayout::kAlign <= RBSLAM_STORAGE_ALIGN,
              "alignment above RBSLAM_STORAGE_ALIGN");
static_assert(static_cast<int>(rbslam::ScanProblem::kOdometryJump) == RBSLAM_SCAN_ODOMETRY_JUMP &&
                  static_cast<int>(rbslam::ScanProblem::kBadRangeMax) == RBSLAM_SCAN_BAD_RANGE_MAX &&
                  static_cast<int>(rbslam::ScanProblem::kNaN) == RBSLAM_SCAN_NAN,
              "scan problems mirror rbslam::ScanProblem");

bool Valid(const rbslam_grid* g) { return g != nullptr && g->magic == rbslam::c_api::kGridMagic; }

/// The largest square of patches a table of `patches` holds [patches per side].
std::int32_t SquareSide(std::int32_t patches) {
  std::int32_t side = 1;
  while ((side + 1) * (side + 1) <= patches && side < 4096) ++side;
  return side;
}

/// C parameters -> C++ (enums and booleans checked; the numbers by GridSlamParams::Validate).
Status Convert(const rbslam_grid_params& p, std::int32_t table_patches, GridSlamParams* out,
               Se2f* start) {
  const int proposal = rbslam::c_api::EnumInt(p.proposal);
  const int resampling = rbslam::c_api::EnumInt(p.resampling);
  const int smp_start = rbslam::c_api::EnumInt(p.smp_start);
  if (proposal < RBSLAM_PROPOSAL_ODOMETRY || proposal > RBSLAM_PROPOSAL_LOOK_AHEAD ||
      smp_start < RBSLAM_SMP_START_PREDICTION ||
      smp_start > RBSLAM_SMP_START_BOTH ||
      resampling < RBSLAM_RESAMPLING_SYSTEMATIC || resampling > RBSLAM_RESAMPLING_RESIDUAL ||
      !IsBool(p.look_ahead.scan_matched) || !IsBool(p.look_ahead.guide_on_poor_match) ||
      p.particles < 0) {
    return Status::InvalidArgument();
  }
  if (!Finite(p.start.x) || !Finite(p.start.y) || !Finite(p.start.theta) ||
      !Finite(p.robot_T_laser.x) || !Finite(p.robot_T_laser.y) ||
      !Finite(p.robot_T_laser.theta)) {
    return Status::InvalidArgument();
  }
  GridSlamParams c;
  c.proposal = static_cast<rbslam::Proposal>(proposal);
  c.particles = p.particles;
  c.seed = p.seed;
  const rbslam_grid_map_params& m = p.map;
  if (m.width_cells == 0 && m.height_cells == 0) {
    if (!Finite(m.resolution_m) || !(m.resolution_m > 0.0f)) return Status::InvalidArgument();
    const std::int32_t cells = SquareSide(table_patches) * rbslam::kPatchSide;
    c.map.resolution = m.resolution_m;
    c.map.width = cells;
    c.map.height = cells;
    c.map.origin_x = p.start.x - 0.5f * static_cast<float>(cells) * m.resolution_m;
    c.map.origin_y = p.start.y - 0.5f * static_cast<float>(cells) * m.resolution_m;
  } else {
    c.map.resolution = m.resolution_m;
    c.map.origin_x = m.origin_x_m;
    c.map.origin_y = m.origin_y_m;
    c.map.width = m.width_cells;
    c.map.height = m.height_cells;
    // The C presets keep an explicit map within the preset's patches per map (the C++ map may
    // be larger than its patch budget since its patch directory holds patches anywhere).
    if (m.width_cells > 0 && m.height_cells > 0 &&
        static_cast<std::int64_t>(c.map.patches_x()) * c.map.patches_y() > table_patches) {
      return Status::OutOfRange();
    }
  }
  c.robot_T_laser = Se2f(p.robot_T_laser.x, p.robot_T_laser.y, p.robot_T_laser.theta);
  c.motion.alpha1 = p.motion.alpha1;
  c.motion.alpha2 = p.motion.alpha2;
  c.motion.alpha3 = p.motion.alpha3;
  c.motion.alpha4 = p.motion.alpha4;
  c.motion.min_sigma_trans = p.motion.min_sigma_trans;
  c.motion.min_sigma_rot = p.motion.min_sigma_rot;
  c.map_update.log_odds_free = p.map_update.log_odds_free;
  c.map_update.log_odds_occupied = p.map_update.log_odds_occupied;
  c.map_update.log_odds_clamp = p.map_update.log_odds_clamp;
  c.map_update.usable_range = p.map_update.usable_range_m;
  c.map_update.max_free_range = p.map_update.max_free_range_m;
  c.observation.sigma_hit = p.observation.sigma_hit_m;
  c.observation.z_hit = p.observation.z_hit;
  c.observation.z_floor = p.observation.z_floor;
  c.observation.scale = p.observation.scale;
  c.observation.window_cells = p.observation.window_cells;
  c.observation.beam_step = p.observation.beam_step;
  c.observation.free_offset_cells = p.observation.free_offset_cells;
  c.observation.occupied_threshold = p.observation.occupied_threshold;
  c.observation.usable_range = p.observation.usable_range_m;
  c.matcher.linear_step = p.matcher.linear_step_m;
  c.matcher.angular_step = p.matcher.angular_step_rad;
  c.matcher.refinements = p.matcher.refinements;
  c.matcher.max_evaluations = p.matcher.max_evaluations;
  c.matcher.min_score_fraction = p.matcher.min_score_fraction;
  c.matcher.min_beams = p.matcher.min_beams;
  c.matcher.beam_stride = p.matcher.beam_stride;
  c.matcher.window_cells = p.matcher.window_cells;
  c.matcher.odometry_weight = p.matcher.odometry_weight;
  c.matcher.prior_step_fraction = p.matcher.prior_step_fraction;
  c.smp_sigma_xy = p.smp_sigma_xy_m;
  c.smp_sigma_theta = p.smp_sigma_theta_rad;
  c.smp_start = static_cast<rbslam::SmpStart>(smp_start);
  c.smp_start_scale = p.smp_start_scale;
  c.look_ahead.localisation_particles = p.look_ahead.localisation_particles;
  c.look_ahead.steps = p.look_ahead.steps;
  c.look_ahead.resample_threshold = p.look_ahead.resample_threshold;
  c.look_ahead.beam_stride = p.look_ahead.beam_stride;
  c.look_ahead.sampling = p.look_ahead.scan_matched != 0 ? rbslam::LookAheadSampling::kScanMatched
                                                         : rbslam::LookAheadSampling::kOdometry;
  c.look_ahead.motion_mixture = p.look_ahead.motion_mixture;
  c.look_ahead.guide_starts = p.look_ahead.guide_starts;
  c.look_ahead.guide_on_poor_match = p.look_ahead.guide_on_poor_match != 0;
  c.weight_scale = p.weight_scale;
  c.resampling = static_cast<rbslam::ResamplingScheme>(resampling);
  c.resample_threshold = p.resample_threshold;
  c.min_translation = p.min_translation_m;
  c.min_rotation = p.min_rotation_rad;
  c.max_translation_increment = p.max_translation_increment_m;
  c.max_rotation_increment = p.max_rotation_increment_rad;
  *out = c;
  *start = Se2f(p.start.x, p.start.y, p.start.theta);
  return Status::Ok();
}

template <class Config>
rbslam_grid* Construct(void* storage, rbslam_grid_preset preset) {
  using Layout = rbslam::c_api::Layout<rbslam_grid, GridBox<Config>>;
  auto* g = new (storage) rbslam_grid();
  auto* box = new (static_cast<unsigned char*>(storage) + Layout::kBodyOffset) GridBox<Config>();
  g->preset = preset;
  g->core = &box->slam;
  g->ranges = box->ranges;
  g->max_beams = Config::kMaxBeams;
  g->max_particles = Config::kParticles;
  g->table_patches = Config::kTablePatches;
  return g;
}

/// Capacities of a preset; false for an unknown one.
bool Capacity(rbslam_grid_preset preset, std::int32_t* particles, std::int32_t* beams,
              std::int32_t* table_patches) {
  switch (rbslam::c_api::EnumInt(preset)) {
    case RBSLAM_GRID_SMALL:
      *particles = SmallConfig::kParticles;
      *beams = SmallConfig::kMaxBeams;
      *table_patches = SmallConfig::kTablePatches;
      return true;
    case RBSLAM_GRID_HOST:
      *particles = HostConfig::kParticles;
      *beams = HostConfig::kMaxBeams;
      *table_patches = HostConfig::kTablePatches;
      return true;
    default: return false;
  }
}

/// Particle index from the C side (-1 = best when `allow_best`); false when out of range.
bool ParticleIndex(const rbslam_grid* g, std::int32_t i, bool allow_best, int* out) {
  if (allow_best && i == -1) {
    *out = g->core->best_particle();
    return true;
  }
  if (i < 0 || i >= g->core->particle_count()) return false;
  *out = i;
  return true;
}

rbslam_pose2 ToC(const Se2f& pose) { return rbslam_pose2{pose.x(), pose.y(), pose.theta()}; }

}  // namespace

extern "C" {

void rbslam_grid_default_params(rbslam_grid_params* p) {
  if (p == nullptr) return;
  const GridSlamParams c;
  p->proposal = static_cast<rbslam_grid_proposal>(static_cast<int>(c.proposal));
  p->particles = c.particles;
  p->seed = c.seed;
  p->start = rbslam_pose2{0.0f, 0.0f, 0.0f};
  p->map.resolution_m = c.map.resolution;
  p->map.origin_x_m = 0.0f;
  p->map.origin_y_m = 0.0f;
  p->map.width_cells = 0;
  p->map.height_cells = 0;
  p->robot_T_laser = ToC(c.robot_T_laser);
  p->motion.alpha1 = c.motion.alpha1;
  p->motion.alpha2 = c.motion.alpha2;
  p->motion.alpha3 = c.motion.alpha3;
  p->motion.alpha4 = c.motion.alpha4;
  p->motion.min_sigma_trans = c.motion.min_sigma_trans;
  p->motion.min_sigma_rot = c.motion.min_sigma_rot;
  p->map_update.log_odds_free = c.map_update.log_odds_free;
  p->map_update.log_odds_occupied = c.map_update.log_odds_occupied;
  p->map_update.log_odds_clamp = c.map_update.log_odds_clamp;
  p->map_update.usable_range_m = c.map_update.usable_range;
  p->map_update.max_free_range_m = c.map_update.max_free_range;
  p->observation.sigma_hit_m = c.observation.sigma_hit;
  p->observation.z_hit = c.observation.z_hit;
  p->observation.z_floor = c.observation.z_floor;
  p->observation.scale = c.observation.scale;
  p->observation.window_cells = c.observation.window_cells;
  p->observation.beam_step = c.observation.beam_step;
  p->observation.free_offset_cells = c.observation.free_offset_cells;
  p->observation.occupied_threshold = c.observation.occupied_threshold;
  p->observation.usable_range_m = c.observation.usable_range;
  p->matcher.linear_step_m = c.matcher.linear_step;
  p->matcher.angular_step_rad = c.matcher.angular_step;
  p->matcher.refinements = c.matcher.refinements;
  p->matcher.max_evaluations = c.matcher.max_evaluations;
  p->matcher.min_score_fraction = c.matcher.min_score_fraction;
  p->matcher.min_beams = c.matcher.min_beams;
  p->matcher.beam_stride = c.matcher.beam_stride;
  p->matcher.window_cells = c.matcher.window_cells;
  p->matcher.odometry_weight = c.matcher.odometry_weight;
  p->matcher.prior_step_fraction = c.matcher.prior_step_fraction;
  p->smp_sigma_xy_m = c.smp_sigma_xy;
  p->smp_sigma_theta_rad = c.smp_sigma_theta;
  p->smp_start = static_cast<rbslam_smp_start>(static_cast<int>(c.smp_start));
  p->smp_start_scale = c.smp_start_scale;
  p->look_ahead.localisation_particles = c.look_ahead.localisation_particles;
  p->look_ahead.steps = c.look_ahead.steps;
  p->look_ahead.resample_threshold = c.look_ahead.resample_threshold;
  p->look_ahead.beam_stride = c.look_ahead.beam_stride;
  p->look_ahead.scan_matched = c.look_ahead.sampling == rbslam::LookAheadSampling::kScanMatched;
  p->look_ahead.motion_mixture = c.look_ahead.motion_mixture;
  p->look_ahead.guide_starts = c.look_ahead.guide_starts;
  p->look_ahead.guide_on_poor_match = c.look_ahead.guide_on_poor_match ? 1 : 0;
  p->weight_scale = c.weight_scale;
  p->resampling = static_cast<rbslam_resampling>(static_cast<int>(c.resampling));
  p->resample_threshold = c.resample_threshold;
  p->min_translation_m = c.min_translation;
  p->min_rotation_rad = c.min_rotation;
  p->max_translation_increment_m = c.max_translation_increment;
  p->max_rotation_increment_rad = c.max_rotation_increment;
}

size_t rbslam_grid_storage_size(rbslam_grid_preset preset) {
  switch (rbslam::c_api::EnumInt(preset)) {
    case RBSLAM_GRID_SMALL: return SmallLayout::kSize;
    case RBSLAM_GRID_HOST: return HostLayout::kSize;
    default: return 0;
  }
}

size_t rbslam_grid_storage_align(rbslam_grid_preset preset) {
  switch (rbslam::c_api::EnumInt(preset)) {
    case RBSLAM_GRID_SMALL: return SmallLayout::kAlign;
    case RBSLAM_GRID_HOST: return HostLayout::kAlign;
    default: return 0;
  }
}

rbslam_status rbslam_grid_preset_capacity(rbslam_grid_preset preset, int32_t* particles,
                                          int32_t* beams, int32_t* max_map_cells) {
  std::int32_t n = 0;
  std::int32_t b = 0;
  std::int32_t patches = 0;
  if (!Capacity(preset, &n, &b, &patches)) return RBSLAM_INVALID_ARGUMENT;
  if (particles != nullptr) *particles = n;
  if (beams != nullptr) *beams = b;
  if (max_map_cells != nullptr) *max_map_cells = patches * rbslam::kPatchSide * rbslam::kPatchSide;
  return RBSLAM_OK;
}

rbslam_status rbslam_grid_init(void* storage, size_t size, rbslam_grid_preset preset,
                               const rbslam_grid_params* params, rbslam_grid** out) {
  if (out == nullptr || params == nullptr) return RBSLAM_INVALID_ARGUMENT;
  std::int32_t particles = 0;
  std::int32_t beams = 0;
  std::int32_t patches = 0;
  if (!Capacity(preset, &particles, &beams, &patches)) return RBSLAM_INVALID_ARGUMENT;
  const Status st = rbslam::c_api::CheckStorage(storage, size, rbslam_grid_storage_size(preset),
                                                rbslam_grid_storage_align(preset));
  if (!st.ok()) return ToC(st);
  GridSlamParams c;
  Se2f start;
  const Status valid = Convert(*params, patches, &c, &start);
  if (!valid.ok()) return ToC(valid);
  rbslam_grid* g = rbslam::c_api::EnumInt(preset) == RBSLAM_GRID_SMALL
                       ? Construct<SmallConfig>(storage, preset)
                       : Construct<HostConfig>(storage, preset);
  const Status init = g->core->Init(c, start);
  if (!init.ok()) {
    g->magic = 0;  // constructed but not usable: the handle is not handed out
    return ToC(init);
  }
  g->magic = rbslam::c_api::kGridMagic;
  *out = g;
  return RBSLAM_OK;
}

rbslam_status rbslam_grid_reset(rbslam_grid* g, const rbslam_grid_params* params) {
  if (!Valid(g) || params == nullptr) return RBSLAM_INVALID_ARGUMENT;
  GridSlamParams c;
  Se2f start;
  const Status valid = Convert(*params, g->table_patches, &c, &start);
  if (!valid.ok()) return ToC(valid);
  return ToC(g->core->Init(c, start));  // validates before touching the filter
}

rbslam_status rbslam_grid_update(rbslam_grid* g, const rbslam_pose2* u,
                                 const rbslam_laser_scan* scan, rbslam_scan_check* check) {
  rbslam::ScanCheck cc;
  Status st = Status::Ok();
  if (!Valid(g) || u == nullptr || scan == nullptr || scan->ranges == nullptr) {
    st = Status::InvalidArgument();
  } else if (scan->count < 1) {
    st = Status::InvalidArgument();
    cc.problem = rbslam::ScanProblem::kEmpty;
  } else if (scan->count > g->max_beams) {
    st = Status::OutOfRange();
    cc.problem = rbslam::ScanProblem::kOverCapacity;
  } else {
    const int policy = rbslam::c_api::EnumInt(scan->policy);
    rbslam::LaserScanView view;
    view.ranges = Span<const float>(scan->ranges, static_cast<std::size_t>(scan->count));
    view.angle_min = scan->angle_min_rad;
    view.angle_increment = scan->angle_increment_rad;
    view.range_max = scan->range_max_m;
    if (policy == RBSLAM_RANGES_REJECT || policy == RBSLAM_RANGES_NO_RETURN) {
      const auto p = policy == RBSLAM_RANGES_REJECT ? rbslam::InvalidRangePolicy::kReject
                                                    : rbslam::InvalidRangePolicy::kNoReturn;
      st = rbslam::CheckScan(view.ranges, view.angle_min, view.angle_increment, view.range_max,
                             g->max_beams, p, &cc);
      if (st.ok()) {
        rbslam::CopyRanges(view.ranges, view.range_max, p, g->ranges);
        view.ranges = Span<const float>(g->ranges, view.ranges.size());
      }
    } else if (policy != RBSLAM_RANGES_STORED) {
      st = Status::InvalidArgument();
    }
    if (st.ok()) st = g->core->Update(Se2f(u->x, u->y, u->theta), view, &cc);
  }
  if (check != nullptr) {
    check->problem = static_cast<rbslam_scan_problem>(static_cast<int>(cc.problem));
    check->beam = cc.beam;
  }
  return ToC(st);
}

rbslam_status rbslam_grid_flush(rbslam_grid* g) {
  if (!Valid(g)) return RBSLAM_INVALID_ARGUMENT;
  return ToC(g->core->Flush());
}

rbslam_status rbslam_grid_telemetry_get(const rbslam_grid* g, rbslam_grid_telemetry* out) {
  if (!Valid(g) || out == nullptr) return RBSLAM_INVALID_ARGUMENT;
  const rbslam::StepTelemetry& t = g->core->telemetry();
  out->update_index = t.update_index;
  out->processed = t.processed ? 1 : 0;
  out->pending_scans = t.pending_scans;
  out->neff = t.neff;
  out->resampled = t.resampled ? 1 : 0;
  out->best_particle = t.best_particle;
  out->patches_in_use = t.patches_in_use;
  out->patch_capacity = t.patch_capacity;
  out->not_integrated = t.not_integrated;
  out->smp_fallbacks = t.smp_fallbacks;
  out->total_steps = t.total_steps;
  out->total_resamplings = t.total_resamplings;
  return RBSLAM_OK;
}

int32_t rbslam_grid_particle_count(const rbslam_grid* g) {
  return Valid(g) ? g->core->particle_count() : 0;
}

int32_t rbslam_grid_best_particle(const rbslam_grid* g) {
  return Valid(g) ? g->core->best_particle() : -1;
}

rbslam_status rbslam_grid_best_pose(const rbslam_grid* g, rbslam_pose2* pose) {
  if (!Valid(g) || pose == nullptr) return RBSLAM_INVALID_ARGUMENT;
  *pose = ToC(g->core->best_pose());
  return RBSLAM_OK;
}

rbslam_status rbslam_grid_particle(const rbslam_grid* g, int32_t i, rbslam_pose2* pose,
                                   float* weight) {
  if (!Valid(g) || pose == nullptr) return RBSLAM_INVALID_ARGUMENT;
  int k = 0;
  if (!ParticleIndex(g, i, false, &k)) return RBSLAM_OUT_OF_RANGE;
  *pose = ToC(g->core->pose(k));
  if (weight != nullptr) *weight = g->core->weight(k);
  return RBSLAM_OK;
}

rbslam_status rbslam_grid_copy_trajectory(const rbslam_grid* g, int32_t i,
                                          rbslam_grid_trajectory_point* out, size_t capacity,
                                          size_t* count) {
  if (!Valid(g) || count == nullptr || (out == nullptr && capacity > 0)) {
    return RBSLAM_INVALID_ARGUMENT;
  }
  int k = 0;
  if (!ParticleIndex(g, i, true, &k)) return RBSLAM_OUT_OF_RANGE;
  // Walk the shared tree from the head (newest) back; keep the newest `capacity` poses.
  const rbslam::GridTrajectoryPoolBase& tree = g->core->trajectories();
  const rbslam::TrajectoryNodeId head = g->core->trajectory_head(k);
  const std::size_t n = static_cast<std::size_t>(tree.Length(head));
  const std::size_t kept = n < capacity ? n : capacity;
  rbslam::TrajectoryNodeId id = head;
  for (std::size_t j = 0; j < kept && id != rbslam::kNoNode; ++j) {
    const rbslam::TrajectoryPoint& point = tree.point(id);
    rbslam_grid_trajectory_point& dst = out[kept - 1 - j];
    dst.pose = ToC(point.world_T_robot);
    dst.scan_index = point.scan_index;
    id = tree.parent(id);
  }
  *count = kept;
  return RBSLAM_OK;
}

rbslam_status rbslam_grid_map_info_get(const rbslam_grid* g, rbslam_grid_map_info* info) {
  if (!Valid(g) || info == nullptr) return RBSLAM_INVALID_ARGUMENT;
  const rbslam::GridGeometry& m = g->core->params().map;
  info->resolution_m = m.resolution;
  info->origin_x_m = m.origin_x;
  info->origin_y_m = m.origin_y;
  info->width_cells = m.width;
  info->height_cells = m.height;
  return RBSLAM_OK;
}

rbslam_status rbslam_grid_world_to_cell(const rbslam_grid* g, float x, float y, int32_t* cx,
                                        int32_t* cy) {
  if (!Valid(g) || cx == nullptr || cy == nullptr || !Finite(x) || !Finite(y)) {
    return RBSLAM_INVALID_ARGUMENT;
  }
  // The filter's own cell arithmetic (CellFrame: far points clamp before any conversion), so a
  // point near a cell border names the cell the filter writes.
  const rbslam::OccupancyGrid& map = g->core->best_map();
  int ix = 0;
  int iy = 0;
  map.WorldToCell(x, y, &ix, &iy);
  if (!map.Contains(ix, iy)) return RBSLAM_OUT_OF_RANGE;
  *cx = static_cast<std::int32_t>(ix);
  *cy = static_cast<std::int32_t>(iy);
  return RBSLAM_OK;
}

rbslam_status rbslam_grid_cell(const rbslam_grid* g, int32_t cx, int32_t cy, float* log_odds,
                               float* probability) {
  if (!Valid(g)) return RBSLAM_INVALID_ARGUMENT;
  const rbslam::OccupancyGrid& map = g->core->best_map();
  if (!map.Contains(cx, cy)) return RBSLAM_OUT_OF_RANGE;
  if (log_odds != nullptr) *log_odds = map.LogOdds(cx, cy);
  if (probability != nullptr) *probability = map.Probability(cx, cy);
  return RBSLAM_OK;
}

rbslam_status rbslam_grid_copy_map_window(const rbslam_grid* g, int32_t i, int32_t cx0,
                                          int32_t cy0, int32_t width, int32_t height,
                                          int8_t* out, size_t out_size) {
  if (!Valid(g) || out == nullptr || width <= 0 || height <= 0) return RBSLAM_INVALID_ARGUMENT;
  const auto cells = static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height);
  if (cells > out_size) return RBSLAM_INVALID_ARGUMENT;
  // The window's far corner must be representable (cx0 + width - 1 without overflow).
  if (static_cast<std::int64_t>(cx0) + width > INT32_MAX ||
      static_cast<std::int64_t>(cy0) + height > INT32_MAX) {
    return RBSLAM_INVALID_ARGUMENT;
  }
  int k = 0;
  if (!ParticleIndex(g, i, true, &k)) return RBSLAM_OUT_OF_RANGE;
  rbslam::CellReader reader(g->core->map(k));
  for (std::int32_t y = 0; y < height; ++y) {
    int8_t* row = out + static_cast<std::size_t>(y) * static_cast<std::size_t>(width);
    for (std::int32_t x = 0; x < width; ++x) row[x] = reader.LogOddsQ(cx0 + x, cy0 + y);
  }
  return RBSLAM_OK;
}

}  // extern "C"

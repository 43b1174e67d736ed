#include "mono_eval/metrics.h"

#include <algorithm>
#include <cmath>

namespace rbslam::mono_eval {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  const double lower = *std::max_element(v.begin(), v.begin() + static_cast<long>(mid));
  return 0.5 * (lower + upper);
}

}  // namespace

Status ComputeAte(const std::vector<Se3d>& gt, const std::vector<Se3d>& est, AteStats* out) {
  if (gt.size() != est.size() || gt.empty()) return Status::InvalidArgument();
  const std::size_t n = gt.size();
  const double inv_n = 1.0 / static_cast<double>(n);
  AteStats a;
  a.count = n;
  std::vector<double> norms(n);
  std::vector<Vec3d> e(n), rpy(n), rpy_world(n);
  double sum2 = 0.0, rot2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    e[i] = est[i].translation() - gt[i].translation();
    norms[i] = e[i].norm();
    sum2 += norms[i] * norms[i];
    a.mean_m += norms[i] * inv_n;
    a.max_m = std::max(a.max_m, norms[i]);
    a.position_mean_m += e[i] * inv_n;
    a.position_rms_m += e[i].cwiseProduct(e[i]) * inv_n;
    const So3<double> d = gt[i].rotation().Inverse() * est[i].rotation();
    rpy[i] = d.ToRollPitchYaw();
    a.rpy_mean_rad += rpy[i] * inv_n;
    rpy_world[i] = (est[i].rotation() * gt[i].rotation().Inverse()).ToRollPitchYaw();
    a.rpy_world_mean_rad += rpy_world[i] * inv_n;
    rot2 += d.Log().squaredNorm();
    if (i > 0) a.path_length_m += (gt[i].translation() - gt[i - 1].translation()).norm();
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3d de = e[i] - a.position_mean_m;
    const Vec3d dr = rpy[i] - a.rpy_mean_rad;
    const Vec3d dw = rpy_world[i] - a.rpy_world_mean_rad;
    a.position_sigma_m += de.cwiseProduct(de) * inv_n;
    a.rpy_sigma_rad += dr.cwiseProduct(dr) * inv_n;
    a.rpy_world_sigma_rad += dw.cwiseProduct(dw) * inv_n;
  }
  a.position_sigma_m = a.position_sigma_m.cwiseSqrt();
  a.position_rms_m = a.position_rms_m.cwiseSqrt();
  a.rpy_sigma_rad = a.rpy_sigma_rad.cwiseSqrt();
  a.rpy_world_sigma_rad = a.rpy_world_sigma_rad.cwiseSqrt();
  a.rmse_m = std::sqrt(sum2 * inv_n);
  a.median_m = Median(norms);
  a.rotation_rmse_rad = std::sqrt(rot2 * inv_n);
  a.rmse_percent = a.path_length_m > 0.0 ? 100.0 * a.rmse_m / a.path_length_m : 0.0;
  *out = a;
  return Status::Ok();
}

Status ComputeRpe(const std::vector<Se3d>& gt, const std::vector<Se3d>& est,
                  const std::vector<double>& times_s, const RpeOptions& options, RpeStats* out) {
  if (gt.size() != est.size()) return Status::InvalidArgument();
  if (!(options.delta > 0.0) || !std::isfinite(options.delta)) return Status::InvalidArgument();
  const std::size_t n = gt.size();
  std::vector<std::size_t> pair_i, pair_j;
  if (options.unit == DeltaUnit::kFrames) {
    if (options.delta != std::floor(options.delta) || options.delta > 1e9) {
      return Status::InvalidArgument();
    }
    const auto delta = static_cast<std::size_t>(options.delta);
    for (std::size_t i = 0; i + delta < n; ++i) {
      pair_i.push_back(i);
      pair_j.push_back(i + delta);
    }
  } else {
    if (times_s.size() != n) return Status::InvalidArgument();
    std::size_t j = 0;
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const double target = times_s[i] + options.delta;
      if (target > times_s[n - 1] + 1e-9) break;
      j = std::max(j, i + 1);
      // times are increasing: advance while the next one is at least as close.
      while (j + 1 < n && std::fabs(times_s[j + 1] - target) <= std::fabs(times_s[j] - target)) ++j;
      pair_i.push_back(i);
      pair_j.push_back(j);
    }
  }
  RpeStats r;
  r.count = pair_i.size();
  if (r.count == 0) {
    *out = r;
    return Status::Ok();
  }
  std::vector<double> trans(r.count);
  double t2 = 0.0, a2 = 0.0;
  for (std::size_t k = 0; k < r.count; ++k) {
    const std::size_t i = pair_i[k], j = pair_j[k];
    const Se3d error = (gt[i].Inverse() * gt[j]).Inverse() * (est[i].Inverse() * est[j]);
    trans[k] = error.translation().norm();
    const double angle = error.rotation().Log().norm();
    t2 += trans[k] * trans[k];
    a2 += angle * angle;
    r.trans_mean_m += trans[k];
    r.trans_max_m = std::max(r.trans_max_m, trans[k]);
    r.rot_mean_rad += angle;
    r.rot_max_rad = std::max(r.rot_max_rad, angle);
  }
  const double inv_m = 1.0 / static_cast<double>(r.count);
  r.trans_rmse_m = std::sqrt(t2 * inv_m);
  r.trans_mean_m *= inv_m;
  r.trans_median_m = Median(trans);
  r.rot_rmse_rad = std::sqrt(a2 * inv_m);
  r.rot_mean_rad *= inv_m;
  *out = r;
  return Status::Ok();
}

}  // namespace rbslam::mono_eval

#include "mono_eval/evaluate.h"

#include <cmath>
#include <cstdio>

namespace rbslam::mono_eval {

Status Evaluate(const std::vector<StampedPose>& gt, const std::vector<StampedPose>& est,
                const EvalOptions& options, EvalResult* out, std::string* error) {
  if (!(options.max_dt_s > 0.0) || !std::isfinite(options.max_dt_s) ||
      !std::isfinite(options.offset_s)) {
    *error = "the association tolerance must be a finite number > 0";
    return Status::InvalidArgument();
  }
  EvalResult r;
  r.gt_count = gt.size();
  r.est_count = est.size();
  std::vector<double> t_gt(gt.size()), t_est(est.size());
  for (std::size_t i = 0; i < gt.size(); ++i) t_gt[i] = gt[i].timestamp_s;
  for (std::size_t i = 0; i < est.size(); ++i) t_est[i] = est[i].timestamp_s;
  r.matches = AssociateTimestamps(t_gt, t_est, options.max_dt_s, options.offset_s);
  const std::size_t need = options.min_matches < 3 ? 3 : options.min_matches;
  if (r.matches.size() < need) {
    char buf[160];
    std::snprintf(buf, sizeof(buf),
                  "too few associated poses: %zu (of %zu ground-truth, %zu estimated, "
                  "max dt %.4g s), need %zu",
                  r.matches.size(), gt.size(), est.size(), options.max_dt_s, need);
    *error = buf;
    *out = std::move(r);
    return Status::NotFound();
  }
  std::vector<Se3d> est_matched;
  for (const Match& m : r.matches) {
    r.times_s.push_back(gt[m.first].timestamp_s);
    r.gt.push_back(gt[m.first].world_T_body);
    est_matched.push_back(est[m.second].world_T_body);
  }
  const Status aligned = AlignTrajectory(r.gt, est_matched, options.align, &r.alignment);
  if (!aligned.ok()) {
    *error = aligned == Status::Degenerate()
                 ? "degenerate alignment: the matched positions are collinear or coincident"
                 : "alignment failed (non-finite positions?)";
    *out = std::move(r);
    return aligned == Status::Degenerate() ? aligned : Status::InvalidArgument();
  }
  for (const Se3d& p : est_matched) r.est_aligned.push_back(r.alignment.gt_S_est.Apply(p));
  Status s = ComputeAte(r.gt, r.est_aligned, &r.ate);
  if (s.ok()) s = ComputeRpe(r.gt, r.est_aligned, r.times_s, options.rpe, &r.rpe);
  if (!s.ok()) {
    *error = "invalid RPE delta (frames: an integer >= 1; seconds: > 0)";
    *out = std::move(r);
    return s;
  }
  *out = std::move(r);
  return Status::Ok();
}

}  // namespace rbslam::mono_eval

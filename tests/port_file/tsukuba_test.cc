// The Tsukuba source on the real frames (RBSLAM_DATA_DIR or ../shared/data; skipped when
// absent), and the check of its ground-truth convention: with world_T_camera = (S R S, t / 100),
// S = diag(1, -1, -1), the essential matrix E = [t]x R of frames i -> i + 5 must fit
// point matches found in the images (small Sampson errors), and the plain readings of R
// (camera-to-world R, or world-to-camera R) must fit much worse.
// Matches: Harris corners in frame i, matched into frame i + 5 by zero-mean normalised
// cross-correlation, coarse to fine over a 3-level box pyramid (search +-80 px at full
// resolution), kept when the match from frame i + 5 back to frame i returns within 1 px.
#include <doctest/doctest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "test_files.h"
#include "rbslam/port_file/image_reader.h"
#include "rbslam/port_file/tsukuba_source.h"

using rbslam::Mat3d;
using rbslam::PinholeCamera;
using rbslam::Se3d;
using rbslam::So3;
using rbslam::Span;
using rbslam::Status;
using rbslam::Vec3d;
using namespace rbslam::port_file;

namespace {

std::string DataDir(const char* rel) {
  const std::string frame = rbslam::test::SharedDataPath((std::string(rel) + "/frame_00000.jpg").c_str());
  return frame.empty() ? std::string() : frame.substr(0, frame.size() - std::string("/frame_00000.jpg").size());
}

/// A grey image owned by the test.
struct Grey {
  int w = 0, h = 0;
  std::vector<std::uint8_t> px;
  int at(int x, int y) const { return px[static_cast<std::size_t>(y * w + x)]; }
};

Grey Half(const Grey& in) {
  Grey out;
  out.w = in.w / 2;
  out.h = in.h / 2;
  out.px.resize(static_cast<std::size_t>(out.w * out.h));
  for (int y = 0; y < out.h; ++y) {
    for (int x = 0; x < out.w; ++x) {
      const int s = in.at(2 * x, 2 * y) + in.at(2 * x + 1, 2 * y) + in.at(2 * x, 2 * y + 1) +
                    in.at(2 * x + 1, 2 * y + 1);
      out.px[static_cast<std::size_t>(y * out.w + x)] = static_cast<std::uint8_t>((s + 2) / 4);
    }
  }
  return out;
}

struct Pyramid {
  Grey level[3];
};

Pyramid Load(TsukubaSource* source, std::int64_t index) {
  Pyramid p;
  std::vector<std::uint8_t> storage(640 * 480);
  Frame f;
  REQUIRE(source->Seek(index).ok());
  REQUIRE(source->Next(Span<std::uint8_t>(storage.data(), storage.size()), &f).ok());
  p.level[0].w = f.image.width();
  p.level[0].h = f.image.height();
  p.level[0].px.assign(storage.begin(), storage.begin() + f.image.width() * f.image.height());
  p.level[1] = Half(p.level[0]);
  p.level[2] = Half(p.level[1]);
  return p;
}

/// ZNCC of the (2r+1)^2 patches centred at (x0, y0) in a and (x1, y1) in b; -2 when outside.
double Zncc(const Grey& a, int x0, int y0, const Grey& b, int x1, int y1, int r) {
  if (x0 < r || y0 < r || x0 + r >= a.w || y0 + r >= a.h) return -2.0;
  if (x1 < r || y1 < r || x1 + r >= b.w || y1 + r >= b.h) return -2.0;
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  const int n = (2 * r + 1) * (2 * r + 1);
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      const double va = a.at(x0 + dx, y0 + dy), vb = b.at(x1 + dx, y1 + dy);
      sa += va;
      sb += vb;
      saa += va * va;
      sbb += vb * vb;
      sab += va * vb;
    }
  }
  const double cov = sab - sa * sb / n, va = saa - sa * sa / n, vb = sbb - sb * sb / n;
  if (va < 1e-6 || vb < 1e-6) return -2.0;
  return cov / std::sqrt(va * vb);
}

/// Best match of a's (x, y) (full resolution) in b, coarse to fine; false when weak.
bool Match(const Pyramid& a, const Pyramid& b, int x, int y, double* mx, double* my,
           double* score) {
  // Level 2: search +-20 px (80 px at full resolution), 7x7 patches.
  int bx = x / 4, by = y / 4;
  double best = -2.0;
  int best_x = bx, best_y = by;
  for (int dy = -20; dy <= 20; ++dy) {
    for (int dx = -20; dx <= 20; ++dx) {
      const double s = Zncc(a.level[2], x / 4, y / 4, b.level[2], bx + dx, by + dy, 3);
      if (s > best) {
        best = s;
        best_x = bx + dx;
        best_y = by + dy;
      }
    }
  }
  if (best < 0.6) return false;
  // Levels 1 and 0: +-2 px around the doubled estimate, 9x9 then 11x11 patches.
  const int radius[2] = {4, 5};
  for (int level = 1; level >= 0; --level) {
    const int scale = 1 << level;
    const int cx = best_x * 2 + 1, cy = best_y * 2 + 1;
    best = -2.0;
    for (int dy = -2; dy <= 2; ++dy) {
      for (int dx = -2; dx <= 2; ++dx) {
        const double s = Zncc(a.level[level], x / scale, y / scale, b.level[level], cx + dx,
                              cy + dy, radius[1 - level]);
        if (s > best) {
          best = s;
          best_x = cx + dx;
          best_y = cy + dy;
        }
      }
    }
  }
  if (best < 0.9) return false;
  // Sub-pixel: a parabola through the scores at +-1 px on each axis.
  const Grey& a0 = a.level[0];
  const Grey& b0 = b.level[0];
  const double l = Zncc(a0, x, y, b0, best_x - 1, best_y, 5), r = Zncc(a0, x, y, b0, best_x + 1, best_y, 5);
  const double u = Zncc(a0, x, y, b0, best_x, best_y - 1, 5), d = Zncc(a0, x, y, b0, best_x, best_y + 1, 5);
  double ox = 0.0, oy = 0.0;
  if (l > -2 && r > -2 && (l + r - 2 * best) < 0) ox = 0.5 * (l - r) / (l + r - 2 * best);
  if (u > -2 && d > -2 && (u + d - 2 * best) < 0) oy = 0.5 * (u - d) / (u + d - 2 * best);
  *mx = best_x + std::clamp(ox, -0.5, 0.5);
  *my = best_y + std::clamp(oy, -0.5, 0.5);
  *score = best;
  return true;
}

struct Corner {
  int x, y;
  double response;
};

/// Harris corners (k = 0.04, 5x5 window of central-difference gradients), 8-px suppression.
std::vector<Corner> Harris(const Grey& g, int border, std::size_t max_corners) {
  std::vector<double> resp(static_cast<std::size_t>(g.w * g.h), 0.0);
  for (int y = border; y < g.h - border; ++y) {
    for (int x = border; x < g.w - border; ++x) {
      double xx = 0, yy = 0, xy = 0;
      for (int dy = -2; dy <= 2; ++dy) {
        for (int dx = -2; dx <= 2; ++dx) {
          const double ix = g.at(x + dx + 1, y + dy) - g.at(x + dx - 1, y + dy);
          const double iy = g.at(x + dx, y + dy + 1) - g.at(x + dx, y + dy - 1);
          xx += ix * ix;
          yy += iy * iy;
          xy += ix * iy;
        }
      }
      resp[static_cast<std::size_t>(y * g.w + x)] = xx * yy - xy * xy - 0.04 * (xx + yy) * (xx + yy);
    }
  }
  std::vector<Corner> all;
  for (int y = border; y < g.h - border; ++y) {
    for (int x = border; x < g.w - border; ++x) {
      const double v = resp[static_cast<std::size_t>(y * g.w + x)];
      if (v <= 1e6) continue;
      bool peak = true;
      for (int dy = -8; dy <= 8 && peak; ++dy) {
        for (int dx = -8; dx <= 8; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if ((dx || dy) && xx >= 0 && yy >= 0 && xx < g.w && yy < g.h &&
              resp[static_cast<std::size_t>(yy * g.w + xx)] >= v) {
            peak = false;
            break;
          }
        }
      }
      if (peak) all.push_back(Corner{x, y, v});
    }
  }
  std::sort(all.begin(), all.end(), [](const Corner& a, const Corner& b) { return a.response > b.response; });
  if (all.size() > max_corners) all.resize(max_corners);
  return all;
}

struct PixelMatch {
  double x0, y0, x1, y1;
};

std::vector<PixelMatch> MatchFrames(const Pyramid& a, const Pyramid& b) {
  std::vector<PixelMatch> out;
  for (const Corner& c : Harris(a.level[0], 40, 250)) {
    double mx, my, s, bx, by, bs;
    if (!Match(a, b, c.x, c.y, &mx, &my, &s)) continue;
    if (!Match(b, a, static_cast<int>(std::lround(mx)), static_cast<int>(std::lround(my)), &bx, &by, &bs)) continue;
    if (std::hypot(bx - c.x, by - c.y) > 1.0) continue;  // forward-backward check
    out.push_back(PixelMatch{static_cast<double>(c.x), static_cast<double>(c.y), mx, my});
  }
  return out;
}

Mat3d Skew(const Vec3d& v) {
  Mat3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

/// Median Sampson distance [px] of the matches under the relative pose of world_T_c0, world_T_c1.
double MedianSampson(const std::vector<PixelMatch>& m, const Se3d& world_T_c0,
                     const Se3d& world_T_c1, double* fraction_under_2px) {
  const Se3d c1_T_c0 = world_T_c1.Inverse() * world_T_c0;
  const Vec3d t = c1_T_c0.translation().normalized();
  const Mat3d e = Skew(t) * c1_T_c0.rotation().matrix();
  Mat3d k;
  k << 615, 0, 320, 0, 615, 240, 0, 0, 1;
  const Mat3d k_inv = k.inverse();
  const Mat3d f = k_inv.transpose() * e * k_inv;
  std::vector<double> d;
  std::size_t under = 0;
  for (const PixelMatch& p : m) {
    const Vec3d x0(p.x0, p.y0, 1.0), x1(p.x1, p.y1, 1.0);
    const Vec3d fx0 = f * x0, ftx1 = f.transpose() * x1;
    const double r = x1.dot(fx0);
    const double den = fx0.x() * fx0.x() + fx0.y() * fx0.y() + ftx1.x() * ftx1.x() + ftx1.y() * ftx1.y();
    const double dist = std::sqrt(r * r / den);
    d.push_back(dist);
    if (dist < 2.0) ++under;
  }
  std::sort(d.begin(), d.end());
  *fraction_under_2px = static_cast<double>(under) / static_cast<double>(d.size());
  return d[d.size() / 2];
}

}  // namespace

TEST_CASE("TsukubaSource on the real data: 150 frames 640x480, camera, downsampling") {
  const std::string dir = DataDir("tsukuba");
  if (dir.empty()) {
    MESSAGE("skipping: tsukuba/ not found (set RBSLAM_DATA_DIR)");
    return;
  }
  TsukubaSource source;
  REQUIRE(source.Open(dir.c_str()).ok());
  CHECK(source.frame_count() == 150);
  auto cam = source.Camera();
  REQUIRE(cam.ok());
  CHECK(cam.value().fx() == 615.0f);
  CHECK(cam.value().cx() == 320.0f);
  CHECK(cam.value().width() == 640);
  std::vector<std::uint8_t> storage(640 * 480);
  Span<std::uint8_t> span(storage.data(), storage.size());
  Frame f;
  int frames = 0;
  Status s;
  while ((s = source.Next(span, &f)).ok()) {
    REQUIRE(f.image.width() == 640);
    REQUIRE(f.image.height() == 480);
    CHECK(f.timestamp_s == static_cast<double>(frames));
    ++frames;
  }
  CHECK(s == Status::NotFound());
  CHECK(frames == 150);

  TsukubaSource half;
  REQUIRE(half.Open(dir.c_str(), 2, 1.0 / 30.0).ok());
  auto half_cam = half.Camera();
  REQUIRE(half_cam.ok());
  CHECK(half_cam.value().fx() == 307.5f);
  CHECK(half_cam.value().cx() == 159.75f);
  CHECK(half_cam.value().cy() == 119.75f);
  CHECK(half_cam.value().width() == 320);
  CHECK(half_cam.value().height() == 240);
  REQUIRE(half.Seek(30).ok());
  REQUIRE(half.Next(span, &f).ok());
  CHECK(f.image.width() == 320);
  CHECK(f.timestamp_s == doctest::Approx(1.0));

  std::vector<StampedPose> gt;
  REQUIRE(source.ReadGroundTruth(&gt).ok());
  REQUIRE(gt.size() == 150);
  CHECK(gt[0].world_T_camera.translation().norm() == 0.0);
  CHECK(gt[0].world_T_camera.rotation().Log().norm() < 1e-9);
  // The camera travels about 3.77 m, mostly along +z (forward) of the first camera.
  double path = 0.0;
  for (std::size_t i = 1; i < gt.size(); ++i) {
    path += (gt[i].world_T_camera.translation() - gt[i - 1].world_T_camera.translation()).norm();
  }
  CHECK(path == doctest::Approx(3.77).epsilon(0.02));
  const Vec3d last = gt.back().world_T_camera.translation();
  MESSAGE("Tsukuba: path ", path, " m, last centre (", last.x(), ", ", last.y(), ", ", last.z(), ") m");
}

TEST_CASE("Tsukuba ground truth: R_wc = S R S fits the images' epipolar geometry, R and R^T do not") {
  const std::string dir = DataDir("tsukuba");
  if (dir.empty()) {
    MESSAGE("skipping: tsukuba/ not found (set RBSLAM_DATA_DIR)");
    return;
  }
  TsukubaSource source;
  REQUIRE(source.Open(dir.c_str()).ok());
  std::vector<StampedPose> gt;
  std::vector<TsukubaRawPose> raw;
  REQUIRE(source.ReadGroundTruth(&gt, &raw).ok());
  const Mat3d S = Vec3d(1, -1, -1).asDiagonal();
  // The readings compared: 0 = the documented one; 1 = R as camera-to-world; 2 = R as
  // world-to-camera; 3 = S R S with the translation also in the y-up axes (S t).
  const std::string kNames[4] = {"S R S, t", "R, t", "R^T, t", "S R S, S t"};
  auto pose = [&](int reading, std::size_t i) {
    const Vec3d t = raw[i].t_cm / 100.0;
    switch (reading) {
      case 1: return Se3d(So3<double>::FromMatrix(raw[i].r), t);
      case 2: return Se3d(So3<double>::FromMatrix(raw[i].r.transpose()), t);
      case 3: return Se3d(So3<double>::FromMatrix(S * raw[i].r * S), S * t);
      default: return gt[i].world_T_camera;
    }
  };
  std::vector<double> medians[4];
  std::size_t total_matches = 0;
  for (std::size_t i : {0, 20, 40, 60, 80, 100, 120, 140}) {
    const std::size_t j = i + 5;
    const Pyramid a = Load(&source, static_cast<std::int64_t>(i));
    const Pyramid b = Load(&source, static_cast<std::int64_t>(j));
    const std::vector<PixelMatch> m = MatchFrames(a, b);
    REQUIRE(m.size() >= 25);
    total_matches += m.size();
    double med[4], frac[4];
    for (int r = 0; r < 4; ++r) {
      med[r] = MedianSampson(m, pose(r, i), pose(r, j), &frac[r]);
      medians[r].push_back(med[r]);
    }
    MESSAGE("frames ", i, "->", j, ": ", m.size(), " matches; median Sampson [px] ", kNames[0],
            " ", med[0], " (", frac[0] * 100, "% < 2 px); ", kNames[1], " ", med[1], "; ",
            kNames[2], " ", med[2], "; ", kNames[3], " ", med[3]);
    CHECK(med[0] < 1.5);
    CHECK(frac[0] > 0.6);
    CHECK(med[1] > 4.0 * med[0]);
    CHECK(med[2] > 4.0 * med[0]);
  }
  CHECK(total_matches > 400);
  // The translation is in the first camera's own axes (x right, y down, z forward), not in the
  // y-up axes of R: S t fits far worse over the pairs (the first pairs barely move in y, so
  // compare the medians over all pairs).
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  MESSAGE("median over pairs [px]: ", kNames[0], " ", median(medians[0]), ", ", kNames[1], " ",
          median(medians[1]), ", ", kNames[2], " ", median(medians[2]), ", ", kNames[3], " ",
          median(medians[3]));
  CHECK(median(medians[3]) > 4.0 * median(medians[0]));
}

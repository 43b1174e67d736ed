#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "mono_eval/svg_plot.h"

using namespace rbslam;
using namespace rbslam::mono_eval;

namespace {

std::string Tmp(const char* name) { return std::string(RBSLAM_MONO_EVAL_TMP) + "/" + name; }

std::string ReadAll(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "r");
  REQUIRE(f != nullptr);
  std::string s;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof(buf), f)) > 0) s.append(buf, n);
  std::fclose(f);
  return s;
}

std::size_t Count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

// Half extents (in px) of the k-th polygon's points.
void PolygonExtent(const std::string& svg, std::size_t k, double* half_w, double* half_h) {
  std::size_t p = 0;
  for (std::size_t i = 0; i <= k; ++i) p = svg.find("<polygon", p + 1);
  REQUIRE(p != std::string::npos);
  p = svg.find("points=\"", p) + 8;
  const std::size_t end = svg.find('"', p);
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  const char* c = svg.c_str() + p;
  while (c < svg.c_str() + end) {
    char* e = nullptr;
    const double x = std::strtod(c, &e);
    const double y = std::strtod(e + 1, &e);
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
    c = e + 1;
  }
  *half_w = 0.5 * (x1 - x0);
  *half_h = 0.5 * (y1 - y0);
}

}  // namespace

TEST_CASE("SVG plot: both views, legend, escaped labels, ellipses of the projected blocks") {
  Plot plot;
  PlotPath gt;
  PlotPath est;
  for (int i = 0; i < 36; ++i) {
    const double a = 2.0 * M_PI * i / 36.0;
    gt.positions.emplace_back(7.0 * std::cos(a), 7.0 * std::sin(a), 0.0);
    est.positions.emplace_back(7.1 * std::cos(a), 6.9 * std::sin(a), 0.1 * std::sin(3 * a));
  }
  gt.label = "ground truth";
  est.label = "estimate <aligned> & scaled";
  est.dashed = true;
  plot.paths = {gt, est};
  PlotPoints lm;
  lm.label = "landmarks";
  lm.positions = {Vec3d(0, 0, 0), Vec3d(1, 1, 1), Vec3d(-1, 2, 0.5)};
  const Mat3d c = Vec3d(1.0, 0.25, 0.04).asDiagonal();  // sigma 1, 0.5, 0.2 m
  lm.covariances = {c, c, Mat3d::Constant(std::nan(""))};  // the third is skipped
  plot.points = {lm};
  plot.captions = {"ATE 0.1 m"};
  PlotOptions o;
  o.title = "test plot";
  std::string error;
  const std::string path = Tmp("plot.svg");
  REQUIRE(WriteSvgPlot(path.c_str(), plot, o, &error).ok());
  const std::string svg = ReadAll(path);
  CHECK(svg.rfind("<?xml", 0) == 0);
  CHECK(svg.find("</svg>") != std::string::npos);
  CHECK(Count(svg, "<polyline") == 4);  // 2 paths x 2 views
  CHECK(Count(svg, "<polygon") == 4);   // 2 valid covariances x 2 views
  CHECK(svg.find("top view (x, y)") != std::string::npos);
  CHECK(svg.find("side view (x, z)") != std::string::npos);
  CHECK(svg.find(">x [m]<") != std::string::npos);
  CHECK(svg.find(">y [m]<") != std::string::npos);
  CHECK(svg.find(">z [m]<") != std::string::npos);
  CHECK(svg.find("estimate &lt;aligned&gt; &amp; scaled") != std::string::npos);
  CHECK(svg.find("2-sigma ellipse") != std::string::npos);
  CHECK(svg.find("ATE 0.1 m") != std::string::npos);
  // The 2-sigma ellipse: half axes 2 sigma. Top view (x-y): 2 x 1 m; side view (x, z): 2 x 0.4 m,
  // both at the same scale (px per m), so the ratios are 2 and 5 and the x extents are equal.
  double w0, h0, w1, h1;
  PolygonExtent(svg, 0, &w0, &h0);
  PolygonExtent(svg, 2, &w1, &h1);
  CHECK(w0 / h0 == doctest::Approx(2.0).epsilon(0.01));
  CHECK(w1 / h1 == doctest::Approx(5.0).epsilon(0.01));
  CHECK(w0 == doctest::Approx(w1).epsilon(0.01));
  // Other axes: y-z as the side view.
  o.side_axes[0] = 1;
  o.side_axes[1] = 2;
  REQUIRE(WriteSvgPlot(path.c_str(), plot, o, &error).ok());
  CHECK(ReadAll(path).find("side view (y, z)") != std::string::npos);
}

TEST_CASE("SVG plot: bad options and unwritable files") {
  Plot plot;
  PlotOptions o;
  std::string error;
  const std::string path = Tmp("bad.svg");
  CHECK(WriteSvgPlot(path.c_str(), plot, o, &error) == Status::InvalidArgument());  // empty
  PlotPath p;
  p.positions = {Vec3d(0, 0, 0), Vec3d(1, 0, 0)};
  plot.paths = {p};
  o.top_axes[1] = 0;
  CHECK(WriteSvgPlot(path.c_str(), plot, o, &error) == Status::InvalidArgument());
  o.top_axes[1] = 3;
  CHECK(WriteSvgPlot(path.c_str(), plot, o, &error) == Status::InvalidArgument());
  o = PlotOptions();
  PlotPoints pts;
  pts.positions = {Vec3d(0, 0, 0)};
  pts.covariances = {Mat3d::Identity(), Mat3d::Identity()};
  plot.points = {pts};
  CHECK(WriteSvgPlot(path.c_str(), plot, o, &error) == Status::InvalidArgument());
  plot.points.clear();
  CHECK(WriteSvgPlot("/nonexistent_dir/x.svg", plot, o, &error) == Status::Unavailable());
  CHECK(error.find("cannot write") != std::string::npos);
  REQUIRE(WriteSvgPlot(path.c_str(), plot, o, &error).ok());  // a single segment is fine
}

TEST_CASE("SVG plot: a flipped axis mirrors the view and is labelled -axis") {
  Plot plot;
  PlotPath p;
  p.positions = {Vec3d(0, 0, 0), Vec3d(0, 1, 0)};  // going +y
  plot.paths = {p};
  PlotOptions o;
  std::string error;
  const std::string path = Tmp("flip.svg");
  auto second_minus_first_y = [&]() {
    const std::string svg = ReadAll(path);
    const std::size_t at = svg.find("points=\"", svg.find("<polyline")) + 8;
    double x0, y0, x1, y1;
    REQUIRE(std::sscanf(svg.c_str() + at, "%lf,%lf %lf,%lf", &x0, &y0, &x1, &y1) == 4);
    return y1 - y0;
  };
  REQUIRE(WriteSvgPlot(path.c_str(), plot, o, &error).ok());
  CHECK(second_minus_first_y() < -10.0);  // +y is up on the page (smaller SVG y)
  o.top_flip[1] = true;
  REQUIRE(WriteSvgPlot(path.c_str(), plot, o, &error).ok());
  CHECK(second_minus_first_y() > 10.0);   // -y up: the path goes down
  const std::string svg = ReadAll(path);
  CHECK(svg.find("top view (x, -y)") != std::string::npos);
  CHECK(svg.find(">-y [m]<") != std::string::npos);
}

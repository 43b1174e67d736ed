#include "mono_eval/svg_plot.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rbslam::mono_eval {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMarginLeft = 58.0;    // tick labels + axis name
constexpr double kMarginRight = 16.0;
constexpr double kPanelTop = 44.0;      // title + panel name
constexpr double kMarginBottom = 44.0;  // tick labels + axis name
constexpr double kLegendRow = 18.0;
constexpr int kEllipseSegments = 48;
constexpr double kMinPanelPx = 100.0;  // smallest panel width or height

const char* const kAxisNames[3] = {"x", "y", "z"};

std::string AxisName(int axis, double sign) {
  return std::string(sign < 0.0 ? "-" : "") + kAxisNames[axis];
}

struct Panel {
  int u = 0, v = 1;                     // world axes
  double su = 1.0, sv = 1.0;            // +1, or -1 for a flipped axis
  double u0 = 0, u1 = 1, v0 = 0, v1 = 1;  // data extent [m]
  double left = 0, top = 0, width = 0, height = 0;  // [px]
  double scale = 1;                     // [px / m]
  double U(const Vec3d& q) const { return su * q[u]; }  // plotted coordinates [m]
  double V(const Vec3d& q) const { return sv * q[v]; }
  double X(double x) const { return left + (x - u0) * scale; }
  double Y(double y) const { return top + (v1 - y) * scale; }
};

std::string Escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

/// 1, 2 or 5 times a power of ten, at least x.
double NiceStep(double x) {
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= x) return m * p;
  }
  return 10.0 * p;
}

void Extent(const Plot& plot, int axis, double sign, double* lo, double* hi) {
  *lo = INFINITY;
  *hi = -INFINITY;
  auto add = [&](const Vec3d& p) {
    if (!p.allFinite()) return;
    *lo = std::min(*lo, sign * p[axis]);
    *hi = std::max(*hi, sign * p[axis]);
  };
  for (const PlotPath& path : plot.paths) for (const Vec3d& p : path.positions) add(p);
  for (const PlotPoints& pts : plot.points) for (const Vec3d& p : pts.positions) add(p);
  if (!(*lo <= *hi)) {
    *lo = -1.0;
    *hi = 1.0;
  }
  const double pad = std::max(0.05 * (*hi - *lo), 0.25);
  *lo -= pad;
  *hi += pad;
}

void DrawAxes(std::FILE* f, const Panel& p, const char* name) {
  std::fprintf(f, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"#ffffff\" "
                  "stroke=\"#000000\" stroke-width=\"1\"/>\n", p.left, p.top, p.width, p.height);
  // Ticks about every 70 px, but at least 3 per axis on a short panel.
  const double step = NiceStep(std::min(70.0 / p.scale, (p.u1 - p.u0) / 4.0));
  const double vstep = NiceStep(std::min(70.0 / p.scale, (p.v1 - p.v0) / 4.0));
  std::fprintf(f, "<g stroke=\"#e4e4e4\" stroke-width=\"0.7\">\n");
  for (double x = std::ceil(p.u0 / step) * step; x <= p.u1; x += step) {
    std::fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\"/>\n", p.X(x), p.top,
                 p.X(x), p.top + p.height);
  }
  for (double y = std::ceil(p.v0 / vstep) * vstep; y <= p.v1; y += vstep) {
    std::fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\"/>\n", p.left, p.Y(y),
                 p.left + p.width, p.Y(y));
  }
  std::fprintf(f, "</g>\n<g font-family=\"sans-serif\" font-size=\"11\" fill=\"#000000\">\n");
  for (double x = std::ceil(p.u0 / step) * step; x <= p.u1; x += step) {
    const double xv = std::fabs(x) < 1e-9 * step ? 0.0 : x;
    std::fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"#000000\"/>\n",
                 p.X(x), p.top + p.height, p.X(x), p.top + p.height + 4);
    std::fprintf(f, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\">%g</text>\n", p.X(x),
                 p.top + p.height + 16, xv);
  }
  for (double y = std::ceil(p.v0 / vstep) * vstep; y <= p.v1; y += vstep) {
    const double yv = std::fabs(y) < 1e-9 * vstep ? 0.0 : y;
    std::fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"#000000\"/>\n",
                 p.left - 4, p.Y(y), p.left, p.Y(y));
    std::fprintf(f, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"end\">%g</text>\n", p.left - 6,
                 p.Y(y) + 4, yv);
  }
  std::fprintf(f, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\">%s [m]</text>\n",
               p.left + 0.5 * p.width, p.top + p.height + 32, AxisName(p.u, p.su).c_str());
  std::fprintf(f, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\" "
                  "transform=\"rotate(-90 %.2f %.2f)\">%s [m]</text>\n",
               p.left - 40, p.top + 0.5 * p.height, p.left - 40, p.top + 0.5 * p.height,
               AxisName(p.v, p.sv).c_str());
  std::fprintf(f, "<text x=\"%.2f\" y=\"%.2f\" font-size=\"12\" font-weight=\"bold\">%s "
                  "(%s, %s)</text>\n</g>\n",
               p.left, p.top - 6, Escape(name).c_str(), AxisName(p.u, p.su).c_str(),
               AxisName(p.v, p.sv).c_str());
}

void DrawContent(std::FILE* f, const Panel& p, int clip_id, const Plot& plot,
                 const PlotOptions& o) {
  std::fprintf(f, "<clipPath id=\"clip%d\"><rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" "
                  "height=\"%.2f\"/></clipPath>\n<g clip-path=\"url(#clip%d)\">\n",
               clip_id, p.left, p.top, p.width, p.height, clip_id);
  for (const PlotPath& path : plot.paths) {
    if (path.positions.empty()) continue;
    std::fprintf(f, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"%.2f\"%s "
                    "stroke-linejoin=\"round\" points=\"",
                 Escape(path.color).c_str(), path.width_px,
                 path.dashed ? " stroke-dasharray=\"6,3\"" : "");
    for (const Vec3d& q : path.positions) {
      if (q.allFinite()) std::fprintf(f, "%.2f,%.2f ", p.X(p.U(q)), p.Y(p.V(q)));
    }
    std::fprintf(f, "\"/>\n");
    const Vec3d& s = path.positions.front();
    if (s.allFinite()) {
      std::fprintf(f, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\" fill=\"none\" stroke=\"%s\"/>\n",
                   p.X(p.U(s)), p.Y(p.V(s)), 2.0 + 2.0 * path.width_px, Escape(path.color).c_str());
    }
  }
  for (const PlotPoints& pts : plot.points) {
    const bool ellipses = o.draw_ellipses && pts.covariances.size() == pts.positions.size();
    for (std::size_t i = 0; ellipses && i < pts.positions.size(); ++i) {
      const Mat3d& c = pts.covariances[i];
      const Vec3d& q = pts.positions[i];
      if (!c.allFinite() || !q.allFinite()) continue;
      Mat2d c2;
      const double cuv = 0.5 * (c(p.u, p.v) + c(p.v, p.u)) * p.su * p.sv;
      c2 << c(p.u, p.u), cuv, cuv, c(p.v, p.v);
      const Eigen::SelfAdjointEigenSolver<Mat2d> eig(c2);
      const Vec2d ev = eig.eigenvalues();
      if (!(ev(0) >= 0.0) || !(ev(1) > 0.0)) continue;
      const Vec2d a0 = o.sigma * std::sqrt(ev(0)) * eig.eigenvectors().col(0);
      const Vec2d a1 = o.sigma * std::sqrt(ev(1)) * eig.eigenvectors().col(1);
      std::fprintf(f, "<polygon fill=\"none\" stroke=\"%s\" stroke-width=\"0.8\" "
                      "stroke-opacity=\"0.7\" points=\"", Escape(pts.color).c_str());
      for (int k = 0; k < kEllipseSegments; ++k) {
        const double phi = 2.0 * kPi * k / kEllipseSegments;
        const Vec2d d = std::cos(phi) * a0 + std::sin(phi) * a1;
        std::fprintf(f, "%.2f,%.2f ", p.X(p.U(q) + d.x()), p.Y(p.V(q) + d.y()));
      }
      std::fprintf(f, "\"/>\n");
    }
    std::fprintf(f, "<g fill=\"%s\">\n", Escape(pts.color).c_str());
    for (const Vec3d& q : pts.positions) {
      if (q.allFinite()) {
        std::fprintf(f, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\"/>\n", p.X(p.U(q)),
                     p.Y(p.V(q)), pts.radius_px);
      }
    }
    std::fprintf(f, "</g>\n");
  }
  std::fprintf(f, "</g>\n");
}

}  // namespace

Status WriteSvgPlot(const char* path, const Plot& plot, const PlotOptions& o, std::string* error) {
  const int axes[4] = {o.top_axes[0], o.top_axes[1], o.side_axes[0], o.side_axes[1]};
  for (const int a : axes) {
    if (a < 0 || a > 2) {
      *error = "plot axes must be 0 (x), 1 (y) or 2 (z)";
      return Status::InvalidArgument();
    }
  }
  if (axes[0] == axes[1] || axes[2] == axes[3] || !(o.max_panel_px >= 50.0) ||
      !std::isfinite(o.max_panel_px) || !(o.sigma > 0.0) || !std::isfinite(o.sigma)) {
    *error = "bad plot options (equal axes in a view, panel size < 50 px or sigma <= 0)";
    return Status::InvalidArgument();
  }
  std::size_t drawable = 0;
  for (const PlotPath& p : plot.paths) drawable += p.positions.size();
  for (const PlotPoints& p : plot.points) {
    drawable += p.positions.size();
    if (!p.covariances.empty() && p.covariances.size() != p.positions.size()) {
      *error = "plot: covariances must be empty or one per point";
      return Status::InvalidArgument();
    }
  }
  if (drawable == 0) {
    *error = "plot: nothing to draw";
    return Status::InvalidArgument();
  }

  Panel panels[2];
  for (int k = 0; k < 2; ++k) {
    const bool* flip = k == 0 ? o.top_flip : o.side_flip;
    panels[k].u = axes[2 * k];
    panels[k].v = axes[2 * k + 1];
    panels[k].su = flip[0] ? -1.0 : 1.0;
    panels[k].sv = flip[1] ? -1.0 : 1.0;
    Extent(plot, panels[k].u, panels[k].su, &panels[k].u0, &panels[k].u1);
    Extent(plot, panels[k].v, panels[k].sv, &panels[k].v0, &panels[k].v1);
  }
  // One scale for both panels: the largest at which neither exceeds max_panel_px.
  double scale = INFINITY;
  for (const Panel& p : panels) {
    scale = std::min(scale, o.max_panel_px / (p.u1 - p.u0));
    scale = std::min(scale, o.max_panel_px / (p.v1 - p.v0));
  }
  const double title_h = o.title.empty() ? 0.0 : 20.0;
  double x = kMarginLeft;
  double panels_h = 0.0;
  for (Panel& p : panels) {
    // A flat view (e.g. the side view of a planar path) gets at least kMinPanelPx, centred.
    const double min_m = kMinPanelPx / scale;
    if (p.u1 - p.u0 < min_m) {
      const double c = 0.5 * (p.u0 + p.u1);
      p.u0 = c - 0.5 * min_m;
      p.u1 = c + 0.5 * min_m;
    }
    if (p.v1 - p.v0 < min_m) {
      const double c = 0.5 * (p.v0 + p.v1);
      p.v0 = c - 0.5 * min_m;
      p.v1 = c + 0.5 * min_m;
    }
    p.scale = scale;
    p.width = (p.u1 - p.u0) * scale;
    p.height = (p.v1 - p.v0) * scale;
    p.left = x;
    p.top = kPanelTop + title_h;
    x += p.width + kMarginLeft + kMarginRight;
    panels_h = std::max(panels_h, p.height);
  }
  std::size_t legend_entries = 0;
  for (const PlotPath& p : plot.paths) legend_entries += p.label.empty() ? 0 : 1;
  for (const PlotPoints& p : plot.points) {
    legend_entries += p.label.empty() ? 0 : 1;
    legend_entries += (!p.label.empty() && o.draw_ellipses && !p.covariances.empty()) ? 1 : 0;
  }
  const double width = std::max(x - kMarginLeft + 10.0, 360.0);
  const double legend_top = kPanelTop + title_h + panels_h + kMarginBottom + 14.0;
  const double height = legend_top + kLegendRow * static_cast<double>(legend_entries) +
                        kLegendRow * static_cast<double>(plot.captions.size()) + 12.0;

  std::FILE* f = std::fopen(path, "w");
  if (f == nullptr) {
    *error = std::string(path) + ": cannot write";
    return Status::Unavailable();
  }
  std::fprintf(f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                  "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
                  "viewBox=\"0 0 %.0f %.0f\">\n<rect width=\"100%%\" height=\"100%%\" "
                  "fill=\"#ffffff\"/>\n", width, height, width, height);
  if (!o.title.empty()) {
    std::fprintf(f, "<text x=\"%.2f\" y=\"20\" font-family=\"sans-serif\" font-size=\"14\" "
                    "font-weight=\"bold\">%s</text>\n", kMarginLeft, Escape(o.title).c_str());
  }
  DrawAxes(f, panels[0], o.top_name);
  DrawAxes(f, panels[1], o.side_name);
  DrawContent(f, panels[0], 0, plot, o);
  DrawContent(f, panels[1], 1, plot, o);

  std::fprintf(f, "<g font-family=\"sans-serif\" font-size=\"12\">\n");
  double y = legend_top;
  for (const PlotPath& p : plot.paths) {
    if (p.label.empty()) continue;
    std::fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"%s\" "
                    "stroke-width=\"%.2f\"%s/>\n<text x=\"%.2f\" y=\"%.2f\">%s</text>\n",
                 kMarginLeft, y - 4, kMarginLeft + 28, y - 4, Escape(p.color).c_str(), p.width_px,
                 p.dashed ? " stroke-dasharray=\"6,3\"" : "", kMarginLeft + 36, y,
                 Escape(p.label).c_str());
    y += kLegendRow;
  }
  for (const PlotPoints& p : plot.points) {
    if (p.label.empty()) continue;
    std::fprintf(f, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\" fill=\"%s\"/>\n"
                    "<text x=\"%.2f\" y=\"%.2f\">%s</text>\n",
                 kMarginLeft + 14, y - 4, std::max(p.radius_px, 2.5), Escape(p.color).c_str(),
                 kMarginLeft + 36, y, Escape(p.label).c_str());
    y += kLegendRow;
    if (o.draw_ellipses && !p.covariances.empty()) {
      std::fprintf(f, "<ellipse cx=\"%.2f\" cy=\"%.2f\" rx=\"12\" ry=\"6\" fill=\"none\" "
                      "stroke=\"%s\" stroke-width=\"0.8\"/>\n<text x=\"%.2f\" y=\"%.2f\">%s: "
                      "%g-sigma ellipse of the covariance in each view's plane</text>\n",
                   kMarginLeft + 14, y - 4, Escape(p.color).c_str(), kMarginLeft + 36, y,
                   Escape(p.label).c_str(), o.sigma);
      y += kLegendRow;
    }
  }
  for (const std::string& c : plot.captions) {
    std::fprintf(f, "<text x=\"%.2f\" y=\"%.2f\" font-family=\"monospace\">%s</text>\n",
                 kMarginLeft, y, Escape(c).c_str());
    y += kLegendRow;
  }
  std::fprintf(f, "</g>\n</svg>\n");
  const bool ok = std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok) {
    *error = std::string(path) + ": write error";
    return Status::Unavailable();
  }
  return Status::Ok();
}

}  // namespace rbslam::mono_eval

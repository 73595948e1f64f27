#include "services/plot/svg.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace seek::plot {
namespace {

std::string fixed(double value, int decimals = 2) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  std::string text = buffer;
  if (text == "-0.00" || text == "-0.0" || text == "-0") text = text.substr(1);
  return text;
}

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string stroke(const Style& s) {
  std::string a = "stroke=\"" + s.colour + "\" stroke-width=\"" + fixed(s.width) + "\"";
  if (s.opacity < 1) a += " stroke-opacity=\"" + fixed(s.opacity) + "\"";
  if (s.dashed) a += " stroke-dasharray=\"5,3\"";
  return a;
}

// Ticks at 1, 2 or 5 times a power of ten, about `target` of them.
std::vector<double> nice_ticks(const Range& r, int target = 5) {
  const double raw = r.span() / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (double v = std::ceil(r.lo / step) * step; v <= r.hi + 1e-9 * step; v += step)
    ticks.push_back(v);
  return ticks;
}

int tick_decimals(const std::vector<double>& ticks) {
  if (ticks.size() < 2) return 0;
  const double step = ticks[1] - ticks[0];
  return std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
}

// White to a deep blue (ColorBrewer Blues), t in [0, 1].
std::string shade(double t) {
  static constexpr std::array<std::array<int, 3>, 5> kStops = {
      {{255, 255, 255}, {198, 219, 239}, {107, 174, 214}, {33, 113, 181}, {8, 48, 107}}};
  t = std::clamp(t, 0.0, 1.0) * (kStops.size() - 1);
  const auto i = std::min(static_cast<std::size_t>(t), kStops.size() - 2);
  const double f = t - static_cast<double>(i);
  char buffer[8];
  std::snprintf(
      buffer, sizeof buffer, "#%02x%02x%02x",
      static_cast<int>(std::lround(kStops[i][0] + f * (kStops[i + 1][0] - kStops[i][0]))),
      static_cast<int>(std::lround(kStops[i][1] + f * (kStops[i + 1][1] - kStops[i][1]))),
      static_cast<int>(std::lround(kStops[i][2] + f * (kStops[i + 1][2] - kStops[i][2]))));
  return buffer;
}

}  // namespace

Range Range::of(const Eigen::VectorXd& values) {
  if (values.size() == 0) return {};
  Range r{values.minCoeff(), values.maxCoeff()};
  if (r.span() <= 0) r = {r.lo - 0.5, r.hi + 0.5};
  return r;
}

Range Range::include(const Range& other) const {
  return {std::min(lo, other.lo), std::max(hi, other.hi)};
}

Range Range::padded(double fraction) const {
  return {lo - fraction * span(), hi + fraction * span()};
}

const std::string& palette(int index) {
  static const std::array<std::string, 6> kColours = {"#0072b2", "#d55e00", "#009e73",
                                                      "#cc79a7", "#e69f00", "#56b4e9"};
  return kColours[static_cast<std::size_t>(index) % kColours.size()];
}

Panel::Panel(double left, double top, double width, double height, Range x, Range y,
             std::string title, std::string x_label, std::string y_label)
    : left_(left),
      top_(top),
      width_(width),
      height_(height),
      x_(x),
      y_(y),
      title_(std::move(title)),
      x_label_(std::move(x_label)),
      y_label_(std::move(y_label)) {}

double Panel::px(double x) const { return left_ + (x - x_.lo) / x_.span() * width_; }
double Panel::py(double y) const { return top_ + height_ - (y - y_.lo) / y_.span() * height_; }

void Panel::add_legend(const std::string& label, const Style& style, bool marker) {
  if (label.empty()) return;
  const double box = 32 + 6.2 * static_cast<double>(label.size());
  const double y = top_ + 14 + 16 * legend_count_++;
  const double x = left_ + width_ - box;
  legend_ += "<rect x=\"" + fixed(x - 4) + "\" y=\"" + fixed(y - 11) + "\" width=\"" + fixed(box) +
             "\" height=\"16\" fill=\"white\" fill-opacity=\"0.85\"/>";
  if (marker) {
    legend_ += "<circle cx=\"" + fixed(x + 9) + "\" cy=\"" + fixed(y - 3) + "\" r=\"3\" fill=\"" +
               style.colour + "\"/>";
  } else {
    legend_ += "<line x1=\"" + fixed(x) + "\" y1=\"" + fixed(y - 3) + "\" x2=\"" + fixed(x + 18) +
               "\" y2=\"" + fixed(y - 3) + "\" " + stroke(style) + "/>";
  }
  legend_ += "<text x=\"" + fixed(x + 24) + "\" y=\"" + fixed(y + 1) + "\" font-size=\"11\">" +
             escape(label) + "</text>";
}

void Panel::line(const Eigen::VectorXd& x, const Eigen::VectorXd& y, const Style& style,
                 const std::string& label) {
  if (x.size() == 0) return;
  body_ += "<polyline fill=\"none\" " + stroke(style) + " stroke-linejoin=\"round\" points=\"";
  // Points within half a pixel of the last one drawn add nothing to the picture.
  double last_x = 0, last_y = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double u = px(x[i]), v = py(y[i]);
    if (i > 0 && i + 1 < x.size() && std::hypot(u - last_x, v - last_y) < 0.5) continue;
    if (i) body_ += ' ';
    body_ += fixed(u, 1) + "," + fixed(v, 1);
    last_x = u;
    last_y = v;
  }
  body_ += "\"/>\n";
  add_legend(label, style, false);
}

void Panel::markers(const Eigen::VectorXd& x, const Eigen::VectorXd& y, const Style& style,
                    double radius, const std::string& label) {
  body_ += "<g fill=\"" + style.colour + "\"" +
           (style.opacity < 1 ? " fill-opacity=\"" + fixed(style.opacity) + "\"" : "") + ">";
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    body_ += "<circle cx=\"" + fixed(px(x[i])) + "\" cy=\"" + fixed(py(y[i])) + "\" r=\"" +
             fixed(radius) + "\"/>";
  }
  body_ += "</g>\n";
  add_legend(label, style, true);
}

void Panel::ellipse(const Eigen::Vector2d& centre, const Eigen::Matrix2d& covariance, double sigmas,
                    const Style& style, const std::string& label) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(covariance);
  const Eigen::Vector2d radii = eigen.eigenvalues().cwiseMax(0).cwiseSqrt() * sigmas;
  constexpr int kPoints = 73;
  Eigen::VectorXd x(kPoints), y(kPoints);
  for (int i = 0; i < kPoints; ++i) {
    const double a = 2 * std::numbers::pi * i / (kPoints - 1);
    const Eigen::Vector2d p =
        centre +
        eigen.eigenvectors() * Eigen::Vector2d(radii[0] * std::cos(a), radii[1] * std::sin(a));
    x[i] = p[0];
    y[i] = p[1];
  }
  line(x, y, style, label);
}

void Panel::arrows(const Eigen::VectorXd& x, const Eigen::VectorXd& y, const Eigen::VectorXd& dx,
                   const Eigen::VectorXd& dy, const Style& style, const std::string& label) {
  body_ += "<g fill=\"none\" " + stroke(style) + ">";
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double x0 = px(x[i]), y0 = py(y[i]), x1 = px(x[i] + dx[i]), y1 = py(y[i] + dy[i]);
    const double length = std::hypot(x1 - x0, y1 - y0);
    if (length < 0.5) continue;
    const double ux = (x1 - x0) / length, uy = (y1 - y0) / length,
                 head = std::min(5.0, 0.4 * length);
    body_ += "<path d=\"M" + fixed(x0) + "," + fixed(y0) + "L" + fixed(x1) + "," + fixed(y1) + "M" +
             fixed(x1 - head * (ux - 0.5 * uy)) + "," + fixed(y1 - head * (uy + 0.5 * ux)) + "L" +
             fixed(x1) + "," + fixed(y1) + "L" + fixed(x1 - head * (ux + 0.5 * uy)) + "," +
             fixed(y1 - head * (uy - 0.5 * ux)) + "\"/>";
  }
  body_ += "</g>\n";
  add_legend(label, style, false);
}

void Panel::heat_map(const std::function<double(double x, double y)>& value, int cells) {
  Eigen::MatrixXd values(cells, cells);
  for (int i = 0; i < cells; ++i) {
    for (int j = 0; j < cells; ++j) {
      values(i, j) =
          value(x_.lo + (i + 0.5) * x_.span() / cells, y_.lo + (j + 0.5) * y_.span() / cells);
    }
  }
  const double top = values.maxCoeff();
  if (!(top > 0)) return;
  // 32 shades; a row's run of one shade is one rectangle; each shade's rectangles are one path.
  constexpr int kShades = 32;
  const auto level = [&](int i, int j) {
    return static_cast<int>(std::lround(values(i, j) / top * kShades));
  };
  const double cell_w = width_ / cells, cell_h = height_ / cells;
  std::vector<std::string> paths(kShades + 1);
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i < cells;) {
      const int shade_level = level(i, j);
      int end = i + 1;
      while (end < cells && level(end, j) == shade_level) ++end;
      paths[static_cast<std::size_t>(shade_level)] +=
          "M" + fixed(left_ + i * cell_w, 1) + "," + fixed(top_ + height_ - (j + 1) * cell_h, 1) +
          "h" + fixed((end - i) * cell_w + 0.1, 1) + "v" + fixed(cell_h + 0.1, 1) + "h" +
          fixed(-(end - i) * cell_w - 0.1, 1) + "z";
      i = end;
    }
  }
  body_ += "<g shape-rendering=\"crispEdges\">";
  for (int k = 1; k <= kShades; ++k) {  // level 0 is the white background
    const auto& d = paths[static_cast<std::size_t>(k)];
    if (!d.empty())
      body_ += "<path fill=\"" + shade(static_cast<double>(k) / kShades) + "\" d=\"" + d + "\"/>";
  }
  body_ += "</g>\n";
}

void Panel::note(const std::string& text) { notes_.push_back(text); }

std::string Panel::render() const {
  std::string out;
  const std::string clip = "clip" + fixed(left_, 0) + "_" + fixed(top_, 0);
  out += "<clipPath id=\"" + clip + "\"><rect x=\"" + fixed(left_) + "\" y=\"" + fixed(top_) +
         "\" width=\"" + fixed(width_) + "\" height=\"" + fixed(height_) + "\"/></clipPath>\n";
  out += "<rect x=\"" + fixed(left_) + "\" y=\"" + fixed(top_) + "\" width=\"" + fixed(width_) +
         "\" height=\"" + fixed(height_) + "\" fill=\"white\" stroke=\"#333\"/>\n";
  // Grid and ticks.
  const std::vector<double> xt = nice_ticks(x_), yt = nice_ticks(y_);
  const int xd = tick_decimals(xt), yd = tick_decimals(yt);
  out += "<g stroke=\"#e6e6e6\">";
  for (double v : xt)
    out += "<line x1=\"" + fixed(px(v)) + "\" y1=\"" + fixed(top_) + "\" x2=\"" + fixed(px(v)) +
           "\" y2=\"" + fixed(top_ + height_) + "\"/>";
  for (double v : yt)
    out += "<line x1=\"" + fixed(left_) + "\" y1=\"" + fixed(py(v)) + "\" x2=\"" +
           fixed(left_ + width_) + "\" y2=\"" + fixed(py(v)) + "\"/>";
  out += "</g>\n<g font-size=\"11\" fill=\"#333\">";
  for (double v : xt) {
    out += "<text x=\"" + fixed(px(v)) + "\" y=\"" + fixed(top_ + height_ + 14) +
           "\" text-anchor=\"middle\">" + fixed(v, xd) + "</text>";
  }
  for (double v : yt) {
    out += "<text x=\"" + fixed(left_ - 5) + "\" y=\"" + fixed(py(v) + 4) +
           "\" text-anchor=\"end\">" + fixed(v, yd) + "</text>";
  }
  out += "</g>\n";
  out += "<g clip-path=\"url(#" + clip + ")\">\n" + body_ + "</g>\n";
  out += "<rect x=\"" + fixed(left_) + "\" y=\"" + fixed(top_) + "\" width=\"" + fixed(width_) +
         "\" height=\"" + fixed(height_) + "\" fill=\"none\" stroke=\"#333\"/>\n";
  out += "<text x=\"" + fixed(left_ + width_ / 2) + "\" y=\"" + fixed(top_ - 8) +
         "\" text-anchor=\"middle\" font-size=\"13\" font-weight=\"bold\">" + escape(title_) +
         "</text>\n";
  out += "<text x=\"" + fixed(left_ + width_ / 2) + "\" y=\"" + fixed(top_ + height_ + 32) +
         "\" text-anchor=\"middle\" font-size=\"12\">" + escape(x_label_) + "</text>\n";
  out += "<text transform=\"translate(" + fixed(left_ - 44) + "," + fixed(top_ + height_ / 2) +
         ") rotate(-90)\" text-anchor=\"middle\" font-size=\"12\">" + escape(y_label_) +
         "</text>\n";
  // Notes stack up from the bottom-left corner, clear of the legend.
  for (std::size_t k = 0; k < notes_.size(); ++k) {
    const double y = top_ + height_ - 8 - 14 * static_cast<double>(notes_.size() - 1 - k);
    out += "<text x=\"" + fixed(left_ + 6) + "\" y=\"" + fixed(y) +
           "\" font-size=\"11\" fill=\"#444\">" + escape(notes_[k]) + "</text>";
  }
  out += legend_ + "\n";
  return out;
}

Figure::Figure(double width, double height, std::string title)
    : width_(width), height_(height), title_(std::move(title)) {}

Panel& Figure::add_panel(double left, double top, double width, double height, Range x, Range y,
                         const std::string& title, const std::string& x_label,
                         const std::string& y_label, bool equal_aspect) {
  if (equal_aspect) {
    // Widen the range that is too short for its side.
    const double units_per_px = std::max(x.span() / width, y.span() / height);
    const double xc = (x.lo + x.hi) / 2, yc = (y.lo + y.hi) / 2;
    x = {xc - units_per_px * width / 2, xc + units_per_px * width / 2};
    y = {yc - units_per_px * height / 2, yc + units_per_px * height / 2};
  }
  panels_.push_back(Panel(left, top, width, height, x, y, title, x_label, y_label));
  return panels_.back();
}

std::string Figure::svg() const {
  std::string out = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + fixed(width_, 0) +
                    "\" height=\"" + fixed(height_, 0) + "\" viewBox=\"0 0 " + fixed(width_, 0) +
                    " " + fixed(height_, 0) +
                    "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n";
  out += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  out += "<text x=\"" + fixed(width_ / 2) + "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" +
         escape(title_) + "</text>\n";
  for (const Panel& panel : panels_) out += panel.render();
  out += "</svg>\n";
  return out;
}

}  // namespace seek::plot

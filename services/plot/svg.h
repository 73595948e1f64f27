#pragma once
// A small SVG plotting layer for seek's figures: panels with nice ticks, lines, markers,
// ellipses, arrows and heat maps. Coordinates are written with fixed precision, so the same
// data gives the same bytes.

#include <Eigen/Core>
#include <deque>
#include <functional>
#include <string>
#include <vector>

namespace seek::plot {

struct Range {
  double lo = 0, hi = 1;
  static Range of(const Eigen::VectorXd& values);  // [min, max]; a point becomes a unit range
  Range include(const Range& other) const;
  Range padded(double fraction) const;
  double span() const { return hi - lo; }
};

struct Style {
  std::string colour = "#1f77b4";
  double width = 1.5;  // px
  double opacity = 1;
  bool dashed = false;
};

// A categorical palette (colour-blind friendly) and a light grey for context.
const std::string& palette(int index);
inline const std::string kGrey = "#9e9e9e";

class Panel {
 public:
  void line(const Eigen::VectorXd& x, const Eigen::VectorXd& y, const Style& style,
            const std::string& label = {});
  void markers(const Eigen::VectorXd& x, const Eigen::VectorXd& y, const Style& style,
               double radius, const std::string& label = {});
  // The ellipse where the Mahalanobis distance of a 2-D Gaussian is `sigmas`.
  void ellipse(const Eigen::Vector2d& centre, const Eigen::Matrix2d& covariance, double sigmas,
               const Style& style, const std::string& label = {});
  // Arrows from (x, y) to (x + dx, y + dy), in data units.
  void arrows(const Eigen::VectorXd& x, const Eigen::VectorXd& y, const Eigen::VectorXd& dx,
              const Eigen::VectorXd& dy, const Style& style, const std::string& label = {});
  // `value` at the centres of cells x cells over the panel's ranges, shaded white to blue
  // from 0 to the maximum.
  void heat_map(const std::function<double(double x, double y)>& value, int cells = 90);
  // A note in the panel's bottom-left corner.
  void note(const std::string& text);

 private:
  friend class Figure;
  Panel(double left, double top, double width, double height, Range x, Range y, std::string title,
        std::string x_label, std::string y_label);
  double px(double x) const;
  double py(double y) const;
  void add_legend(const std::string& label, const Style& style, bool marker);
  std::string render() const;

  double left_, top_, width_, height_;
  Range x_, y_;
  std::string title_, x_label_, y_label_;
  std::string body_;  // clipped to the axes
  std::string legend_;
  int legend_count_ = 0;
  std::vector<std::string> notes_;
};

class Figure {
 public:
  Figure(double width, double height, std::string title);
  // A panel whose axes occupy the given pixel box; equal_aspect widens a range so that one
  // unit is as long on both axes.
  Panel& add_panel(double left, double top, double width, double height, Range x, Range y,
                   const std::string& title, const std::string& x_label, const std::string& y_label,
                   bool equal_aspect = false);
  std::string svg() const;

 private:
  double width_, height_;
  std::string title_;
  std::deque<Panel> panels_;  // references to panels stay valid
};

}  // namespace seek::plot

#pragma once
// Plots through gnuplot (Debian's gnuplot-nox), the plotting tool of choice here: a script and its
// data series go to a temporary folder, gnuplot renders SVG, the SVG text comes back. Nothing is
// fetched at view time: the SVG is self-contained.

#include <string>
#include <utility>
#include <vector>

namespace certnav {

/// \brief One data series: a name for the legend and rows of numbers (x, y, ...).
struct PlotSeries {
  std::string title;
  std::vector<std::pair<double, double>> points;  ///< a point with y = NaN breaks the line there
  std::string style = "lines";  ///< gnuplot's `with` clause, e.g. "lines lw 2", "steps lw 2", "points pt 7 ps 0.4"
  /// Rows of more columns, written instead of `points` when not empty (a box plot's candlesticks:
  /// x, q1, min, max, q3), read by `columns` (gnuplot's `using`, "1:2" for points).
  std::vector<std::vector<double>> rows = {};
  std::string columns = "1:2";
};

struct PlotSpec {
  std::string title;
  std::string x_label;
  std::string y_label;
  bool log_x = false;
  bool log_y = false;
  int width_px = 760;
  int height_px = 340;
  std::string extra;  ///< more gnuplot commands (ranges, keys) placed before `plot`
  std::vector<PlotSeries> series;
};

/// \brief The SVG of the plot. \throws std::runtime_error when gnuplot is missing or fails.
std::string gnuplot_svg(const PlotSpec& spec);

/// \brief The SVG of several plots in one figure (gnuplot's multiplot), `columns` to a row, each
/// panel the size its spec gives, under one title. \throws std::runtime_error as gnuplot_svg.
std::string gnuplot_panels_svg(const std::string& title, const std::vector<PlotSpec>& panels, std::size_t columns);

}  // namespace certnav

// A small deterministic SVG line-plot writer for the reports (Figs. 5–9 style time series,
// Nyquist plots, frequency sweeps).
//
// Why our own instead of MathGL or PLplot (both packaged): reports are committed and reviewed as
// diffs, so the bytes must be deterministic and compact; both libraries draw text as paths or
// embed fonts and timestamps, pull X11/Qt/Cairo stacks into a numerics library, and need global
// state (a stream or a graph object) that is awkward from worker threads. Line plots with linear/
// log axes, legends, circles and reference lines are all the reports need.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace ermcsi {

/// One polyline. x and y must have equal length; non-finite points break the line.
struct PlotSeries {
  std::string label;   ///< legend entry (empty = not in the legend)
  std::vector<double> x, y;
  std::string color;   ///< CSS colour; empty = next colour of the palette
  bool dashed = false;
  bool step = false;    ///< draw as a zero-order-hold staircase (references, sampled signals)
  bool markers = false; ///< draw a dot at every point (scatter-like)
};

/// A circle in data coordinates (e.g. the OSP disk of a Nyquist plot).
struct PlotCircle {
  double cx = 0, cy = 0, r = 1;
  std::string color = "#d62728";
  std::string label;
};

/// A single-panel plot.
struct Plot {
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;  ///< log axes ignore non-positive values
  double width = 720, height = 360;   ///< pixels
  std::optional<double> x_min, x_max, y_min, y_max;  ///< axis limits; default: data range
  bool equal_aspect = false;  ///< same scale on both axes (Nyquist)
  std::vector<PlotSeries> series;
  std::vector<PlotCircle> circles;
  std::vector<double> hlines, vlines;  ///< thin grey reference lines at these data values
};

/// Renders the plot as a standalone SVG document. Same Plot → same bytes. Long series are
/// decimated for size without changing their visible envelope (min/max per pixel column kept).
std::string render_svg(const Plot& plot);

}  // namespace ermcsi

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
  bool dotted = false;  ///< dotted stroke (wins over dashed), e.g. a model output beside r dashed
  double width = 1.4;   ///< stroke width, pixels
};

/// A circle in data coordinates (e.g. the OSP disk of a Nyquist plot).
struct PlotCircle {
  double cx = 0, cy = 0, r = 1;
  std::string color = "#d62728";
  std::string label;
};

/// A shaded interval of x (e.g. a frequency band where a condition fails), full plot height.
struct PlotBand {
  double lo = 0, hi = 1;  ///< data x values, lo < hi
  std::string color = "#d62728";
  std::string label;      ///< legend entry (empty = none)
  double opacity = 0.12;
};

/// A labelled point in data coordinates (e.g. a frequency marker on a Nyquist curve).
struct PlotMarker {
  double x = 0, y = 0;
  std::string text;  ///< drawn beside the dot (empty = dot only)
  std::string color = "#333333";
};

/// Where the legend goes. Outside placements take room from the data area only when there is at
/// least one labelled item, so the data are never covered.
enum class LegendPlacement { kRight, kBelow, kInsideTopRight, kNone };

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
  std::vector<PlotBand> xbands;        ///< shaded x intervals, drawn under the series
  std::vector<PlotMarker> markers;     ///< labelled points, drawn over the series
  LegendPlacement legend = LegendPlacement::kRight;
};

/// Panels laid out in a grid (row-major, `columns` per row), e.g. a full run beside a zoom on its
/// first seconds. Each panel keeps its own width and height, axes and legend; a row is as tall as
/// its tallest panel.
struct Figure {
  std::string title;  ///< above all panels (empty = none)
  std::vector<Plot> panels;
  int columns = 2;  ///< panels per row, >= 1
};

/// Renders the plot as a standalone SVG document. Same Plot → same bytes. Long series are
/// decimated for size without changing their visible envelope (min/max per pixel column kept).
/// Linear axes label ticks with {:g} (exponents written ×10ⁿ); log axes label every decade as
/// 10ⁿ (plain numbers when the whole axis lies within 1e-3 .. 1e4), add grid lines at 2..9 × 10ⁿ when the axis spans at most
/// six decades, and label 2 and 5 × 10ⁿ too when it spans at most two. With x_min/x_max set, the y
/// range is taken from the points inside them (a zoom panel scales to what it shows).
std::string render_svg(const Plot& plot);

/// The panels of `figure` as one standalone SVG document. Same Figure → same bytes.
std::string render_svg(const Figure& figure);

}  // namespace ermcsi

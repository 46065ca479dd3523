#pragma once
// Figures as data: series, axes, labels with units, apart from the Cairo back-end that draws
// them (src/plot/cairo_render.cpp). One style for every figure.
#include <algorithm>
#include <string>
#include <vector>

namespace wirewave {

/// One data series of a figure.
struct Series {
  enum class Kind { Line, Markers, Bars };  ///< Bars: x are bar centres, equally spaced
  std::string label;                        ///< legend text ("" keeps it out of the legend)
  std::vector<double> x, y;
  Kind kind = Kind::Line;
  bool right_axis = false;  ///< drawn against the right y axis
  int color = -1;           ///< palette index; -1: the next one
  bool light = false;       ///< drawn faint (a third of its colour on white), behind what follows
};

/// One axis: label with its unit, and a fixed range or autoscaling to the data.
struct Axis {
  std::string label;
  bool autoscale = true;
  double lo = 0.0, hi = 1.0;
};

/// One row of a range chart: a value against its acceptance band.
struct Band {
  std::string label, unit;
  double lo = 0, hi = 1;  ///< the band, inclusive
  double value = 0;
  bool pass() const { return value >= lo && value <= hi; }
};

/// One row of a tornado chart: a bar from lo to hi on the chart's shared x axis.
struct SpanRow {
  std::string label;
  double lo = 0, hi = 0;
};

/// A whole figure: one x axis shared by a left and an optional right y axis; or, when `bands`
/// is not empty, a range chart (one row per band, each on its own scale around its band).
struct Figure {
  std::string title;
  /// One line under the plot (and in the report's caption): what the figure leaves out and why,
  /// or what its marks are; "" for none.
  std::string caption;
  Axis x, y_left, y_right;
  std::vector<Series> series;
  std::vector<double> marks_x;           ///< dashed vertical lines at these x (e.g. the evaluation window)
  std::vector<std::string> mark_labels;  ///< optional text at the top of each mark, same order
  std::vector<Band> bands;               ///< range chart rows (then series and axes are unused)
  std::vector<SpanRow> spans;            ///< tornado chart rows, top first, on the x axis (marks_x: the base line)
  int width_px = 900;
  int height_px = 500;
  /// Whether any series uses the right axis.
  bool has_right_axis() const;
};

/// "Nice" tick values (1, 2, 5 times a power of ten) covering [lo, hi] with about `target` ticks.
struct Ticks {
  std::vector<double> values;
  double lo = 0, hi = 1;  ///< the axis range: widened to whole ticks (x), the data with a margin (values)
  int decimals = 0;       ///< digits after the point that label them exactly
};
Ticks nice_ticks(double lo, double hi, int target = 6);

/// Where a figure's data lands on its canvas: the plot area and the resolved axis ranges.
struct FrameLayout {
  double left = 0, top = 0, right = 0, bottom = 0;  ///< plot area in pixels
  Ticks x, y_left, y_right;
  /// Pixel column of a data x.
  double px_x(double v) const { return left + (v - x.lo) / (x.hi - x.lo) * (right - left); }
  /// Pixel row of a data y on the left (or right) axis.
  double px_y(double v, bool right_axis = false) const {
    const Ticks& t = right_axis ? y_right : y_left;
    return bottom - (v - t.lo) / (t.hi - t.lo) * (bottom - top);
  }
};
FrameLayout layout_figure(const Figure& f);

/// Where a range chart row lands: its band spans the middle half of the plot width, so a value
/// up to half a band outside still shows; `row_y` is the row's centre line in pixels.
struct BandLayout {
  double left = 0, right = 0, top = 0, row_height = 0;
  double px(const Band& b, double v) const {
    if (!(b.hi > b.lo))  // a band of one value: it sits in the middle, one unit is a quarter width
      return left + std::clamp(0.5 + 0.25 * (v - b.lo), 0.0, 1.0) * (right - left);
    const double u = (v - b.lo) / (b.hi - b.lo);  // 0 at lo, 1 at hi
    return left + (0.25 + 0.5 * std::clamp(u, -0.5, 1.5)) * (right - left);
  }
  double row_y(std::size_t row) const { return top + (static_cast<double>(row) + 0.5) * row_height; }
};
BandLayout layout_bands(const Figure& f);

/// Where a tornado chart's rows land: the shared x axis and the rows' centre lines.
struct SpanLayout {
  double left = 0, right = 0, top = 0, bottom = 0, row_height = 0;
  Ticks x;
  double px(double v) const { return left + (v - x.lo) / (x.hi - x.lo) * (right - left); }
  double row_y(std::size_t row) const { return top + (static_cast<double>(row) + 0.5) * row_height; }
};
SpanLayout layout_spans(const Figure& f);

/// The text right of a range chart row: value, unit and verdict.
std::string band_value_text(const Band& b);

/// The colour-blind-safe palette (Okabe-Ito) as 0xRRGGBB, in order of use.
const std::vector<unsigned>& figure_palette();

/// Where a report shows a figure.
enum class FigureGroup { Verdict, Paper, Engineering, Catenary };

/// A figure with the file name it is written under (without extension).
struct NamedFigure {
  std::string name;
  Figure figure;
  FigureGroup group = FigureGroup::Engineering;
};

/// Draw a figure as PNG or SVG bytes.
std::string figure_png(const Figure& f);
std::string figure_svg(const Figure& f);

/// Draw a figure to a PNG or an SVG file; throws std::runtime_error if it cannot write.
void write_figure_png(const Figure& f, const std::string& path);
void write_figure_svg(const Figure& f, const std::string& path);

}  // namespace wirewave

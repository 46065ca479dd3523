// The figure layer's geometry: nice ticks, resolved ranges, the plot area. No drawing here.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "wirewave/figure.h"

namespace wirewave {

bool Figure::has_right_axis() const {
  return std::any_of(series.begin(), series.end(), [](const Series& s) { return s.right_axis; });
}

const std::vector<unsigned>& figure_palette() {
  // Okabe-Ito: blue, vermillion, bluish green, orange, sky blue, reddish purple, yellow, black
  static const std::vector<unsigned> p = {0x0072B2, 0xD55E00, 0x009E73, 0xE69F00,
                                          0x56B4E9, 0xCC79A7, 0xF0E442, 0x000000};
  return p;
}

Ticks nice_ticks(double lo, double hi, int target) {
  Ticks t;
  if (!(hi > lo)) {  // a flat or empty range: open it around the value
    const double pad = lo == 0 ? 1.0 : std::abs(lo) * 0.1;
    lo -= pad;
    hi += pad;
  }
  // step = 1, 2 or 5 times a power of ten, the smallest giving at most `target` intervals
  const double raw = (hi - lo) / std::max(1, target);
  const double p10 = std::pow(10.0, std::floor(std::log10(raw)));
  double step = p10;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p10 >= raw) {
      step = m * p10;
      break;
    }
  t.lo = std::floor(lo / step + 1e-9) * step;
  t.hi = std::ceil(hi / step - 1e-9) * step;
  for (double v = t.lo; v <= t.hi + step * 1e-6; v += step) t.values.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  t.decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  return t;
}

namespace {
// the share of a value axis's data range left free above and below the data
constexpr double kValueMargin = 0.05;

Ticks axis_ticks(const Figure& f, const Axis& a, bool is_x, bool right) {
  if (!a.autoscale) return nice_ticks(a.lo, a.hi);
  double lo = 1e300, hi = -1e300;
  for (const auto& s : f.series) {
    if (!is_x && s.right_axis != right) continue;
    for (double v : is_x ? s.x : s.y)
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
  }
  if (lo > hi) lo = 0, hi = 1;
  // bars stand on zero; bar centres need half a bar of room at each end
  bool bars = false;
  for (const auto& s : f.series)
    if (s.kind == Series::Kind::Bars && (is_x || s.right_axis == right)) {
      if (is_x && s.x.size() > 1) {
        lo -= 0.5 * (s.x[1] - s.x[0]);
        hi += 0.5 * (s.x[1] - s.x[0]);
      } else if (!is_x) {
        lo = std::min(lo, 0.0);
        bars = true;
      }
    }
  if (is_x) return nice_ticks(lo, hi);
  // a value axis: a margin of kValueMargin of the range at each end, so no curve touches the
  // frame, and no further (ticks inside it, not the range widened to whole ticks); a quantity
  // that is never negative (a share, a count, bars) gets no negative part
  const double span = hi > lo ? hi - lo : (lo == 0 ? 1.0 : std::abs(lo) * 0.1);
  const double pad = kValueMargin * span;
  const double lo_p = (lo >= 0 && lo - pad < 0) || bars ? std::min(lo, std::max(0.0, lo - pad)) : lo - pad;
  const double hi_p = hi + pad;
  Ticks t = nice_ticks(lo_p, hi_p);
  std::vector<double> inside;
  for (double v : t.values)
    if (v >= lo_p - 1e-9 * span && v <= hi_p + 1e-9 * span) inside.push_back(v);
  t.values = inside;
  t.lo = lo_p;
  t.hi = hi_p;
  return t;
}
}  // namespace

FrameLayout layout_figure(const Figure& f) {
  FrameLayout l;
  l.x = axis_ticks(f, f.x, true, false);
  l.y_left = axis_ticks(f, f.y_left, false, false);
  l.y_right = f.has_right_axis() ? axis_ticks(f, f.y_right, false, true) : l.y_left;
  // margins in pixels for the tick labels, axis labels and title, scaled with the font
  const double font = std::max(11.0, f.height_px / 36.0);
  // tick labels as wide as their longest text needs (DejaVu Sans digits: about 0.64 em)
  auto label_room = [&](const Ticks& t) {
    std::size_t chars = 0;
    for (double v : t.values) {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.*f", t.decimals, v);
      chars = std::max(chars, std::strlen(buf));
    }
    return std::max(5.5, 0.64 * static_cast<double>(chars) + 2.4) * font;
  };
  l.left = label_room(l.y_left);
  l.right = f.width_px - (f.has_right_axis() ? label_room(l.y_right) : 1.5 * font);
  l.top = (f.title.empty() ? 1.5 : 3.0) * font;
  l.bottom = f.height_px - (f.caption.empty() ? 3.6 : 4.9) * font;
  return l;
}

std::string band_value_text(const Band& b) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.4g", b.value);
  return std::string(buf) + " " + b.unit + (b.pass() ? "  in range" : "  OUT of range");
}

BandLayout layout_bands(const Figure& f) {
  BandLayout l;
  const double font = std::max(11.0, f.height_px / 36.0);
  // room for the row labels left and the value texts right (DejaVu Sans: about 0.62 em a glyph)
  std::size_t label = 0, value = 0;
  for (const auto& b : f.bands) {
    label = std::max(label, b.label.size());
    value = std::max(value, band_value_text(b).size());
  }
  l.left = std::min(0.4 * f.width_px, (0.62 * static_cast<double>(label) + 1.5) * font);
  l.right = f.width_px - std::min(0.4 * f.width_px, (0.62 * static_cast<double>(value) + 1.5) * font);
  l.top = (f.title.empty() ? 1.0 : 3.0) * font;
  l.row_height = (f.height_px - l.top - 2.6 * font) / static_cast<double>(std::max<std::size_t>(1, f.bands.size()));
  return l;
}

SpanLayout layout_spans(const Figure& f) {
  SpanLayout l;
  const double font = std::max(11.0, f.height_px / 36.0);
  double lo = 1e300, hi = -1e300;
  std::size_t label = 0;
  for (const auto& r : f.spans) {
    lo = std::min({lo, r.lo, r.hi});
    hi = std::max({hi, r.lo, r.hi});
    label = std::max(label, r.label.size());
  }
  for (double m : f.marks_x) {
    lo = std::min(lo, m);
    hi = std::max(hi, m);
  }
  if (lo > hi) lo = 0, hi = 1;
  l.x = nice_ticks(lo, hi);
  l.left = std::min(0.45 * f.width_px, (0.62 * static_cast<double>(label) + 1.5) * font);
  l.right = f.width_px - 1.5 * font;
  l.top = (f.title.empty() ? 1.0 : 3.0) * font;
  l.bottom = f.height_px - 3.6 * font;
  l.row_height = (l.bottom - l.top) / static_cast<double>(std::max<std::size_t>(1, f.spans.size()));
  return l;
}

}  // namespace wirewave

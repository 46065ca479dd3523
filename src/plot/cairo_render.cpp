// The Cairo back-end of the figure layer: one style for every figure (DejaVu Sans, light grid,
// the Okabe-Ito palette), PNG through our libpng writer from Cairo's image surface, SVG through its SVG surface.
#include <cairo-svg.h>
#include <cairo.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "wirewave/figure.h"
#include "wirewave/png.h"

namespace wirewave {

namespace {
void set_rgb(cairo_t* cr, unsigned rgb) {
  cairo_set_source_rgb(cr, ((rgb >> 16) & 255) / 255.0, ((rgb >> 8) & 255) / 255.0, (rgb & 255) / 255.0);
}

std::string tick_label(double v, int decimals) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// text anchored by a fraction of its extent: ax 0 left, 0.5 centre, 1 right (likewise ay)
void text(cairo_t* cr, const std::string& s, double x, double y, double ax, double ay, double angle = 0.0) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, angle);
  cairo_move_to(cr, -e.x_bearing - ax * e.width, -e.y_bearing - ay * e.height);
  cairo_show_text(cr, s.c_str());
  cairo_restore(cr);
}

std::string value_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// vertical grid lines at the x ticks, labelled under the plot area
template <typename Px>
void x_grid(cairo_t* cr, const Ticks& t, Px px_of, double top, double bottom, double font) {
  cairo_set_line_width(cr, 1.0);
  for (double v : t.values) {
    const double px = std::round(px_of(v)) + 0.5;
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, px, top);
    cairo_line_to(cr, px, bottom);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
    text(cr, tick_label(v, t.decimals), px, bottom + 0.4 * font, 0.5, 0.0);
  }
}

// dashed vertical lines at the marks (window ends, Fm +/- 3 sd, a base value)
template <typename Px>
void dashed_marks(cairo_t* cr, const std::vector<double>& marks, Px px_of, double top, double bottom, double right,
                  double font, const std::vector<std::string>& labels = {}) {
  const double dash[] = {font / 2, font / 3};
  cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);
  cairo_set_line_width(cr, 1.0);
  cairo_set_dash(cr, dash, 2, 0);
  for (double m : marks) {
    cairo_move_to(cr, std::round(px_of(m)) + 0.5, top);
    cairo_line_to(cr, std::round(px_of(m)) + 0.5, bottom);
    cairo_stroke(cr);
  }
  cairo_set_dash(cr, nullptr, 0, 0);
  // labels just right of the line, at the top of the plot area; left of it where the plot's
  // right edge would cut the label off
  cairo_set_font_size(cr, font * 0.85);
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  for (std::size_t i = 0; i < marks.size() && i < labels.size(); ++i) {
    cairo_text_extents_t e;
    cairo_text_extents(cr, labels[i].c_str(), &e);
    const double x = std::round(px_of(marks[i]));
    if (x + 0.3 * font + e.x_advance <= right)
      text(cr, labels[i], x + 0.3 * font, top + 0.3 * font, 0.0, 0.0);
    else
      text(cr, labels[i], x - 0.3 * font, top + 0.3 * font, 1.0, 0.0);
  }
  cairo_set_font_size(cr, font);
}

// white background, the font, and the title centred over [left, right]
void begin_figure(const Figure& f, cairo_t* cr, double font, double left, double right) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, font);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  if (!f.title.empty()) {
    cairo_set_font_size(cr, font * 1.15);
    text(cr, f.title, (left + right) / 2, font * 0.8, 0.5, 0.0);
    cairo_set_font_size(cr, font);
  }
  // the caption: one smaller grey line at the bottom
  if (!f.caption.empty()) {
    cairo_set_font_size(cr, font * 0.8);
    cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
    text(cr, f.caption, 0.5 * font, f.height_px - 0.4 * font, 0.0, 1.0);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_set_font_size(cr, font);
  }
}

// a series' colour, faint (a third of it on white) when it is drawn light
void set_series_rgb(cairo_t* cr, unsigned rgb, bool light) {
  if (!light) return set_rgb(cr, rgb);
  auto faint = [&](int shift) { return (2.0 * 255 + ((rgb >> shift) & 255)) / (3.0 * 255); };
  cairo_set_source_rgb(cr, faint(16), faint(8), faint(0));
}

// a range chart: per row the label, the acceptance band as a green box with its bounds, the
// value as a dot (green inside, vermillion outside; an arrow at the edge when far outside)
void draw_range_chart(const Figure& f, cairo_t* cr) {
  const BandLayout l = layout_bands(f);
  const double font = std::max(11.0, f.height_px / 36.0);
  begin_figure(f, cr, font, 0, f.width_px);
  const double box = std::min(l.row_height * 0.45, 2.0 * font);
  for (std::size_t r = 0; r < f.bands.size(); ++r) {
    const Band& b = f.bands[r];
    const double y = l.row_y(r), x0 = l.px(b, b.lo), x1 = l.px(b, b.hi);
    // the row's scale line and the band
    cairo_set_source_rgb(cr, 0.8, 0.8, 0.8);
    cairo_set_line_width(cr, 1.0);
    cairo_move_to(cr, l.left, std::round(y) + 0.5);
    cairo_line_to(cr, l.right, std::round(y) + 0.5);
    cairo_stroke(cr);
    cairo_set_source_rgba(cr, 0.0, 0.62, 0.45, 0.25);
    cairo_rectangle(cr, x0, y - box / 2, x1 - x0, box);
    cairo_fill(cr);
    set_rgb(cr, 0x009E73);
    cairo_rectangle(cr, x0, y - box / 2, x1 - x0, box);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
    cairo_set_font_size(cr, font * 0.85);
    text(cr, value_text(b.lo), x0, y + box / 2 + 0.25 * font, 0.5, 0.0);
    text(cr, value_text(b.hi), x1, y + box / 2 + 0.25 * font, 0.5, 0.0);
    cairo_set_font_size(cr, font);
    // the value
    const double px = l.px(b, b.value);
    set_rgb(cr, b.pass() ? 0x009E73 : 0xD55E00);
    if (px <= l.left + 0.5 || px >= l.right - 0.5) {  // off the row's scale: an arrow at its end
      const double dir = b.value < b.lo ? -1.0 : 1.0;
      cairo_move_to(cr, px + dir * 0.6 * font, y);
      cairo_line_to(cr, px - dir * 0.3 * font, y - 0.5 * font);
      cairo_line_to(cr, px - dir * 0.3 * font, y + 0.5 * font);
      cairo_close_path(cr);
    } else {
      cairo_arc(cr, px, y, font * 0.45, 0, 2 * M_PI);
    }
    cairo_fill(cr);
    // label left, value and verdict right
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text(cr, b.label, l.left - 0.8 * font, y, 1.0, 0.5);
    text(cr, band_value_text(b), l.right + 0.8 * font, y, 0.0, 0.5);
  }
}

// a tornado chart: one bar per row on a shared x axis, the base value as a dashed line
void draw_tornado(const Figure& f, cairo_t* cr) {
  const SpanLayout l = layout_spans(f);
  const double font = std::max(11.0, f.height_px / 36.0);
  begin_figure(f, cr, font, 0, f.width_px);
  x_grid(
      cr, l.x, [&](double v) { return l.px(v); }, l.top, l.bottom, font);
  text(cr, f.x.label, (l.left + l.right) / 2, l.bottom + 3.2 * font, 0.5, 1.0);
  const double bar = std::min(0.6 * l.row_height, 2.2 * font);
  for (std::size_t r = 0; r < f.spans.size(); ++r) {
    const SpanRow& s = f.spans[r];
    const double y = l.row_y(r), x0 = l.px(std::min(s.lo, s.hi)), x1 = l.px(std::max(s.lo, s.hi));
    set_rgb(cr, figure_palette()[0]);
    cairo_rectangle(cr, x0, y - bar / 2, std::max(1.0, x1 - x0), bar);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text(cr, s.label, l.left - 0.6 * font, y, 1.0, 0.5);
  }
  dashed_marks(
      cr, f.marks_x, [&](double v) { return l.px(v); }, l.top, l.bottom, l.right, font);
}

void draw(const Figure& f, cairo_t* cr) {
  if (!f.bands.empty()) return draw_range_chart(f, cr);
  if (!f.spans.empty()) return draw_tornado(f, cr);
  const FrameLayout l = layout_figure(f);
  const double font = std::max(11.0, f.height_px / 36.0);
  const auto& palette = figure_palette();
  begin_figure(f, cr, font, l.left, l.right);
  // grid and tick labels
  x_grid(
      cr, l.x, [&](double v) { return l.px_x(v); }, l.top, l.bottom, font);
  cairo_set_line_width(cr, 1.0);
  for (double v : l.y_left.values) {
    const double py = std::round(l.px_y(v)) + 0.5;
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, l.left, py);
    cairo_line_to(cr, l.right, py);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
    text(cr, tick_label(v, l.y_left.decimals), l.left - 0.4 * font, py, 1.0, 0.5);
  }
  if (f.has_right_axis())
    for (double v : l.y_right.values)
      text(cr, tick_label(v, l.y_right.decimals), l.right + 0.4 * font, l.px_y(v, true), 0.0, 0.5);
  // axis labels
  text(cr, f.x.label, (l.left + l.right) / 2, l.bottom + 3.2 * font, 0.5, 1.0);
  text(cr, f.y_left.label, 0.6 * font, (l.top + l.bottom) / 2, 0.5, 0.0, -M_PI / 2);
  if (f.has_right_axis())
    text(cr, f.y_right.label, f.width_px - 0.6 * font, (l.top + l.bottom) / 2, 0.5, 0.0, M_PI / 2);
  // frame
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  cairo_rectangle(cr, std::round(l.left) + 0.5, std::round(l.top) + 0.5, std::round(l.right - l.left),
                  std::round(l.bottom - l.top));
  cairo_stroke(cr);
  // series and marks, clipped to the plot area
  cairo_save(cr);
  cairo_rectangle(cr, l.left, l.top, l.right - l.left, l.bottom - l.top);
  cairo_clip(cr);
  dashed_marks(
      cr, f.marks_x, [&](double v) { return l.px_x(v); }, l.top, l.bottom, l.right, font, f.mark_labels);
  int next = 0;
  std::vector<unsigned> colors;
  for (const auto& s : f.series) {
    const unsigned c = palette[static_cast<std::size_t>(s.color >= 0 ? s.color : next++) % palette.size()];
    colors.push_back(c);
    set_series_rgb(cr, c, s.light);
    if (s.kind == Series::Kind::Line) {
      cairo_set_line_width(cr, std::max(1.5, font / 8));
      cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
      bool pen = false;
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
          pen = false;
          continue;
        }
        const double px = l.px_x(s.x[i]), py = l.px_y(s.y[i], s.right_axis);
        if (pen)
          cairo_line_to(cr, px, py);
        else
          cairo_move_to(cr, px, py);
        pen = true;
      }
      cairo_stroke(cr);
    } else if (s.kind == Series::Kind::Bars) {
      const double half = s.x.size() > 1 ? 0.45 * (s.x[1] - s.x[0]) : 0.5;
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        const double x0 = l.px_x(s.x[i] - half), x1 = l.px_x(s.x[i] + half);
        const double y0 = l.px_y(0.0, s.right_axis), y1 = l.px_y(s.y[i], s.right_axis);
        cairo_rectangle(cr, x0, std::min(y0, y1), x1 - x0, std::abs(y0 - y1));
      }
      cairo_fill(cr);
    } else {
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        cairo_arc(cr, l.px_x(s.x[i]), l.px_y(s.y[i], s.right_axis), font / 4, 0, 2 * M_PI);
        cairo_fill(cr);
      }
    }
  }
  cairo_restore(cr);
  // legend: top right inside the plot, on white
  double y = l.top + 0.6 * font;
  double widest = 0;
  for (const auto& s : f.series) {
    cairo_text_extents_t e;
    cairo_text_extents(cr, s.label.c_str(), &e);
    widest = std::max(widest, e.x_advance);
  }
  const double lx = l.right - widest - 3.2 * font;
  int shown = 0;
  for (std::size_t i = 0; i < f.series.size(); ++i) shown += f.series[i].label.empty() ? 0 : 1;
  if (shown) {
    cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
    cairo_rectangle(cr, lx - 0.4 * font, l.top + 0.2 * font, widest + 3.4 * font, shown * 1.4 * font + 0.4 * font);
    cairo_fill(cr);
  }
  for (std::size_t i = 0; i < f.series.size(); ++i) {
    if (f.series[i].label.empty()) continue;
    set_series_rgb(cr, colors[i], f.series[i].light);
    if (f.series[i].kind == Series::Kind::Markers) {  // a marker series shows its marker
      cairo_arc(cr, lx + 0.9 * font, y + 0.5 * font, font / 4, 0, 2 * M_PI);
      cairo_fill(cr);
    } else {
      cairo_set_line_width(cr, std::max(1.5, font / 8));
      cairo_move_to(cr, lx, y + 0.5 * font);
      cairo_line_to(cr, lx + 1.8 * font, y + 0.5 * font);
      cairo_stroke(cr);
    }
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text(cr, f.series[i].label, lx + 2.3 * font, y + 0.5 * font, 0.0, 0.5);
    y += 1.4 * font;
  }
}
}  // namespace

namespace {
cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void write_bytes(const std::string& bytes, const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  const bool ok = f && std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  if (f && std::fclose(f) != 0) throw std::runtime_error("cannot write " + path);
  if (!ok) throw std::runtime_error("cannot write " + path);
}
}  // namespace

std::string figure_png(const Figure& f) {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, f.width_px, f.height_px);
  cairo_t* cr = cairo_create(surface);
  draw(f, cr);
  cairo_destroy(cr);
  cairo_surface_flush(surface);
  const std::string bytes = encode_png(cairo_image_surface_get_data(surface), f.width_px, f.height_px,
                                       cairo_image_surface_get_stride(surface));
  cairo_surface_destroy(surface);
  return bytes;
}

std::string figure_svg(const Figure& f) {
  std::string bytes;
  cairo_surface_t* surface = cairo_svg_surface_create_for_stream(append_bytes, &bytes, f.width_px, f.height_px);
  cairo_t* cr = cairo_create(surface);
  draw(f, cr);
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  const cairo_status_t st = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  if (st != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(std::string("cannot draw a figure: ") + cairo_status_to_string(st));
  return bytes;
}

void write_figure_png(const Figure& f, const std::string& path) { write_bytes(figure_png(f), path); }

void write_figure_svg(const Figure& f, const std::string& path) { write_bytes(figure_svg(f), path); }

}  // namespace wirewave

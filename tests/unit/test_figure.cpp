// The figure layer: nice ticks, where a data point lands, colours, and golden images of fixed
// synthetic figures (tolerance from rendering-notes.md; regenerate only with
// WIREWAVE_REGEN_GOLDEN=1 build/wirewave_tests "[golden]").
#include <algorithm>
#include <catch2/catch.hpp>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "../helpers.h"
#include "../image.h"
#include "wirewave/figure.h"
#include "wirewave/plots.h"

using namespace wirewave;
using wwtest::artifacts;
using wwtest::Image;
using wwtest::load_png;
namespace fs = std::filesystem;

namespace {
Figure two_axes_figure() {
  Figure f;
  f.title = "Golden: displacement and force";
  f.x.label = "position [m]";
  f.y_left.label = "displacement [m]";
  f.y_right.label = "contact force [N]";
  f.width_px = 480;
  f.height_px = 300;
  Series a, b;
  a.label = "head displacement";
  b.label = "contact force";
  b.right_axis = true;
  for (int i = 0; i <= 400; ++i) {
    const double x = i * 0.3;
    a.x.push_back(x);
    a.y.push_back(0.05 + 0.02 * std::sin(x / 6.0));
    b.x.push_back(x);
    b.y.push_back(120 + 30 * std::sin(x / 9.0 + 1.0));
  }
  f.series = {a, b};
  return f;
}

Figure histogram_figure() {
  Figure f;
  f.title = "Golden: histogram with marks";
  f.x.label = "force [N]";
  f.y_left.label = "share [%]";
  f.width_px = 480;
  f.height_px = 300;
  Series b;
  b.kind = Series::Kind::Bars;
  for (int j = 0; j < 30; ++j) {
    const double x = 40 + 5 * j;
    b.x.push_back(x + 2.5);
    b.y.push_back(10 * std::exp(-0.5 * std::pow((x - 115) / 25, 2)));
  }
  f.series = {b};
  f.marks_x = {40, 115, 190};
  return f;
}

Figure range_figure() {
  Figure f;
  f.title = "Golden: range chart";
  f.width_px = 480;
  f.height_px = 260;
  f.bands = {{"inside", "N", 110, 120, 116},
             {"below", "N", 26, 31, 24},
             {"far above", "mm", 48, 55, 90},
             {"one value", "%", 0, 0, 0}};
  return f;
}
}  // namespace

TEST_CASE("figure: nice ticks are 1, 2, 5 times a power of ten and cover the data") {
  Ticks t = nice_ticks(0.0, 9.7);
  CHECK(t.values == std::vector<double>{0, 2, 4, 6, 8, 10});
  CHECK(t.decimals == 0);
  t = nice_ticks(-3.0, 117.0);
  CHECK(t.lo <= -3.0);
  CHECK(t.hi >= 117.0);
  CHECK(t.values.size() <= 8);
  t = nice_ticks(0.031, 0.072);
  CHECK(t.values.front() == Approx(0.03));
  CHECK(t.decimals == 2);  // a range of 0.041 in about six steps: steps of 0.01
  for (std::size_t i = 1; i < t.values.size(); ++i) CHECK(t.values[i] - t.values[i - 1] == Approx(0.01));
  t = nice_ticks(5.0, 5.0);  // a flat series still gets a range
  CHECK(t.hi > t.lo);
}

TEST_CASE("figure: a plotted point lands at the pixel its data coordinates map to, in its palette colour") {
  Figure f;
  f.width_px = 400;
  f.height_px = 260;
  f.x.autoscale = f.y_left.autoscale = false;
  f.x.lo = 0;
  f.x.hi = 10;
  f.y_left.lo = -1;
  f.y_left.hi = 1;
  Series dot;
  dot.kind = Series::Kind::Markers;
  dot.x = {6.5};
  dot.y = {0.4};
  dot.color = 1;  // vermillion 0xD55E00: red and blue differ, so a channel swap fails
  f.series = {dot};
  const std::string path = artifacts() + "/point.png";
  write_figure_png(f, path);
  const Image im = load_png(path);
  REQUIRE(im.w == 400);
  const FrameLayout l = layout_figure(f);
  double sx = 0, sy = 0, n = 0, swapped = 0;
  for (int y = 0; y < im.h; ++y)
    for (int x = 0; x < im.w; ++x) {
      const unsigned c = im.rgb[static_cast<std::size_t>(y * im.w + x)];
      if (c == 0xD55E00) {
        sx += x + 0.5;
        sy += y + 0.5;
        n += 1;
      }
      swapped += c == 0x005ED5;
    }
  REQUIRE(n > 4);
  CHECK(swapped == 0);
  CHECK(sx / n == Approx(l.px_x(6.5)).margin(1.0));
  CHECK(sy / n == Approx(l.px_y(0.4)).margin(1.0));
}

TEST_CASE("figure: golden images of a two-axis line plot, a histogram and a range chart", "[golden]") {
  const auto golden = [](const std::string& name, const Figure& f) {
    wwtest::check_golden(name, [&](const std::string& path) { write_figure_png(f, path); });
  };
  golden("two_axes", two_axes_figure());
  golden("histogram", histogram_figure());
  golden("range_chart", range_figure());
}

TEST_CASE("figure: a range chart puts each value at its place in its band, coloured by its verdict") {
  const Figure f = range_figure();
  const std::string path = artifacts() + "/range_probe.png";
  write_figure_png(f, path);
  const Image im = load_png(path);
  const BandLayout l = layout_bands(f);
  for (std::size_t r = 0; r < f.bands.size(); ++r) {
    const Band& b = f.bands[r];
    INFO(b.label);
    const int x = static_cast<int>(l.px(b, b.value)), y = static_cast<int>(l.row_y(r));
    // the dot (or the arrow at the scale's end) is drawn in green when in range, vermillion when not
    const unsigned want = b.pass() ? 0x009E73 : 0xD55E00;
    int hits = 0;
    for (int dy = -3; dy <= 3; ++dy)
      for (int dx = -3; dx <= 3; ++dx) hits += im.at(std::clamp(x + dx, 0, im.w - 1), y + dy) == want;
    CHECK(hits >= 10);
  }
}

TEST_CASE("figure: the same SVG twice differs only in Cairo's surface ids") {
  const std::string a = figure_svg(two_axes_figure()), b = figure_svg(two_axes_figure());
  CHECK(a.find("<svg") != std::string::npos);
  CHECK(a.find("width=\"480pt\" height=\"300pt\"") != std::string::npos);
  // Cairo numbers its surfaces per process: strip the ids, the rest must be identical
  const auto strip = [](std::string s) {
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s.compare(i, 7, "surface") == 0) {
        out += "surface#";
        i += 7;
        while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
        --i;
        continue;
      }
      out += s[i];
    }
    return out;
  };
  CHECK(strip(a) == strip(b));
  CHECK(a.size() > 5000);
}

TEST_CASE("figure: the amplitude spectrum shows a sine's amplitude at its frequency") {
  // 1000 samples at 1 kHz: 7 Hz and 23 Hz fall on bins 7 and 23
  std::vector<double> x(1000);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = 12.0 * std::sin(2 * M_PI * 7.0 * i / 1000.0) + 3.0 * std::cos(2 * M_PI * 23.0 * i / 1000.0);
  const auto a = amplitude_spectrum(x);
  REQUIRE(a.size() == 501);
  CHECK(a[7] == Approx(12.0).epsilon(1e-9));
  CHECK(a[23] == Approx(3.0).epsilon(1e-9));
  CHECK(a[10] < 1e-9);
}

// Images in the tests: PNG read back, golden comparison with the tolerance of
// rendering-notes.md, artifacts on failure.
#include "image.h"

#include "wirewave/png.h"

#include <cairo.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace fs = std::filesystem;

namespace wwtest {

Image load_png(const std::string& path) {
  Image im;
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    cairo_surface_flush(s);
    im.w = cairo_image_surface_get_width(s);
    im.h = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char* data = cairo_image_surface_get_data(s);
    for (int y = 0; y < im.h; ++y)
      for (int x = 0; x < im.w; ++x) {
        unsigned v;
        std::memcpy(&v, data + y * stride + 4 * x, 4);  // native-endian ARGB32 / RGB24
        im.rgb.push_back(v & 0xFFFFFF);
      }
  }
  cairo_surface_destroy(s);
  return im;
}

std::string artifacts() {
  const std::string d = std::string(WIREWAVE_TEST_TMP) + "/../test-artifacts";
  fs::create_directories(d);
  return d;
}

// the tolerance of rendering-notes.md: channel tolerance 8, at most 0.02 % of pixels beyond, PSNR >= 50 dB
void check_golden(const std::string& name, const std::function<void(const std::string&)>& draw) {
  const std::string golden = std::string(WIREWAVE_SOURCE_DIR) + "/tests/golden/" + name + ".png";
  const std::string actual = artifacts() + "/" + name + ".actual.png";
  draw(actual);
  if (std::getenv("WIREWAVE_REGEN_GOLDEN")) {
    fs::copy_file(actual, golden, fs::copy_options::overwrite_existing);
    WARN("regenerated " << golden);
    return;
  }
  const Image a = load_png(actual), g = load_png(golden);
  REQUIRE(g.w == a.w);
  REQUIRE(g.h == a.h);
  long beyond = 0;
  double se = 0;
  Image diff = a;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) {
    int worst = 0;
    for (int sh : {0, 8, 16}) {
      const int d = std::abs(static_cast<int>((a.rgb[i] >> sh) & 255) - static_cast<int>((g.rgb[i] >> sh) & 255));
      worst = std::max(worst, d);
      se += d * d;
    }
    beyond += worst > 8;
    diff.rgb[i] = worst > 8 ? 0xFF0000 : 0xFFFFFF;
  }
  const double mse = se / (3.0 * static_cast<double>(a.rgb.size()));
  const double psnr = mse > 0 ? 10 * std::log10(255.0 * 255.0 / mse) : 1e9;
  const double share = static_cast<double>(beyond) / static_cast<double>(a.rgb.size());
  INFO(name << ": " << beyond << " pixels beyond tolerance (" << 100 * share << " %), PSNR " << psnr
            << " dB; actual image in " << actual);
  if (share > 2e-4 || psnr < 50) {
    // a diff image beside the actual one (0xRRGGBB words are BGRA bytes on little-endian machines)
    wirewave::write_png(artifacts() + "/" + name + ".diff.png", reinterpret_cast<const std::uint8_t*>(diff.rgb.data()),
                        a.w, a.h, 4 * a.w);
  }
  CHECK(share <= 2e-4);
  CHECK(psnr >= 50);
}

}  // namespace wwtest

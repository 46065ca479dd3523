#pragma once
// Images in the tests: read a PNG back, compare with a golden image.
#include <functional>
#include <string>
#include <vector>

namespace wwtest {

/// An RGB image read back from a PNG (w = h = 0 if it cannot be read).
struct Image {
  int w = 0, h = 0;
  std::vector<unsigned> rgb;  ///< 0xRRGGBB per pixel, rows top-down
  unsigned at(int x, int y) const { return rgb[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + x]; }
};
Image load_png(const std::string& path);

/// build/test-artifacts: where failing image tests leave their actual and diff images.
std::string artifacts();

/// Compare the PNG `draw(path)` writes with tests/golden/<name>.png: per-channel tolerance 8,
/// at most 0.02 % of pixels beyond it and PSNR >= 50 dB (rendering-notes.md); on failure the
/// actual and a diff image stay in artifacts(). WIREWAVE_REGEN_GOLDEN=1 rewrites the golden.
void check_golden(const std::string& name, const std::function<void(const std::string& path)>& draw);

}  // namespace wwtest

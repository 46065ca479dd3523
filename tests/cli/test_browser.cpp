// A real browser opens the report: headless Chromium takes a full-page screenshot (the window is
// taller than the page, so the whole page is in it) and dumps the DOM. Locally the test is
// skipped with a message when Chromium is absent; under CI (CI set) it must run.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "../helpers.h"
#include "../image.h"

namespace fs = std::filesystem;

namespace {
std::string find_chromium() {
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"})
    if (std::system((std::string("command -v ") + name + " >/dev/null 2>&1").c_str()) == 0) return name;
  return "";
}

// the flags of rendering-notes.md: no sandbox (root in CI), no GPU, nothing from the network
std::string chromium_command(const std::string& exe, const std::string& home, const std::string& what) {
  return "HOME='" + home + "' " + exe +
         " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking "
         "--disable-component-update --disable-sync --hide-scrollbars --user-data-dir='" +
         home + "/profile' " + what + " 2>/dev/null";
}
}  // namespace

TEST_CASE("browser: Chromium shows the whole report, not blank, with the metrics table in its DOM", "[slow]") {
  const std::string exe = find_chromium();
  if (exe.empty()) {
    if (std::getenv("CI")) FAIL("Chromium is missing but CI must run this test (.ci/run installs Debian's chromium)");
    WARN("skipped: Chromium not found (apt-get install chromium to run this test)");
    return;
  }
  const std::string dir = wwtest::temp_dir("browser");
  // a shortened shipped scene: the EN 50318 case over its first four spans
  auto r =
      wwtest::run_cli("report '" + wwtest::scene_path("en50318_2002_250.toml") +
                      "' --set run.end_m=300 --set analysis.window_start_m=120 --set analysis.window_end_m=240 -o '" +
                      dir + "/report' --quiet");
  REQUIRE(r.code == 0);
  const std::string url = "file://" + fs::absolute(dir + "/report/index.html").string();
  const int W = 1280, H = 16000;
  const std::string shot = dir + "/shot.png", dom = dir + "/dom.html";
  REQUIRE(std::system(chromium_command(exe, dir,
                                       "--window-size=" + std::to_string(W) + "," + std::to_string(H) +
                                           " --screenshot='" + shot + "' '" + url + "'")
                          .c_str()) == 0);
  REQUIRE(std::system(chromium_command(exe, dir, "--dump-dom '" + url + "' >'" + dom + "'").c_str()) == 0);

  // the screenshot: the expected size, the page drawn in it, and ending before the window does
  const wwtest::Image im = wwtest::load_png(shot);
  REQUIRE(im.w == W);
  REQUIRE(im.h == H);
  long ink = 0;
  int last_ink_row = 0;
  std::set<unsigned> colours;
  long palette_blue = 0;
  for (int y = 0; y < im.h; ++y)
    for (int x = 0; x < im.w; ++x) {
      const unsigned c = im.at(x, y);
      if (c != 0xFFFFFF) {
        ++ink;
        last_ink_row = y;
      }
      if (colours.size() < 5000) colours.insert(c);
      palette_blue += c == 0x0072B2;  // the first series' colour in the figures
    }
  INFO("ink " << ink << " px, " << colours.size() << " colours, last drawn row " << last_ink_row);
  CHECK(ink > 0.03 * W * 2000);   // text, tables and figures, not a blank page
  CHECK(colours.size() > 200);    // anti-aliased text and coloured figures
  CHECK(palette_blue > 1000);     // the figures' PNGs were loaded
  CHECK(last_ink_row > 4000);     // a long page: every section was laid out
  CHECK(last_ink_row < H - 200);  // and all of it fits the shot: the screenshot is the full page

  // the DOM: the metrics table with the run's mean force
  const std::string html = wwtest::read_file(dom);
  REQUIRE(html.find("id=\"metrics-table\"") != std::string::npos);
  const std::string json = wwtest::read_file(dir + "/report/metrics.json");
  const auto at = json.find("\"mean_force_N\": ");
  REQUIRE(at != std::string::npos);
  char fm[32];
  std::snprintf(fm, sizeof fm, "%.4g", std::stod(json.substr(at + 16)));
  CHECK(html.find(std::string("<td class=\"n\">") + fm + "</td>") != std::string::npos);
}

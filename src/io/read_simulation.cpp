// A simulate folder read back for `report --from`: run.toml says which scene made it, the CSV
// files give the Recording to the precision they were written with.
#include <toml++/toml.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "csv.h"
#include "wirewave/error.h"
#include "wirewave/output.h"

namespace wirewave {

namespace {
[[noreturn]] void fail(const std::string& file, int line, const std::string& key, const std::string& what) {
  throw scene_error({file, line, 0}, key, what);
}

// a CSV file of numbers: its header and its columns (an empty cell reads as NaN)
struct Table {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<double>> columns;

  const std::vector<double>& column(const std::string& name) const {
    for (std::size_t c = 0; c < header.size(); ++c)
      if (header[c] == name) return columns[c];
    fail(path, 1, name, "column missing (the folder must come from `wirewave simulate` of this version)");
  }
};

Table read_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(path, 0, "--from", "file missing (expected the output folder of `wirewave simulate`)");
  Table t;
  t.path = path;
  std::string line;
  if (!std::getline(in, line)) fail(path, 1, "header", "empty file (expected a header row)");
  t.header = csv_split(line);
  t.columns.resize(t.header.size());
  for (int n = 2; std::getline(in, line); ++n) {
    const auto cells = csv_split(line);
    if (cells.size() != t.header.size())
      fail(path, n, "row", std::to_string(cells.size()) + " cells (the header has " + std::to_string(t.header.size()) + ")");
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (cells[c].empty()) {
        t.columns[c].push_back(std::nan(""));
        continue;
      }
      char* end = nullptr;
      const double v = std::strtod(cells[c].c_str(), &end);
      if (end == cells[c].c_str() || *end != '\0') fail(path, n, t.header[c], "'" + cells[c] + "' is not a number");
      t.columns[c].push_back(v);
    }
  }
  return t;
}
}  // namespace

SimulationFiles read_simulation_files(const std::string& dir, const Model& m) {
  // run.toml: the scene it was made from must be this one, value for value
  const std::string run_path = dir + "/run.toml";
  toml::table run;
  try {
    run = toml::parse_file(run_path);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw scene_error({run_path, static_cast<int>(b.line), static_cast<int>(b.column)}, 
                       "run.toml",
                       std::string(e.description()) + " (expected the run.toml `wirewave simulate` writes)");
  }
  const toml::table* made_from = run["scene"].as_table();
  if (!made_from) fail(run_path, 0, "scene", "table missing (expected every resolved scene value)");
  std::vector<SceneProblem> mismatch;
  std::map<std::string, std::string> theirs;
  for (const auto& [key, value] : *made_from) theirs[std::string(key.str())] = value.value_or(std::string());
  for (const auto& [key, value] : m.scene.value_text) {
    const auto it = theirs.find(key);
    const int line = it == theirs.end() ? 0 : static_cast<int>((*made_from)[key].node()->source().begin.line);
    if (it == theirs.end())
      mismatch.push_back({{run_path, 0, 0}, key, "not in the folder's scene (run `wirewave simulate` again)"});
    else if (it->second != value)
      mismatch.push_back({{run_path, line, line ? 1 : 0},
                          key,
                          "the folder was simulated with " + it->second + ", the scene has " + value +
                              " (run `wirewave simulate` again, or drop --from)"});
  }
  for (const auto& [key, value] : theirs)
    if (!m.scene.value_text.count(key))
      mismatch.push_back({{run_path, 0, 0}, key, "set in the folder's scene but not in this one (drop --from)"});
  if (!mismatch.empty()) throw SceneError(mismatch);

  SimulationFiles out;
  Recording& rec = out.rec;
  rec.steps = run["run"]["steps"].value_or(0L);
  rec.wall_time_s = run["run"]["wall_time_s"].value_or(0.0);
  rec.min_dropper_force_N = run["run"]["min_dropper_force_N"].value_or(0.0);

  // series.csv: time and each pantograph's trace
  const Table series = read_table(dir + "/series.csv");
  rec.time_s = series.column("time_s");
  for (std::size_t i = 0; i < m.pantographs.size(); ++i) {
    const std::string p = "p" + std::to_string(i) + "_";
    PantographTrace tr;
    tr.position_m = series.column(p + "position_m");
    tr.contact_force_N = series.column(p + "contact_force_N");
    tr.head_displacement_m = series.column(p + "head_displacement_m");
    tr.wire_uplift_m = series.column(p + "wire_uplift_m");
    rec.pantographs.push_back(std::move(tr));
    out.filtered.push_back(series.column(p + "contact_force_filtered_N"));
  }
  // supports.csv: one column per steady arm, its position in the name
  const Table supports = read_table(dir + "/supports.csv");
  for (std::size_t c = 1; c < supports.header.size(); ++c) {
    const std::string& h = supports.header[c];
    const std::string prefix = "support_at_";
    if (h.rfind(prefix, 0) != 0) fail(supports.path, 1, h, "not a support column (support_at_<x>_m_uplift_m)");
    rec.support_x_m.push_back(std::strtod(h.c_str() + prefix.size(), nullptr));
    rec.support_uplift_m.push_back(supports.columns[c]);
  }
  if (supports.columns[0].size() != rec.time_s.size())
    fail(supports.path, 0, "time_s", "a different number of samples from series.csv");
  // frames.bin, when the folder has it, holds every snapshot; else wire_shapes.csv the report's
  const std::string frames_path = dir + "/frames.bin";
  if (std::ifstream bin{frames_path, std::ios::binary}) {
    std::string header;
    std::getline(bin, header);
    std::size_t n = 0, count = 0, nd = 0;
    int version = 0, mw = 0, sw = 0;
    if (std::sscanf(header.c_str(), "wirewave-frames %d %zu %zu %zu %d %d", &version, &n, &count, &nd, &mw, &sw) != 6 ||
        version != 1)
      fail(frames_path, 1, "header", "not a wirewave frames file (written by `wirewave simulate --frames`)");
    rec.field_x_m.resize(n);
    bin.read(reinterpret_cast<char*>(rec.field_x_m.data()), static_cast<std::streamsize>(n * sizeof(double)));
    std::vector<float> buf;
    auto floats = [&](std::vector<double>& v, std::size_t k) {
      buf.resize(k);
      bin.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(k * sizeof(float)));
      v.assign(buf.begin(), buf.end());
    };
    for (std::size_t j = 0; j < count; ++j) {
      WireSnapshot w;
      bin.read(reinterpret_cast<char*>(&w.time_s), sizeof w.time_s);
      floats(w.contact_m, n);
      if (mw) floats(w.messenger_m, n);
      if (sw) floats(w.stitch_m, n);
      floats(w.dropper_force_N, nd);
      rec.fields.push_back(std::move(w));
    }
    if (!bin) fail(frames_path, 0, "frames.bin", "cut short (" + std::to_string(count) + " snapshots announced)");
    return out;
  }
  // wire_shapes.csv: snapshots one after the other, each over the same stations
  const Table shapes = read_table(dir + "/wire_shapes.csv");
  const auto& t = shapes.column("time_s");
  const auto& x = shapes.column("position_m");
  const auto& cw = shapes.column("contact_uplift_m");
  const auto& mw = shapes.column("messenger_uplift_m");
  for (std::size_t r = 0; r < t.size(); ++r) {
    if (rec.fields.empty() || t[r] != rec.fields.back().time_s) {
      rec.fields.push_back({});
      rec.fields.back().time_s = t[r];
    }
    WireSnapshot& w = rec.fields.back();
    if (rec.fields.size() == 1) rec.field_x_m.push_back(x[r]);
    w.contact_m.push_back(cw[r]);
    if (std::isfinite(mw[r])) w.messenger_m.push_back(mw[r]);
  }
  return out;
}

}  // namespace wirewave

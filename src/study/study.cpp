// Study files, --vary options, the check of every parameter before a run, the fixed case list
// and its shards, and the study.toml that sweep-merge reads back.
#include "wirewave/study.h"

#include <toml++/toml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "wirewave/output.h"
#include "wirewave/scene.h"

namespace wirewave {

namespace {
[[noreturn]] void fail(const SourceLoc& loc, const std::string& key, const std::string& what) {
  throw scene_error(loc, key, what);
}

SourceLoc loc_of(const std::string& file, const toml::source_region& r) {
  return {file, static_cast<int>(r.begin.line), static_cast<int>(r.begin.column)};
}

// a TOML value as short text that reads back to it (floats keep a point, so they stay floats)
std::string toml_text(const toml::node& n) {
  if (const auto* a = n.as_array()) {
    std::string o = "[";
    for (std::size_t i = 0; i < a->size(); ++i) o += (i ? ", " : "") + toml_text(*a->get(i));
    return o + "]";
  }
  if (auto f = n.value_exact<double>()) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.15g", *f);
    std::string t = buf;
    if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
    return t;
  }
  if (auto i = n.value_exact<int64_t>()) return std::to_string(*i);
  if (auto b = n.value_exact<bool>()) return *b ? "true" : "false";
  if (auto s = n.value_exact<std::string>()) return json_string(*s);
  std::ostringstream o;
  n.visit([&](auto&& v) { o << v; });
  return o.str();
}

// START:STOP:COUNT as COUNT evenly spaced values; whole numbers are written without a point,
// so they suit integer keys too
std::vector<std::string> range_values(const std::string& spec, const SourceLoc& loc, const std::string& key) {
  double a = 0, b = 0;
  int n = 0;
  char tail = 0;
  if (std::sscanf(spec.c_str(), "%lf:%lf:%d%c", &a, &b, &n, &tail) != 3 || n < 1 || (n == 1 && a != b))
    fail(loc, key, "'" + spec + "' is not a range (write START:STOP:COUNT, e.g. 90:150:4, COUNT >= 2)");
  std::vector<std::string> out;
  for (int i = 0; i < n; ++i) {
    const double v = n == 1 ? a : a + (b - a) * i / (n - 1);
    char buf[40];
    if (std::abs(v - std::round(v)) < 1e-9 * std::max(1.0, std::abs(v)) && std::abs(v) < 1e15)
      std::snprintf(buf, sizeof buf, "%.0f", std::round(v));
    else
      std::snprintf(buf, sizeof buf, "%.10g", v);
    out.push_back(buf);
  }
  return out;
}

std::string directory_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

std::vector<Override> overrides_of(const std::vector<std::string>& sets) {
  std::vector<Override> out;
  for (const auto& s : sets) out.push_back(parse_override(s));
  return out;
}
}  // namespace

bool is_study_file(const std::string& path) {
  try {
    const toml::table t = toml::parse_file(path);
    return t.contains("vary") || t.contains("scene");
  } catch (const toml::parse_error&) {
    return false;  // the scene loader reports the syntax error
  }
}

Study load_study(const std::string& path) {
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    fail(loc_of(path, e.source()), "(syntax)", std::string(e.description()) + " (the study must be valid TOML)");
  }
  Study st;
  st.source_path = path;
  std::vector<SceneProblem> problems;
  auto problem = [&](const toml::node* n, const std::string& key, const std::string& what) {
    problems.push_back({n ? loc_of(path, n->source()) : SourceLoc{path, 0, 0}, key, what});
  };
  const std::set<std::string> known = {"schema_version", "name", "description", "scene", "design", "set", "vary"};
  for (auto&& [k, node] : t)
    if (!known.count(std::string(k.str())))
      problem(&node, std::string(k.str()),
              "unknown study key (allowed: schema_version, name, description, scene, design, set, [[vary]])");
  if (auto v = t["schema_version"].value<int64_t>(); v && *v != 1)
    problem(t.get("schema_version"), "schema_version", "must be 1");
  st.name = t["name"].value_or(std::string());
  st.description = t["description"].value_or(std::string());
  if (auto scene = t["scene"].value<std::string>()) {
    st.scene_path = scene->empty() || (*scene)[0] == '/' ? *scene : directory_of(path) + "/" + *scene;
  } else {
    problem(t.get("scene"), "scene", "missing or not a string (the base scene file, relative to the study)");
  }
  if (st.name.empty()) {
    const std::string stem = path.substr(path.find_last_of('/') + 1);
    st.name = stem.substr(0, stem.find('.'));
  }
  st.design = t["design"].value_or(std::string("grid"));
  if (st.design != "grid" && st.design != "one_at_a_time")
    problem(t.get("design"), "design", "\"" + st.design + "\" is not allowed (one of grid, one_at_a_time)");
  if (const toml::node* sets = t.get("set")) {
    const toml::array* a = sets->as_array();
    if (!a) problem(sets, "set", "must be an array of \"KEY=VALUE\" strings, as --set takes");
    if (a)
      for (const auto& el : *a) {
        if (auto s = el.value<std::string>())
          st.sets.push_back(*s);
        else
          problem(&el, "set", "every element must be a \"KEY=VALUE\" string");
      }
  }
  const toml::array* vary = t["vary"].as_array();
  if (t.contains("vary") && (!vary || !vary->is_array_of_tables()))
    problem(t.get("vary"), "vary", "must be tables, written [[vary]] (one per parameter)");
  if (vary && vary->is_array_of_tables())
    for (std::size_t i = 0; i < vary->size(); ++i) {
      const toml::table& v = *(*vary)[i].as_table();
      const std::string where = "vary[" + std::to_string(i) + "]";
      StudyParameter p;
      p.loc = loc_of(path, v.source());
      for (auto&& [k, node] : v)
        if (k != "key" && k != "values" && k != "range")
          problem(&node, where + "." + std::string(k.str()), "unknown key (allowed: key, values, range)");
      if (auto key = v["key"].value<std::string>()) {
        p.key = *key;
        p.loc = loc_of(path, v.get("key")->source());
      } else {
        problem(&v, where + ".key", "missing or not a string (a scene key, e.g. run.speed_kmh)");
        continue;
      }
      const toml::node* values = v.get("values");
      const toml::node* range = v.get("range");
      if ((values != nullptr) == (range != nullptr)) {
        problem(&v, where, "give exactly one of values = [...] or range = \"START:STOP:COUNT\"");
        continue;
      }
      if (values) {
        const toml::array* a = values->as_array();
        if (!a || a->empty()) {
          problem(values, where + ".values", "must be a non-empty array of values of the key's type");
          continue;
        }
        for (const auto& el : *a) p.values.push_back(toml_text(el));
      } else {
        auto text = range->value<std::string>();
        if (!text) {
          problem(range, where + ".range", "must be a string \"START:STOP:COUNT\"");
          continue;
        }
        try {
          p.values = range_values(*text, loc_of(path, range->source()), where + ".range");
        } catch (const SceneError& e) {
          problems.insert(problems.end(), e.problems().begin(), e.problems().end());
          continue;
        }
      }
      st.parameters.push_back(std::move(p));
    }
  if (!problems.empty()) throw SceneError(problems);
  return st;
}

Study study_of_scene(const std::string& scene_path, const std::vector<std::string>& sets) {
  Study st;
  st.source_path = st.scene_path = scene_path;
  st.sets = sets;
  const std::string stem = scene_path.substr(scene_path.find_last_of('/') + 1);
  st.name = stem.substr(0, stem.find('.')) + " study";
  return st;
}

void add_vary(Study& st, const std::string& arg) {
  const SourceLoc here{"--vary", 0, 0};
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0)
    fail(here, arg, "expected KEY=START:STOP:COUNT or KEY=[v1, v2, ...], e.g. run.speed_kmh=200:300:5");
  StudyParameter p;
  p.key = arg.substr(0, eq);
  p.loc = here;
  const std::string rhs = arg.substr(eq + 1);
  if (!rhs.empty() && rhs[0] == '[') {
    toml::table t;
    try {
      t = toml::parse("v = " + rhs, std::string_view("--vary"));
    } catch (const toml::parse_error& e) {
      fail(here, p.key, "cannot read '" + rhs + "' as a TOML array (" + std::string(e.description()) + ")");
    }
    for (const auto& el : *t["v"].as_array()) p.values.push_back(toml_text(el));
    if (p.values.empty()) fail(here, p.key, "an empty list of values (give at least one)");
  } else {
    p.values = range_values(rhs, here, p.key);
  }
  st.parameters.push_back(std::move(p));
}

void check_study(Study& st) {
  // the base scene itself, with the study's overrides
  const SceneDesc base = load_scene(st.scene_path, overrides_of(st.sets));
  st.pantographs = static_cast<int>(base.pantographs.size());
  std::vector<SceneProblem> problems;
  std::set<std::string> seen;
  for (auto& p : st.parameters) {
    if (!seen.insert(p.key).second) {
      problems.push_back({p.loc, p.key, "varied twice (give each key once, with all its values)"});
      continue;
    }
    const auto it = base.value_text.find(p.key);
    p.base_value = it == base.value_text.end() ? "" : it->second;
    // each value alone on the base: its own problems (unknown key, type, range) stop the study
    std::set<std::string> reported;
    for (const auto& v : p.values) {
      auto sets = st.sets;
      sets.push_back(p.key + "=" + v);
      try {
        (void)load_scene(st.scene_path, overrides_of(sets));
      } catch (const SceneError& e) {
        for (const auto& q : e.problems())
          if (!q.consistency && reported.insert(q.message).second)
            problems.push_back({p.loc, p.key, "value " + v + ": " + q.message});
      }
    }
  }
  if (!problems.empty()) throw SceneError(problems);
}

std::vector<StudyCase> expand_cases(const Study& st) {
  std::vector<StudyCase> out;
  const std::size_t np = st.parameters.size();
  auto make = [&](const std::vector<int>& level) {
    StudyCase c;
    c.index = static_cast<int>(out.size());
    c.level = level;
    c.sets = st.sets;
    for (std::size_t p = 0; p < np; ++p)
      if (level[p] >= 0) c.sets.push_back(st.parameters[p].key + "=" + st.parameters[p].values[level[p]]);
    out.push_back(std::move(c));
  };
  if (st.design == "one_at_a_time") {
    make(std::vector<int>(np, -1));
    for (std::size_t p = 0; p < np; ++p)
      for (std::size_t j = 0; j < st.parameters[p].values.size(); ++j) {
        std::vector<int> level(np, -1);
        level[p] = static_cast<int>(j);
        make(level);
      }
    return out;
  }
  // grid: mixed radix, the last parameter fastest
  std::size_t total = 1;
  for (const auto& p : st.parameters) total *= p.values.size();
  for (std::size_t c = 0; c < total; ++c) {
    std::vector<int> level(np);
    std::size_t rest = c;
    for (std::size_t p = np; p-- > 0;) {
      level[p] = static_cast<int>(rest % st.parameters[p].values.size());
      rest /= st.parameters[p].values.size();
    }
    make(level);
  }
  return out;
}

std::vector<StudyCase> shard_cases(const std::vector<StudyCase>& cases, int shard, int count) {
  std::vector<StudyCase> out;
  for (const auto& c : cases)
    if (c.index % count == shard - 1) out.push_back(c);
  return out;
}

std::string study_toml(const Study& st, int case_count, int shard, int shard_count) {
  std::ostringstream o;
  o << "# The study these results belong to; `wirewave sweep-merge` reads it back.\nschema_version = 1\nname = "
    << json_string(st.name) << "\ndescription = " << json_string(st.description)
    << "\nsource = " << json_string(st.source_path) << "\nscene = " << json_string(st.scene_path)
    << "\ndesign = " << json_string(st.design) << "\npantographs = " << st.pantographs << "\nset = [";
  for (std::size_t i = 0; i < st.sets.size(); ++i) o << (i ? ", " : "") << json_string(st.sets[i]);
  o << "]\ncases = " << case_count << "\n\n[shard]\nindex = " << shard << "\ncount = " << shard_count << "\n";
  for (const auto& p : st.parameters) {
    o << "\n[[vary]]\nkey = " << json_string(p.key) << "\nbase = " << json_string(p.base_value) << "\nvalues = [";
    for (std::size_t i = 0; i < p.values.size(); ++i) o << (i ? ", " : "") << json_string(p.values[i]);
    o << "]\n";
  }
  return o.str();
}

Study read_study_toml(const std::string& path, int* case_count, int* shard, int* shard_count) {
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    fail(loc_of(path, e.source()), "study.toml",
         std::string(e.description()) + " (expected the study.toml `wirewave sweep` writes)");
  }
  Study st;
  st.name = t["name"].value_or(std::string());
  st.description = t["description"].value_or(std::string());
  st.source_path = t["source"].value_or(std::string());
  st.scene_path = t["scene"].value_or(std::string());
  st.design = t["design"].value_or(std::string("grid"));
  st.pantographs = t["pantographs"].value_or(1);
  if (const auto* a = t["set"].as_array())
    for (const auto& el : *a) st.sets.push_back(el.value_or(std::string()));
  *case_count = t["cases"].value_or(-1);
  *shard = t["shard"]["index"].value_or(1);
  *shard_count = t["shard"]["count"].value_or(1);
  if (*case_count < 0 || st.scene_path.empty())
    fail({path, 0, 0}, "cases", "missing (expected the study.toml `wirewave sweep` writes)");
  if (const auto* vary = t["vary"].as_array())
    for (const auto& el : *vary) {
      const toml::table& v = *el.as_table();
      StudyParameter p;
      p.key = v["key"].value_or(std::string());
      p.base_value = v["base"].value_or(std::string());
      p.loc = loc_of(path, v.source());
      if (const auto* a = v["values"].as_array())
        for (const auto& x : *a) p.values.push_back(x.value_or(std::string()));
      st.parameters.push_back(std::move(p));
    }
  return st;
}

}  // namespace wirewave

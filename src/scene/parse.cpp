// Scene loading: TOML text -> overrides -> typed values through the spec table -> cross-checks.
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "spec.h"
#include "validate.h"
#include "wirewave/scene.h"

namespace wirewave {

std::string SourceLoc::str() const {
  std::ostringstream o;
  o << file;
  if (line > 0) o << ':' << line << ':' << column;
  return o.str();
}

std::string SceneProblem::str() const { return loc.str() + ": error: " + key + ": " + message; }

namespace {
std::string join_problems(const std::vector<SceneProblem>& p) {
  std::string s;
  for (const auto& x : p) s += (s.empty() ? "" : "\n") + x.str();
  return s;
}
}  // namespace

SceneError scene_error(const SourceLoc& loc, const std::string& key, const std::string& message) {
  SceneProblem p;
  p.loc = loc;
  p.key = key;
  p.message = message;
  return SceneError({p});
}

SceneError::SceneError(std::vector<SceneProblem> problems)
    : std::runtime_error(join_problems(problems)), problems_(std::move(problems)) {}

namespace {

using spec::KeySpec;
using spec::Value;
using spec::ValueType;

const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date or time";
  }
}

// one key given in the file or by --set
struct Given {
  std::string key;  // as written, with the pantograph index
  const KeySpec* spec;
  int index;
};

// all the state of one load
class Loader {
 public:
  Loader(std::string file) : file_(std::move(file)) {}

  SceneDesc run(const std::string& text, const std::vector<Override>& overrides);

 private:
  std::string file_;
  std::set<std::string> overridden_;  // keys set by --set
  std::vector<SceneProblem> problems_;
  std::vector<Given> given_;
  std::set<std::string> seen_;  // every leaf key met, valid or not (so it is not also "missing")
  SceneDesc desc_;
  toml::table root_;

  SourceLoc loc_of(const std::string& key, const toml::source_region& src) const {
    if (overridden_.count(key)) return {"--set", 0, 0};
    return {file_, static_cast<int>(src.begin.line), static_cast<int>(src.begin.column)};
  }
  void problem(SourceLoc loc, const std::string& key, const std::string& msg) {
    problems_.push_back({std::move(loc), key, msg});
  }

  void apply_override(const Override& o);
  void walk(const toml::table& t, const std::string& prefix);
  void leaf(const std::string& key, const toml::node& node);
  void provenance(const toml::table& t, const std::string& prefix);
  bool convert(const KeySpec& k, const std::string& key, const toml::node& node, SourceLoc loc, Value& out);
  bool gate_applies(const KeySpec& k, int index) const;
  SourceLoc nearest_table(const std::string& key) const;
  void fill_missing();
};

// --set KEY=VALUE: navigate (creating tables) and replace the value
void Loader::apply_override(const Override& o) {
  SourceLoc here{"--set", 0, 0};
  if (!o.error.empty()) {
    problem(here, o.key, o.error);
    return;
  }
  toml::table parsed;
  try {
    parsed = toml::parse(std::string_view("v = " + o.value), std::string_view("--set"));
  } catch (const toml::parse_error& e) {
    problem(here, o.key, "cannot read '" + o.value + "' as a TOML value (" + std::string(e.description()) + ")");
    return;
  }
  // split "a.b[1].c" into segments
  std::vector<std::pair<std::string, int>> segs;
  std::stringstream ss(o.key);
  std::string seg;
  while (std::getline(ss, seg, '.')) {
    int idx = -1;
    auto br = seg.find('[');
    if (br != std::string::npos) {
      auto close = seg.find(']', br);
      try {
        idx = std::stoi(seg.substr(br + 1, close - br - 1));
      } catch (...) {
        idx = -2;
      }
      seg = seg.substr(0, br);
    }
    if (seg.empty() || idx == -2) {
      problem(here, o.key, "not a key path (write e.g. run.speed_kmh or pantograph[1].offset_m)");
      return;
    }
    segs.emplace_back(seg, idx);
  }
  if (segs.empty()) {
    problem(here, o.key, "empty key (write KEY=VALUE)");
    return;
  }
  toml::table* t = &root_;
  for (std::size_t i = 0; i + 1 < segs.size(); ++i) {
    const auto& [name, idx] = segs[i];
    toml::node* n = t->get(name);
    if (idx >= 0) {
      toml::array* a = n ? n->as_array() : nullptr;
      if (!a || !a->is_array_of_tables() || static_cast<std::size_t>(idx) >= a->size()) {
        std::size_t have = a ? a->size() : 0;
        problem(here, o.key,
                "the scene has no " + name + "[" + std::to_string(idx) + "] (it has " + std::to_string(have) +
                    ", numbered from 0)");
        return;
      }
      t = (*a)[static_cast<std::size_t>(idx)].as_table();
    } else {
      if (!n) n = &t->insert_or_assign(name, toml::table{}).first->second;
      if (!n->is_table()) {
        problem(here, o.key, name + " is not a table");
        return;
      }
      t = n->as_table();
    }
  }
  const std::string& last = segs.back().first;
  parsed["v"].node()->visit([&](auto&& value) { t->insert_or_assign(last, value); });
  overridden_.insert(o.key);
}

void Loader::walk(const toml::table& t, const std::string& prefix) {
  for (auto&& [k, node] : t) {
    std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (prefix.empty() && key == "provenance") {
      if (const auto* pt = node.as_table())
        provenance(*pt, "");
      else
        problem(loc_of(key, node.source()), key, "must be a table of KEY = \"[P|S|A] source\"");
      continue;
    }
    if (prefix.empty() && key == "pantograph") {
      const auto* a = node.as_array();
      if (!a || !a->is_array_of_tables()) {
        problem(loc_of(key, node.source()), key,
                "must be an array of tables, written [[pantograph]] (one per pantograph)");
        continue;
      }
      desc_.pantographs.resize(a->size());
      for (std::size_t i = 0; i < a->size(); ++i) walk(*(*a)[i].as_table(), "pantograph[" + std::to_string(i) + "]");
      continue;
    }
    if (const auto* sub = node.as_table()) {
      // a known section has at least one spec key below it
      std::string norm = spec::normalize(key) + ".";
      bool known = false;
      for (const auto& s : spec::keys()) known = known || s.key.compare(0, norm.size(), norm) == 0;
      if (known) {
        walk(*sub, key);
      } else {
        const std::string section = spec::closest_section(spec::normalize(key));
        problem(loc_of(key, node.source()), key,
                "unknown table" + (section.empty() ? std::string() : " (did you mean " + section + "?)"));
      }
      continue;
    }
    leaf(key, node);
  }
}

void Loader::leaf(const std::string& key, const toml::node& node) {
  int index = -1;
  std::string norm = spec::normalize(key, &index);
  const KeySpec* k = spec::find(norm);
  SourceLoc loc = loc_of(key, node.source());
  seen_.insert(key);
  if (!k) {
    std::string hint = spec::closest_key(norm);
    if (!hint.empty() && index >= 0) hint = "pantograph[" + std::to_string(index) + "]" + hint.substr(12);
    problem(loc, key,
            "unknown key" +
                (hint.empty() ? std::string(" (see docs/scene-reference.md)") : " (did you mean " + hint + "?)"));
    return;
  }
  Value v;
  if (!convert(*k, key, node, loc, v)) return;
  k->set(desc_, index, v);
  desc_.locations[key] = loc;
  desc_.value_text[key] = spec::value_text(*k, v);
  given_.push_back({key, k, index});
}

// type and range check of one value
bool Loader::convert(const KeySpec& k, const std::string& key, const toml::node& node, SourceLoc loc, Value& out) {
  const std::string allowed = " (" + spec::describe_allowed(k) + ")";
  auto number = [&](const toml::node& n, double& x) {
    if (auto i = n.as_integer()) {
      x = static_cast<double>(i->get());
      return true;
    }
    if (auto f = n.as_floating_point()) {
      x = f->get();
      return std::isfinite(x);
    }
    return false;
  };
  auto in_range = [&](double x) {
    bool lo = k.min_exclusive ? x > k.min : x >= k.min;
    bool hi = k.max_exclusive ? x < k.max : x <= k.max;
    return lo && hi;
  };
  std::ostringstream shown;
  switch (k.type) {
    case ValueType::String: {
      auto s = node.as_string();
      if (!s) {
        problem(loc, key, std::string("expected a string, got ") + type_name(node) + allowed);
        return false;
      }
      out.text = s->get();
      if (!k.choices.empty() && std::find(k.choices.begin(), k.choices.end(), out.text) == k.choices.end()) {
        problem(loc, key, "\"" + out.text + "\" is not allowed" + allowed);
        return false;
      }
      return true;
    }
    case ValueType::Int: {
      auto i = node.as_integer();
      if (!i) {
        problem(loc, key, std::string("expected an integer, got ") + type_name(node) + allowed);
        return false;
      }
      out.number = static_cast<double>(i->get());
      if (!in_range(out.number)) {
        shown << i->get();
        problem(loc, key, shown.str() + " is out of range" + allowed);
        return false;
      }
      return true;
    }
    case ValueType::Float: {
      if (!number(node, out.number)) {
        problem(loc, key, std::string("expected a number, got ") + type_name(node) + allowed);
        return false;
      }
      if (!in_range(out.number)) {
        shown << out.number;
        problem(loc, key, shown.str() + " is out of range" + allowed);
        return false;
      }
      return true;
    }
    case ValueType::FloatArray: {
      auto a = node.as_array();
      if (!a) {
        problem(loc, key, std::string("expected an array of numbers, got ") + type_name(node) + allowed);
        return false;
      }
      for (const auto& el : *a) {
        double x = 0;
        if (!number(el, x)) {
          problem(loc, key, std::string("every element must be a number, got ") + type_name(el) + allowed);
          return false;
        }
        if (!in_range(x)) {
          shown << x;
          problem(loc, key, "element " + shown.str() + " is out of range" + allowed);
          return false;
        }
        out.array.push_back(x);
      }
      if (out.array.size() < k.array_min_size || out.array.size() > k.array_max_size) {
        problem(loc, key, "has " + std::to_string(out.array.size()) + " elements" + allowed);
        return false;
      }
      return true;
    }
  }
  return false;
}

// [provenance]: "dotted.key" = "[P|S|A] source"
void Loader::provenance(const toml::table& t, const std::string& prefix) {
  for (auto&& [k, node] : t) {
    std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = node.as_table()) {
      provenance(*sub, key);
      continue;
    }
    std::string full = "provenance." + key;
    SourceLoc loc = loc_of(full, node.source());
    std::string norm = key;
    if (norm.compare(0, 11, "pantograph.") == 0) norm = "pantograph[]." + norm.substr(11);
    norm = spec::normalize(norm);
    if (!spec::find(norm)) {
      std::string hint = spec::closest_key(norm);
      problem(loc, full, "names no scene key" + (hint.empty() ? std::string() : " (did you mean " + hint + "?)"));
      continue;
    }
    auto s = node.as_string();
    std::string text = s ? s->get() : std::string();
    if (!s || text.size() < 3 ||
        (text.rfind("[P]", 0) != 0 && text.rfind("[S]", 0) != 0 && text.rfind("[A]", 0) != 0)) {
      problem(loc, full, "must be a string starting with a provenance mark ([P], [S] or [A])");
      continue;
    }
    desc_.provenance[key] = text;
  }
}

bool Loader::gate_applies(const KeySpec& k, int index) const {
  if (k.gate_key.empty()) return true;
  std::string value;
  if (k.gate_key == "catenary.kind") value = desc_.catenary.kind;
  if (k.gate_key == "pantograph[].kind" && index >= 0 && static_cast<std::size_t>(index) < desc_.pantographs.size())
    value = desc_.pantographs[static_cast<std::size_t>(index)].kind;
  return std::find(k.gate_values.begin(), k.gate_values.end(), value) != k.gate_values.end();
}

// location of the innermost table that exists on the way to a key
SourceLoc Loader::nearest_table(const std::string& key) const {
  SourceLoc best{file_, 0, 0};
  const toml::table* t = &root_;
  std::stringstream ss(key);
  std::string seg;
  while (t && std::getline(ss, seg, '.')) {
    auto br = seg.find('[');
    const toml::node* n = t->get(seg.substr(0, br));
    if (!n) break;
    if (br != std::string::npos) {
      auto* a = n->as_array();
      std::size_t idx = std::stoul(seg.substr(br + 1));
      if (!a || idx >= a->size()) break;
      n = a->get(idx);
    }
    t = n->as_table();
    if (t) best = {file_, static_cast<int>(n->source().begin.line), static_cast<int>(n->source().begin.column)};
  }
  return best;
}

// defaults for absent keys, "missing" for required ones, "not used" for gated-off ones
void Loader::fill_missing() {
  for (const auto& g : given_) {
    if (!gate_applies(*g.spec, g.index)) {
      std::string values;
      for (const auto& v : g.spec->gate_values) values += (values.empty() ? "" : ", ") + v;
      std::string gate = g.spec->gate_key;
      if (g.index >= 0) gate = "pantograph[" + std::to_string(g.index) + "]" + gate.substr(12);
      problem(desc_.locations[g.key], g.key,
              "not used when " + gate + " is not " + values + " (remove it, or change " + gate + ")");
    }
  }
  for (const auto& k : spec::keys()) {
    bool per_pan = k.key.compare(0, 12, "pantograph[]") == 0;
    int n = per_pan ? static_cast<int>(desc_.pantographs.size()) : 1;
    for (int i = 0; i < n; ++i) {
      std::string key = per_pan ? "pantograph[" + std::to_string(i) + "]" + k.key.substr(12) : k.key;
      if (seen_.count(key) || !gate_applies(k, per_pan ? i : -1)) continue;
      bool required = k.gate_key.empty() ? (!k.default_value && k.default_note.empty()) : k.required_when_gated;
      if (required) {
        problem(nearest_table(key), key, "missing (required; " + spec::describe_allowed(k) + ")");
      } else if (k.default_value) {
        k.set(desc_, per_pan ? i : -1, *k.default_value);
        desc_.defaulted_keys.push_back(key);
        desc_.value_text[key] = spec::value_text(k, *k.default_value);
      } else {
        desc_.defaulted_keys.push_back(key);  // derived in cross_check
      }
    }
  }
}

SceneDesc Loader::run(const std::string& text, const std::vector<Override>& overrides) {
  desc_.source_path = file_;
  try {
    root_ = toml::parse(std::string_view(text), std::string_view(file_));
  } catch (const toml::parse_error& e) {
    problem({file_, static_cast<int>(e.source().begin.line), static_cast<int>(e.source().begin.column)}, "(syntax)",
            std::string(e.description()) + " (the file must be valid TOML)");
    throw SceneError(problems_);
  }
  for (const auto& o : overrides) apply_override(o);
  walk(root_, "");
  if (desc_.pantographs.empty())
    problem({file_, 0, 0}, "pantograph", "missing: a scene needs at least one [[pantograph]] table");
  fill_missing();
  // derived values need consistent types; cross-check only a scene that typed cleanly
  if (problems_.empty()) {
    if (!desc_.locations.count("name")) {
      std::string stem = file_.substr(file_.find_last_of('/') + 1);
      desc_.name = stem.substr(0, stem.rfind('.'));
    }
    for (std::size_t i = 0; i < desc_.pantographs.size(); ++i)
      if (!desc_.locations.count("pantograph[" + std::to_string(i) + "].name"))
        desc_.pantographs[i].name = i == 0 ? "leading" : "p" + std::to_string(i);
    const std::size_t typed = problems_.size();
    cross_check(desc_, problems_);
    for (std::size_t i = typed; i < problems_.size(); ++i) problems_[i].consistency = true;
    // the derived defaults, as text
    auto num = [](double x) {
      std::ostringstream o;
      o << x;
      return o.str();
    };
    desc_.value_text["name"] = "\"" + desc_.name + "\"";
    desc_.value_text["run.start_m"] = num(desc_.run.start_m);
    desc_.value_text["run.end_m"] = num(desc_.run.end_m);
    desc_.value_text["analysis.window_start_m"] = num(desc_.analysis.window_start_m);
    desc_.value_text["analysis.window_end_m"] = num(desc_.analysis.window_end_m);
    for (std::size_t i = 0; i < desc_.pantographs.size(); ++i)
      desc_.value_text["pantograph[" + std::to_string(i) + "].name"] = "\"" + desc_.pantographs[i].name + "\"";
  }
  if (!problems_.empty()) {
    // command-line problems first, then in file order
    std::stable_sort(problems_.begin(), problems_.end(), [](const SceneProblem& a, const SceneProblem& b) {
      const bool sa = a.loc.file == "--set", sb = b.loc.file == "--set";
      if (sa != sb) return sa;
      return std::make_pair(a.loc.line, a.loc.column) < std::make_pair(b.loc.line, b.loc.column);
    });
    throw SceneError(problems_);
  }
  return desc_;
}

}  // namespace

Override parse_override(const std::string& text) {
  auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) return {text, "", "expected KEY=VALUE, e.g. run.speed_kmh=300"};
  auto trim = [](std::string s) {
    auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  };
  return {trim(text.substr(0, eq)), trim(text.substr(eq + 1)), ""};
}

SceneDesc load_scene_text(const std::string& text, const std::string& path, const std::vector<Override>& overrides) {
  return Loader(path).run(text, overrides);
}

SceneDesc load_scene(const std::string& path, const std::vector<Override>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError({{{path, 0, 0}, "(file)", "cannot open the scene file (give a readable TOML file)"}});
  std::stringstream buf;
  buf << in.rdbuf();
  return load_scene_text(buf.str(), path, overrides);
}

}  // namespace wirewave

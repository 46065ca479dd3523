// The spec table of every scene key (scene-format.md, schema 1) and helpers over it.
#include "spec.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

namespace wirewave::spec {
namespace {

constexpr double kInf = 1e300;

// builders that keep the table below one line per key
Value num(double x) {
  Value v;
  v.number = x;
  return v;
}
Value str(std::string s) {
  Value v;
  v.text = std::move(s);
  return v;
}
Value arr(std::vector<double> a) {
  Value v;
  v.array = std::move(a);
  return v;
}

using Setter = std::function<void(SceneDesc&, int, const Value&)>;
using Getter = std::function<Value(const SceneDesc&, int)>;
// where a key's value lives: stored by the loader, read back by finish_scene and the tests
struct Access {
  Setter set;
  Getter get;
};

KeySpec make(std::string key, ValueType type, std::string unit, std::string doc, Access access) {
  KeySpec k;
  k.key = std::move(key);
  k.type = type;
  k.unit = std::move(unit);
  k.doc = std::move(doc);
  k.set = std::move(access.set);
  k.get = std::move(access.get);
  return k;
}

KeySpec& range(KeySpec& k, double lo, double hi, bool lo_excl = false, bool hi_excl = false) {
  k.min = lo;
  k.max = hi;
  k.min_exclusive = lo_excl;
  k.max_exclusive = hi_excl;
  return k;
}

KeySpec& gate(KeySpec& k, std::string key, std::vector<std::string> values, bool required) {
  k.gate_key = std::move(key);
  k.gate_values = std::move(values);
  k.required_when_gated = required;
  return k;
}

// a key under construction: one chained expression per table row
struct Key {
  KeySpec k;
  explicit Key(KeySpec spec) : k(std::move(spec)) {}
  Key& range(double lo, double hi, bool lo_excl = false, bool hi_excl = false) {
    wirewave::spec::range(k, lo, hi, lo_excl, hi_excl);
    return *this;
  }
  Key& def(Value v) {
    k.default_value = std::move(v);
    return *this;
  }
  Key& note(std::string n) {
    k.default_note = std::move(n);
    return *this;
  }
  Key& choose(std::vector<std::string> c) {
    k.choices = std::move(c);
    return *this;
  }
  Key& min_size(std::size_t n) {
    k.array_min_size = n;
    return *this;
  }
  Key& max_size(std::size_t n) {
    k.array_max_size = n;
    return *this;
  }
  Key& max_bytes(std::size_t n) {
    k.max_bytes = n;
    return *this;
  }
  Key& gated(std::string key, std::vector<std::string> values, bool required) {
    gate(k, std::move(key), std::move(values), required);
    return *this;
  }
  operator KeySpec() const { return k; }
};

// access to the common field kinds, from a field reference `field(scene, index)` (read through a
// const_cast: the getter only reads)
template <typename F>
Access set_double(F field) {
  return {[field](SceneDesc& s, int i, const Value& v) { field(s, i) = v.number; },
          [field](const SceneDesc& s, int i) { return num(field(const_cast<SceneDesc&>(s), i)); }};
}
template <typename F>
Access set_int(F field) {
  return {[field](SceneDesc& s, int i, const Value& v) { field(s, i) = static_cast<int>(v.number); },
          [field](const SceneDesc& s, int i) { return num(field(const_cast<SceneDesc&>(s), i)); }};
}
template <typename F>
Access set_text(F field) {
  return {[field](SceneDesc& s, int i, const Value& v) { field(s, i) = v.text; },
          [field](const SceneDesc& s, int i) { return str(field(const_cast<SceneDesc&>(s), i)); }};
}
template <typename F>
Access set_array(F field) {
  return {[field](SceneDesc& s, int i, const Value& v) { field(s, i) = v.array; },
          [field](const SceneDesc& s, int i) { return arr(field(const_cast<SceneDesc&>(s), i)); }};
}

// the kinds: the scene text of each value (the row's choices list the same names)
template <typename E>
struct EnumName {
  E value;
  const char* name;
};
const EnumName<CatenaryKind> kCatenaryKinds[] = {
    {CatenaryKind::Simple, "simple"}, {CatenaryKind::Stitched, "stitched"}, {CatenaryKind::SingleWire, "single_wire"}};
const EnumName<PantographKind> kPantographKinds[] = {{PantographKind::Lumped, "lumped"},
                                                     {PantographKind::ConstantForce, "constant_force"}};
const EnumName<ModelKind> kModelKinds[] = {
    {ModelKind::Stiffness, "stiffness"}, {ModelKind::StringModal, "string_modal"}, {ModelKind::Fe, "fe"}};
const EnumName<SupplyKind> kSupplyKinds[] = {
    {SupplyKind::Ac, "ac"}, {SupplyKind::Dc3kV, "dc_3kv"}, {SupplyKind::Dc1500V, "dc_1_5kv"}};
const EnumName<ErrorDistribution> kErrorDistributions[] = {{ErrorDistribution::Normal, "normal"},
                                                           {ErrorDistribution::Uniform, "uniform"}};
const EnumName<SupportCondition> kSupportConditions[] = {
    {SupportCondition::Held, "held"}, {SupportCondition::Free, "free"}, {SupportCondition::Lever, "lever"}};
const EnumName<CameraPath> kCameraPaths[] = {{CameraPath::Chase, "chase"},
                                             {CameraPath::Orbit, "orbit"},
                                             {CameraPath::Flyby, "flyby"},
                                             {CameraPath::Closeup, "closeup"}};
const EnumName<IntegratorKind> kIntegratorKinds[] = {{IntegratorKind::CentralDifference, "central_difference"},
                                                     {IntegratorKind::Newmark, "newmark"}};

template <typename E, std::size_t N>
const char* enum_name(const EnumName<E> (&names)[N], E value) {
  for (const auto& n : names)
    if (n.value == value) return n.name;
  return "?";
}
template <typename E, std::size_t N>
E enum_value(const EnumName<E> (&names)[N], const std::string& text) {
  for (const auto& n : names)
    if (text == n.name) return n.value;
  throw std::logic_error("not a kind: " + text);  // the loader checked the choices first
}
template <typename E, std::size_t N>
std::vector<std::string> enum_choices(const EnumName<E> (&names)[N]) {
  std::vector<std::string> out;
  for (const auto& n : names) out.push_back(n.name);
  return out;
}

// access to a kind through its names
template <typename E, std::size_t N, typename F>
Access set_enum(const EnumName<E> (&names)[N], F field) {
  return {[&names, field](SceneDesc& s, int i, const Value& v) { field(s, i) = enum_value(names, v.text); },
          [&names, field](const SceneDesc& s, int i) {
            return str(enum_name(names, field(const_cast<SceneDesc&>(s), i)));
          }};
}

#define FIELD(expr)                   \
  [](SceneDesc & s, int i) -> auto& { \
    (void)i;                          \
    return expr;                      \
  }

std::vector<KeySpec> build_table() {
  using T = ValueType;
  std::vector<KeySpec> t;
  const std::vector<std::string> wired = {"simple", "stitched"};

  // top level
  t.push_back(Key(make("schema_version", T::Int, "", "Scene schema version; this build reads 1.",
                       set_int(FIELD(s.schema_version))))
                  .range(1, 1)
                  .def(num(1)));
  t.push_back(Key(make("name", T::String, "", "Scene name shown in outputs and reports.", set_text(FIELD(s.name))))
                  .max_bytes(kMaxNameBytes)
                  .note("the file name without extension"));
  t.push_back(Key(make("description", T::String, "", "Free text.", set_text(FIELD(s.description))))
                  .max_bytes(kMaxTextBytes)
                  .def(str("")));

  // catenary geometry
  t.push_back(
      Key(make("catenary.kind", T::String, "", "Catenary type.", set_enum(kCatenaryKinds, FIELD(s.catenary.kind))))
          .choose(enum_choices(kCatenaryKinds))
          .def(str("simple")));
  t.push_back(Key(make("catenary.supply", T::String, "",
                       "Electrification of the line; it chooses the default criteria set (analysis.criteria).",
                       set_enum(kSupplyKinds, FIELD(s.catenary.supply))))
                  .choose(enum_choices(kSupplyKinds))
                  .def(str("ac")));
  t.push_back(Key(make("catenary.span_count", T::Int, "", "Number of spans; supports at x = 0, L, ..., n L.",
                       set_int(FIELD(s.catenary.span_count))))
                  .range(1, 200)
                  .def(num(10)));
  t.push_back(Key(make("catenary.span_length_m", T::Float, "m",
                       "Span length L; with span_lengths_m, the span the dropper layout is drawn for (each span "
                       "stretches it to its own length).",
                       set_double(FIELD(s.catenary.span_length_m))))
                  .range(1.0, 200.0)
                  .def(num(60.0)));
  t.push_back(Key(make("catenary.span_lengths_m", T::FloatArray, "m",
                       "Each span's own length, from the first support on (span_count is their number, or must "
                       "equal it when given); droppers.positions_m is stretched to each span. The stiffness and fe "
                       "models take any lengths; string_modal needs them all equal.",
                       set_array(FIELD(s.catenary.span_lengths_m))))
                  .range(1.0, 200.0)
                  .min_size(0)
                  .max_size(200)
                  .def(arr({})));
  t.push_back(Key(make("catenary.support_heights_m", T::FloatArray, "m",
                       "The contact wire's design height at each support above its nominal height, one per support "
                       "(span_count + 1, the first and last at the anchors, which hold the wires there); it runs "
                       "straight between supports (plus the pre-sag) and the messenger follows it. Each span's "
                       "gradient and the change of gradient from span to span are checked against the limits at "
                       "run.speed_kmh (docs/lines.md, [A]). fe and stiffness; string_modal refuses them.",
                       set_array(FIELD(s.catenary.support_heights_m))))
                  .range(-1.0, 1.0)
                  .min_size(0)
                  .max_size(201)
                  .def(arr({})));
  t.push_back(
      Key(make("catenary.encumbrance_m", T::Float, "m", "Messenger height above the contact wire at the supports.",
               set_double(FIELD(s.catenary.encumbrance_m))))
          .range(0.1, 5.0)
          .def(num(1.2)));
  t.push_back(Key(make("catenary.presag_m", T::Float, "m",
                       "Target contact-wire sag at mid-span (parabolic, positive is downward).",
                       set_double(FIELD(s.catenary.presag_m))))
                  .range(0.0, 1.0)
                  .def(num(0.0)));

  // wires: the same four keys for each, gated by the catenary kind
  struct WireRow {
    const char* table;
    WireDesc& (*get)(SceneDesc&);
    std::vector<std::string> kinds;
    const char* what;
  };
  const WireRow wires[] = {
      {"catenary.contact_wire", [](SceneDesc& s) -> WireDesc& { return s.catenary.contact_wire; }, {}, "contact wire"},
      {"catenary.messenger_wire", [](SceneDesc& s) -> WireDesc& { return s.catenary.messenger_wire; }, wired,
       "messenger wire"},
      {"catenary.stitch_wire",
       [](SceneDesc& s) -> WireDesc& { return s.catenary.stitch_wire; },
       {"stitched"},
       "stitch wire"},
  };
  for (const auto& w : wires) {
    auto get = w.get;
    auto gated = [&](KeySpec k, bool required) {
      if (w.kinds.empty()) {
        if (required) k.default_value.reset();
      } else {
        gate(k, "catenary.kind", w.kinds, required);
      }
      return k;
    };
    {
      auto k =
          make(std::string(w.table) + ".tension_N", T::Float, "N", std::string("Axial tension of the ") + w.what + ".",
               set_double([get](SceneDesc& s, int) -> double& { return get(s).tension_N; }));
      range(k, 0.0, 1e6, true);
      t.push_back(gated(k, true));
    }
    {
      auto k = make(std::string(w.table) + ".mass_per_length_kg_m", T::Float, "kg/m",
                    std::string("Mass per length of the ") + w.what + ".",
                    set_double([get](SceneDesc& s, int) -> double& { return get(s).mass_per_length_kg_m; }));
      range(k, 0.0, 100.0, true);
      t.push_back(gated(k, true));
    }
    {
      auto k = make(std::string(w.table) + ".bending_stiffness_Nm2", T::Float, "N m^2",
                    std::string("Bending stiffness EI of the ") + w.what + ".",
                    set_double([get](SceneDesc& s, int) -> double& { return get(s).bending_stiffness_Nm2; }));
      range(k, 0.0, 1e5);
      k.default_value = num(0.0);
      t.push_back(gated(k, false));
    }
    if (std::string(w.table) == "catenary.stitch_wire") {
      auto k = make("catenary.stitch_wire.length_m", T::Float, "m",
                    "Stitch-wire length, centred on each interior support; droppers within "
                    "length/2 of the support hang from it.",
                    set_double([get](SceneDesc& s, int) -> double& { return get(s).length_m; }));
      range(k, 0.0, 200.0, true);
      t.push_back(gated(k, true));
    }
  }

  // droppers
  t.push_back(Key(make("catenary.droppers.positions_m", T::FloatArray, "m",
                       "Dropper positions from the span's first support, strictly increasing, the same "
                       "in every span.",
                       set_array(FIELD(s.catenary.droppers.positions_m))))
                  .range(0.0, kInf, true)
                  .min_size(1)
                  .max_size(1000)
                  .gated("catenary.kind", wired, true));
  t.push_back(Key(make("catenary.droppers.clamp_width_m", T::Float, "m",
                       "string_modal: each dropper force spread over this length (the paper's l_T; 0: a point).",
                       set_double(FIELD(s.catenary.droppers.clamp_width_m))))
                  .range(0.0, 2.0)
                  .def(num(0.0))
                  .gated("catenary.kind", wired, false));
  t.push_back(Key(make("catenary.droppers.stiffness_N_m", T::Float, "N/m",
                       "Axial dropper stiffness in tension (no force in compression).",
                       set_double(FIELD(s.catenary.droppers.stiffness_N_m))))
                  .range(0.0, 1e9, true)
                  .def(num(1.0e5))
                  .gated("catenary.kind", wired, false));
  t.push_back(Key(make("catenary.droppers.mass_kg", T::Float, "kg", "Dropper's own mass, split to its two ends.",
                       set_double(FIELD(s.catenary.droppers.mass_kg))))
                  .range(0.0, 100.0)
                  .def(num(0.0))
                  .gated("catenary.kind", wired, false));
  t.push_back(Key(make("catenary.droppers.contact_clamp_mass_kg", T::Float, "kg",
                       "Clamp mass on the contact wire at each dropper.",
                       set_double(FIELD(s.catenary.droppers.contact_clamp_mass_kg))))
                  .range(0.0, 100.0)
                  .def(num(0.0))
                  .gated("catenary.kind", wired, false));
  t.push_back(Key(make("catenary.droppers.messenger_clamp_mass_kg", T::Float, "kg",
                       "Clamp mass on the messenger (or stitch wire) at each dropper.",
                       set_double(FIELD(s.catenary.droppers.messenger_clamp_mass_kg))))
                  .range(0.0, 100.0)
                  .def(num(0.0))
                  .gated("catenary.kind", wired, false));

  // hard spots on the contact wire
  t.push_back(Key(make("catenary.hard_spots.positions_m", T::FloatArray, "m",
                       "Hard spots on the contact wire (section insulators, splices, clamps): their positions "
                       "along the line, strictly increasing, inside the line. fe and stiffness; string_modal refuses "
                       "them.",
                       set_array(FIELD(s.catenary.hard_spots.positions_m))))
                  .range(0.0, kInf)
                  .min_size(0)
                  .max_size(10000)
                  .def(arr({})));
  t.push_back(Key(make("catenary.hard_spots.masses_kg", T::FloatArray, "kg",
                       "The point mass of each hard spot, one per position (fe, whose form-finding carries its weight "
                       "by the droppers; the quasi-static stiffness model has no inertia and ignores it).",
                       set_array(FIELD(s.catenary.hard_spots.masses_kg))))
                  .range(0.0, 1000.0)
                  .min_size(0)
                  .max_size(10000)
                  .def(arr({})));
  t.push_back(Key(make("catenary.hard_spots.stiffnesses_N_m", T::FloatArray, "N/m",
                       "A vertical spring to ground at each hard spot, one per position, or none (empty).",
                       set_array(FIELD(s.catenary.hard_spots.stiffnesses_N_m))))
                  .range(0.0, 1e9)
                  .min_size(0)
                  .max_size(10000)
                  .def(arr({})));

  // worn stretches of the contact wire
  t.push_back(Key(make("catenary.wear.starts_m", T::FloatArray, "m",
                       "Worn stretches of the contact wire: where each begins along the line, in order, not "
                       "overlapping. fe and stiffness; string_modal refuses them.",
                       set_array(FIELD(s.catenary.wear.starts_m))))
                  .range(0.0, kInf)
                  .min_size(0)
                  .max_size(10000)
                  .def(arr({})));
  t.push_back(Key(make("catenary.wear.ends_m", T::FloatArray, "m", "Where each worn stretch ends, one per start.",
                       set_array(FIELD(s.catenary.wear.ends_m))))
                  .range(0.0, kInf)
                  .min_size(0)
                  .max_size(10000)
                  .def(arr({})));
  t.push_back(Key(make("catenary.wear.section_fractions", T::FloatArray, "",
                       "The share of the contact wire's cross-section left in each worn stretch: its mass per "
                       "length scales with it and its bending stiffness with its square [A]; the tension is "
                       "unchanged. Elements whose middle lies in a stretch take its share.",
                       set_array(FIELD(s.catenary.wear.section_fractions))))
                  .range(0.0, 1.0, true)
                  .min_size(0)
                  .max_size(10000)
                  .def(arr({})));

  // the line as built: dropper length errors
  t.push_back(Key(make("catenary.dropper_errors.lengths_m", T::FloatArray, "m",
                       "Dropper length errors as installed, one per dropper of the line in line order (span by "
                       "span): each dropper is cut to its form-found length plus its error (positive: longer, the "
                       "contact wire hangs lower), and the statics of the whole line are solved again. fe and "
                       "stiffness; string_modal refuses them.",
                       set_array(FIELD(s.catenary.dropper_errors.lengths_m))))
                  .range(-1.0, 1.0)
                  .min_size(0)
                  .max_size(100000)
                  .def(arr({}))
                  .gated("catenary.kind", wired, false));
  t.push_back(Key(make("catenary.dropper_errors.sd_m", T::Float, "m",
                       "Random dropper length errors: their standard deviation (0: none); they add to lengths_m's.",
                       set_double(FIELD(s.catenary.dropper_errors.sd_m))))
                  .range(0.0, 0.5)
                  .def(num(0.0))
                  .gated("catenary.kind", wired, false));
  t.push_back(Key(make("catenary.dropper_errors.distribution", T::String, "",
                       "What the random errors are drawn from: a normal, or a uniform of the same standard deviation "
                       "(half-width sd times the square root of 3).",
                       set_enum(kErrorDistributions, FIELD(s.catenary.dropper_errors.distribution))))
                  .choose(enum_choices(kErrorDistributions))
                  .def(str("normal"))
                  .gated("catenary.kind", wired, false));
  t.push_back(Key(make("catenary.dropper_errors.seed", T::Int, "",
                       "Seed of the random errors: the same seed gives the same errors on every machine.",
                       set_int(FIELD(s.catenary.dropper_errors.seed))))
                  .range(0, 2147483647)
                  .def(num(1))
                  .gated("catenary.kind", wired, false));

  // the line as built: contact-wire height deviations
  t.push_back(Key(make("catenary.height_deviation.profile_csv", T::String, "",
                       "Contact-wire height deviations as built, from a CSV file (relative to the scene) with "
                       "columns position_m (along the line, strictly increasing) and deviation_m (upwards "
                       "positive), linearly interpolated, zero outside its range. The installers' target height at "
                       "every dropper and steady arm is the design height plus the deviation there; form-finding "
                       "finds the dropper lengths that hold the wire there. fe and stiffness; string_modal refuses "
                       "them.",
                       set_text(FIELD(s.catenary.height_deviation.profile_csv))))
                  .max_bytes(kMaxTextBytes)
                  .def(str("")));
  t.push_back(
      Key(make(
              "catenary.height_deviation.sd_m", T::Float, "m",
              "A random height-deviation profile, added to the file's: its standard deviation over the line (0: none). "
              "Equal-amplitude cosines of random phase at every wavelength line_length / n inside the band "
              "(docs/irregularities.md).",
              set_double(FIELD(s.catenary.height_deviation.sd_m))))
          .range(0.0, 0.5)
          .def(num(0.0)));
  t.push_back(Key(make("catenary.height_deviation.shortest_wavelength_m", T::Float, "m",
                       "The random profile's shortest wavelength [A] (shorter waves need large changes of the "
                       "dropper forces to hold, and soon a dropper that would push, which is refused).",
                       set_double(FIELD(s.catenary.height_deviation.shortest_wavelength_m))))
                  .range(0.0, 1e6, true)
                  .def(num(30.0)));
  t.push_back(Key(make("catenary.height_deviation.longest_wavelength_m", T::Float, "m",
                       "The random profile's longest wavelength [A].",
                       set_double(FIELD(s.catenary.height_deviation.longest_wavelength_m))))
                  .range(0.0, 1e6, true)
                  .def(num(300.0)));
  t.push_back(Key(make("catenary.height_deviation.seed", T::Int, "",
                       "Seed of the random profile: the same seed gives the same profile on every machine.",
                       set_int(FIELD(s.catenary.height_deviation.seed))))
                  .range(0, 2147483647)
                  .def(num(1)));

  // supports
  t.push_back(Key(make("catenary.supports.steady_arm_mass_kg", T::Float, "kg",
                       "Steady-arm mass on the contact wire at each interior support.",
                       set_double(FIELD(s.catenary.supports.steady_arm_mass_kg))))
                  .range(0.0, 1000.0)
                  .def(num(0.0)));
  t.push_back(Key(make("catenary.supports.steady_arm_stiffness_N_m", T::Float, "N/m",
                       "Vertical spring holding the contact wire at each interior support (0: free).",
                       set_double(FIELD(s.catenary.supports.steady_arm_stiffness_N_m))))
                  .range(0.0, 1e9)
                  .def(num(0.0)));
  t.push_back(Key(make("catenary.supports.form_finding", T::String, "",
                       "How form-finding treats the contact wire at each steady arm: \"held\" at its design height "
                       "there (the arm carries a share of the wire's weight, a constant force about that height), or "
                       "\"free\" (the droppers carry all of the wire's weight and the arm is installed unloaded at "
                       "the height the wire takes between them), or \"lever\" (the hinged steady arm's geometry, "
                       "steady_arm_length_m and steady_arm_angle_deg, gives its vertical force H tan(angle), "
                       "docs/steady-arm.md). It changes the static line and the dynamics: fe only (stiffness and "
                       "string_modal have no form-finding and refuse \"free\" and \"lever\").",
                       set_enum(kSupportConditions, FIELD(s.catenary.supports.form_finding))))
                  .choose(enum_choices(kSupportConditions))
                  .def(str("held")));
  t.push_back(Key(make("catenary.supports.steady_arm_length_m", T::Float, "m",
                       "The hinged steady arm's length from its hinge to the contact wire: given (> 0), the arm is a "
                       "lever whose vertical stiffness H / (l cos^3(angle)) follows from its geometry and the "
                       "wire's pull-off force H (docs/steady-arm.md), instead of steady_arm_stiffness_N_m; 0: none.",
                       set_double(FIELD(s.catenary.supports.steady_arm_length_m))))
                  .range(0.0, 5.0)
                  .def(num(0.0)));
  t.push_back(Key(make("catenary.supports.steady_arm_angle_deg", T::Float, "deg",
                       "The hinged steady arm's angle below the horizontal as installed (the wire end lower than "
                       "the hinge); its vertical force on the wire is H tan(angle).",
                       set_double(FIELD(s.catenary.supports.steady_arm_angle_deg))))
                  .range(-45.0, 45.0)
                  .def(num(0.0)));
  t.push_back(Key(make("catenary.supports.stagger_m", T::Float, "m",
                       "The contact wire's stagger: its lateral offset at the supports, alternating side, whose "
                       "zigzag pulls each steady arm with H = 2 T sin(atan(2 stagger / L)).",
                       set_double(FIELD(s.catenary.supports.stagger_m))))
                  .range(0.0, 0.6)
                  .def(num(0.3))
                  .note("0.3 m [A]: an assumed stagger, not from a standard"));
  t.push_back(Key(make("catenary.supports.messenger_support_stiffness_N_m", T::Float, "N/m",
                       "Vertical spring holding the messenger at each interior support.",
                       set_double(FIELD(s.catenary.supports.messenger_support_stiffness_N_m))))
                  .range(0.0, 1e10, true)
                  .def(num(5.0e5))
                  .gated("catenary.kind", wired, false));

  // overlaps between tension sections
  t.push_back(Key(make("catenary.overlaps.start_spans", T::FloatArray, "",
                       "The first span (0-based, whole numbers) of each overlap between tension sections, "
                       "increasing: the line "
                       "becomes that many + 1 sections, each anchored one span beyond its overlaps, out of the "
                       "pantograph's path (docs/lines.md). Empty: one section whose wires end on the first and "
                       "last support. fe and stiffness.",
                       set_array(FIELD(s.catenary.overlaps.start_spans))))
                  .range(1.0, 199.0)
                  .min_size(0)
                  .max_size(50)
                  .def(arr({})));
  t.push_back(Key(make("catenary.overlaps.span_count", T::Int, "",
                       "Spans in each overlap, an odd number: both contact wires run side by side over them and "
                       "cross at one "
                       "height in the middle span, where the pantograph passes from one to the other.",
                       set_int(FIELD(s.catenary.overlaps.span_count))))
                  .range(1, 7)
                  .def(num(3)));
  t.push_back(Key(make("catenary.overlaps.raise_m", T::Float, "m",
                       "How much the wire leaving (or arriving at) working height rises per span in an overlap: "
                       "r at the middle span's far support, 2 r at the next, and so on; its anchor one r higher.",
                       set_double(FIELD(s.catenary.overlaps.raise_m))))
                  .range(0.05, 0.5)
                  .def(num(0.2))
                  .note("0.2 m [A]: an assumed rise, not from a standard"));
  // each section's own wires: one value per section (overlaps + 1), from the first; empty: every
  // section the catenary's (the ranges the [catenary.<wire>] keys take)
  for (const SectionWireList& l : kSectionWireLists) {
    const bool tension = l.property == &WireDesc::tension_N, mass = l.property == &WireDesc::mass_per_length_kg_m;
    const std::string wire = l.contact ? "contact_wire" : "messenger_wire";
    const std::string what = tension ? "tension_N" : mass ? "mass_per_length_kg_m" : "bending_stiffness_Nm2";
    const std::string doc = std::string("Each tension section's own ") + (l.contact ? "contact-wire " : "messenger ") +
                            (tension ? "tension"
                             : mass  ? "mass per length"
                                     : "bending stiffness") +
                            ", one per section (overlaps + 1), from the first; empty: every section at catenary." +
                            wire + "." + what + ".";
    const auto list = l.list;
    t.push_back(Key(make(l.key, T::FloatArray,
                         tension ? "N"
                         : mass  ? "kg/m"
                                 : "N m^2",
                         doc, set_array([list](SceneDesc& s, int) -> std::vector<double>& {
                           return s.catenary.overlaps.*list;
                         })))
                    .range(tension ? 100.0
                           : mass  ? 1e-3
                                   : 0.0,
                           tension ? 1e6
                           : mass  ? 100.0
                                   : 1e5)
                    .min_size(0)
                    .max_size(51)
                    .def(arr({})));
  }

  // damping
  t.push_back(Key(make("catenary.damping.rayleigh_alpha_1_s", T::Float, "1/s",
                       "Rayleigh mass-proportional damping alpha (C = alpha M + beta K).",
                       set_double(FIELD(s.catenary.rayleigh_alpha_1_s))))
                  .range(0.0, 100.0)
                  .def(num(0.0)));
  t.push_back(Key(make("catenary.damping.rayleigh_beta_s", T::Float, "s",
                       "Rayleigh stiffness-proportional damping beta.", set_double(FIELD(s.catenary.rayleigh_beta_s))))
                  .range(0.0, 1.0)
                  .def(num(0.0)));

  // pantographs
  auto pan = [](SceneDesc& s, int i) -> PantographDesc& { return s.pantographs.at(static_cast<std::size_t>(i)); };
  const std::vector<std::string> lumped = {"lumped"};
  t.push_back(Key(make("pantograph[].model", T::String, "",
                       "A pantograph of the library: a shipped name (`wirewave pantographs` lists them) or a "
                       "pantograph file's path (relative to the scene). Its keys are this pantograph's, but for those "
                       "the table gives; its provenance marks come with them.",
                       set_text([pan](SceneDesc& s, int i) -> std::string& { return pan(s, i).model; })))
                  .max_bytes(kMaxTextBytes)
                  .def(str("")));
  t.push_back(Key(make("pantograph[].name", T::String, "", "Pantograph name.",
                       set_text([pan](SceneDesc& s, int i) -> std::string& { return pan(s, i).name; })))
                  .max_bytes(kMaxNameBytes)
                  .note("\"leading\" for the first, \"p<i>\" for the others"));
  t.push_back(
      Key(make("pantograph[].kind", T::String, "", "Lumped-mass chain, or a constant force (the paper's section 2.2).",
               set_enum(kPantographKinds, [pan](SceneDesc& s, int i) -> PantographKind& { return pan(s, i).kind; })))
          .choose(enum_choices(kPantographKinds))
          .def(str("lumped")));
  t.push_back(
      Key(make("pantograph[].offset_m", T::Float, "m", "Distance behind the leading pantograph (0 for the first).",
               set_double([pan](SceneDesc& s, int i) -> double& { return pan(s, i).offset_m; })))
          .range(0.0, 1e5)
          .def(num(0.0)));
  t.push_back(Key(make("pantograph[].static_force_N", T::Float, "N",
                       "Static lifting force F0 on the lowest mass (constant_force: the force itself).",
                       set_double([pan](SceneDesc& s, int i) -> double& { return pan(s, i).static_force_N; })))
                  .range(0.0, 2000.0, true)
                  .def(num(120.0)));
  t.push_back(Key(make("pantograph[].head_width_m", T::Float, "m",
                       "string_modal: the contact force spread over this length of wire (the paper's l_F; 0: a point).",
                       set_double([pan](SceneDesc& s, int i) -> double& { return pan(s, i).head_width_m; })))
                  .range(0.0, 2.0)
                  .def(num(0.0)));
  t.push_back(
      Key(make("pantograph[].masses_kg", T::FloatArray, "kg", "Masses m1 (head) ... mn, as in the paper's eq. (1)-(3).",
               set_array([pan](SceneDesc& s, int i) -> std::vector<double>& { return pan(s, i).masses_kg; })))
          .range(0.0, 1000.0, true)
          .min_size(1)
          .max_size(10)
          .gated("pantograph[].kind", lumped, true));
  t.push_back(
      Key(make("pantograph[].stiffnesses_N_m", T::FloatArray, "N/m",
               "k_i joins mass i to mass i+1; the last joins the roof.",
               set_array([pan](SceneDesc& s, int i) -> std::vector<double>& { return pan(s, i).stiffnesses_N_m; })))
          .range(0.0, 1e8)
          .min_size(1)
          .max_size(10)
          .gated("pantograph[].kind", lumped, true));
  t.push_back(
      Key(make("pantograph[].dampings_Ns_m", T::FloatArray, "N s/m", "c_i, same layout as the stiffnesses.",
               set_array([pan](SceneDesc& s, int i) -> std::vector<double>& { return pan(s, i).dampings_Ns_m; })))
          .range(0.0, 1e6)
          .min_size(1)
          .max_size(10)
          .gated("pantograph[].kind", lumped, true));
  t.push_back(
      Key(make("pantograph[].aero_force_N", T::FloatArray, "N",
               "Aerodynamic uplift on the head, c0 + c1 v + c2 v^2 with v in km/h.",
               set_array([pan](SceneDesc& s, int i) -> std::vector<double>& { return pan(s, i).aero_force_N; })))
          .range(-1e4, 1e4)
          .min_size(3)
          .max_size(3)
          .def(arr({0.0, 0.0, 0.0}))
          .gated("pantograph[].kind", lumped, false));
  t.push_back(Key(make("pantograph[].strips", T::Int, "",
                       "Collector strips on the head: 1, or 2, each a contact with the wire and each on its own "
                       "suspension: with 2, masses_kg[0], stiffnesses_N_m[0] and dampings_Ns_m[0] are each strip's "
                       "mass and its spring and damper to mass 2 (the head frame) (for the head of a one-strip "
                       "pantograph, a library one's included, give half its mass, stiffness and damping), the head's "
                       "contact spring and aerodynamic force are shared by the strips, and the pantograph's contact "
                       "force is the two strips' sum (fe only).",
                       set_int([pan](SceneDesc& s, int i) -> int& { return pan(s, i).strips; })))
                  .range(1, 2)
                  .def(num(1))
                  .gated("pantograph[].kind", lumped, false));
  t.push_back(Key(make("pantograph[].strip_spacing_m", T::Float, "m",
                       "With two strips, how far the second is behind the first along the track (the pantograph's "
                       "position is midway between them).",
                       set_double([pan](SceneDesc& s, int i) -> double& { return pan(s, i).strip_spacing_m; })))
                  .range(0.0, 2.0)
                  .def(num(0.4))
                  .note("0.4 m [A]: an assumed spacing of a two-strip head, not a measured one")
                  .gated("pantograph[].kind", lumped, false));
  t.push_back(
      Key(make("pantograph[].end_stop_gaps_up_m", T::FloatArray, "m",
               "End stops: how far element i (k_i's layout) can extend from its static working position "
               "(the chain at rest under F0 with the same force on the head) before a stiff spring takes "
               "over, one per element, 0 for none; empty: no stops.",
               set_array([pan](SceneDesc& s, int i) -> std::vector<double>& { return pan(s, i).end_stop_gaps_up_m; })))
          .range(0.0, 10.0)
          .min_size(0)
          .max_size(10)
          .def(arr({}))
          .gated("pantograph[].kind", lumped, false));
  t.push_back(Key(make("pantograph[].end_stop_gaps_down_m", T::FloatArray, "m",
                       "End stops: how far element i can shorten from its static working position, one per "
                       "element, 0 for none; empty: no stops.",
                       set_array([pan](SceneDesc& s, int i) -> std::vector<double>& {
                         return pan(s, i).end_stop_gaps_down_m;
                       })))
                  .range(0.0, 10.0)
                  .min_size(0)
                  .max_size(10)
                  .def(arr({}))
                  .gated("pantograph[].kind", lumped, false));
  t.push_back(Key(make("pantograph[].end_stop_stiffness_N_m", T::Float, "N/m",
                       "The spring of a closed end stop (every stop of this pantograph).",
                       set_double([pan](SceneDesc& s, int i) -> double& { return pan(s, i).end_stop_stiffness_N_m; })))
                  .range(0.0, 1e9, true)
                  .def(num(1e6))
                  .note("1e6 N/m [A]: a rubber buffer's order of magnitude, not a measured value")
                  .gated("pantograph[].kind", lumped, false));
  t.push_back(Key(make("pantograph[].friction_N", T::FloatArray, "N",
                       "Coulomb (dry) friction across element i: a force of this size against the element's "
                       "relative motion, holding it still while the other forces stay below it; one per element, 0 "
                       "for none; empty: none. pantograph-frf leaves it out (a linear response has no friction).",
                       set_array([pan](SceneDesc& s, int i) -> std::vector<double>& { return pan(s, i).friction_N; })))
                  .range(0.0, 1e4)
                  .min_size(0)
                  .max_size(10)
                  .def(arr({}))
                  .gated("pantograph[].kind", lumped, false));

  // contact
  t.push_back(Key(make("contact.stiffness_N_m", T::Float, "N/m",
                       "Penalty spring between head and contact wire (unilateral), in series with the "
                       "catenary; a head of two strips shares it (half on each strip).",
                       set_double(FIELD(s.contact_stiffness_N_m))))
                  .range(0.0, 1e9, true)
                  .def(num(50000.0)));

  // run
  t.push_back(Key(make("run.model", T::String, "", "Catenary model.", set_enum(kModelKinds, FIELD(s.run.model))))
                  .choose(enum_choices(kModelKinds))
                  .def(str("stiffness")));
  t.push_back(
      Key(make("run.integrator", T::String, "",
               "Time integrator of the pantographs: the paper's eq. (13), or Newmark average "
               "acceleration.",
               {[](SceneDesc& s, int, const Value& v) { s.run.integrator = enum_value(kIntegratorKinds, v.text); },
                [](const SceneDesc& s, int) {
                  return str(s.run.integrator ? enum_name(kIntegratorKinds, *s.run.integrator) : "");
                }}))
          .choose(enum_choices(kIntegratorKinds))
          .note("the model's default (stiffness and string_modal: central_difference, the only one string_modal takes; "
                "fe: newmark, the only one it takes)"));
  // at least 1 km/h, already a quasi-static run: the steps, length / v / dt, grow without bound as v
  // goes to 0 (1e-300 km/h overflowed the step count)
  t.push_back(
      Key(make("run.speed_kmh", T::Float, "km/h", "Train speed; the least, 1 km/h, is already a quasi-static run.",
               set_double(FIELD(s.run.speed_kmh))))
          .range(1.0, 1000.0)
          .def(num(250.0)));
  t.push_back(
      Key(make("run.start_m", T::Float, "m", "Leading-pantograph position at t = 0.", set_double(FIELD(s.run.start_m))))
          .range(0.0, kInf)
          .note("first support (0), or the largest pantograph offset"));
  t.push_back(
      Key(make("run.end_m", T::Float, "m", "Leading-pantograph position at the end.", set_double(FIELD(s.run.end_m))))
          .range(0.0, kInf, true)
          .note("last support"));
  t.push_back(Key(make("run.time_step_s", T::Float, "s", "Time step.", set_double(FIELD(s.run.time_step_s))))
                  .range(1e-7, 0.01)
                  .note("the model's safe default (stiffness: 2e-4; string_modal: 5e-4; fe: 5e-4)"));
  t.push_back(
      Key(make("run.element_length_m", T::Float, "m", "Largest element of the wire mesh (static stiffness model; fe).",
               set_double(FIELD(s.run.element_length_m))))
          .range(0.01, 5.0)
          .def(num(0.25)));
  // the fe model's moving window (src/model/fe_window.h)
  t.push_back(Key(make("run.moving_window_s", T::Float, "s",
                       "fe: compute the line only from 0.75 (c - v) times this behind the heads to (c - v) times "
                       "this ahead of them (c the fastest wire's wave speed: the time a wave takes to run from a "
                       "head to the window's end against it), each end an absorbing layer; the line outside at "
                       "rest. An approximation whose error depends on the line (docs/lines.md; "
                       "scripts/window_accuracy.py --scene compares a scene with its whole line): 0, the default, "
                       "computes the whole line; else at least 7 s [A].",
                       set_double(FIELD(s.run.moving_window_s))))
                  .range(0.0, 1000.0)
                  .def(num(0.0))
                  .note("0: the whole line (exact); else at least 7 s [A]"));
  t.push_back(
      Key(make("run.modes", T::Int, "", "Number of string modes (string_modal only).", set_int(FIELD(s.run.modes))))
          .range(1, 100000)
          .def(num(300)));

  // analysis
  t.push_back(Key(make("analysis.window_start_m", T::Float, "m",
                       "Start of the evaluation section (statistics use only this part).",
                       set_double(FIELD(s.analysis.window_start_m))))
                  .range(0.0, kInf)
                  .note("start of the central two spans"));
  t.push_back(Key(make("analysis.window_end_m", T::Float, "m", "End of the evaluation section.",
                       set_double(FIELD(s.analysis.window_end_m))))
                  .range(0.0, kInf, true)
                  .note("end of the central two spans"));
  t.push_back(Key(make("analysis.lowpass_hz", T::Float, "Hz", "Contact-force low-pass cut-off for the statistics.",
                       set_double(FIELD(s.analysis.lowpass_hz))))
                  .range(0.0, 1000.0, true)
                  .def(num(20.0)));
  t.push_back(
      Key(make("analysis.band_edges_hz", T::FloatArray, "Hz",
               "Edges of the frequency bands whose force sd is reported ([0, 5, 20]: the bands 0-5 and 5-20 Hz), "
               "strictly increasing, below the Nyquist frequency of the recorded samples.",
               set_array(FIELD(s.analysis.band_edges_hz))))
          .range(0.0, 200.0)
          .min_size(2)
          .max_size(11)
          .def(arr({0.0, 5.0, 20.0})));
  t.push_back(Key(make("analysis.arcing_min_duration_s", T::Float, "s",
                       "Shortest contact loss counted in the arcing share (assumed 5 ms, not read in a standard).",
                       set_double(FIELD(s.analysis.arcing_min_duration_s))))
                  .range(0.0, 10.0)
                  .def(num(0.005)));
  t.push_back(
      Key(make("analysis.design_uplift_m", T::Float, "m",
               "Designed space for the steady-arm uplift, judged by the criteria set's uplift check; 0: not given, "
               "the check is not applicable.",
               set_double(FIELD(s.analysis.design_uplift_m))))
          .range(0.0, 10.0)
          .def(num(0.0))
          .note("0: not given, the uplift check is not applicable"));
  t.push_back(Key(make("analysis.criteria", T::String, "",
                       "Acceptance criteria set of the verdict: a shipped set (en50367_ac, en50367_dc_3kv, "
                       "en50367_dc_1_5kv, research) or a criteria file's path (relative to the scene; "
                       "docs/criteria.md).",
                       set_text(FIELD(s.analysis.criteria))))
                  .max_bytes(kMaxTextBytes)
                  .note("the set of catenary.supply (ac: en50367_ac, dc_3kv: en50367_dc_3kv, dc_1_5kv: "
                        "en50367_dc_1_5kv)"));

  // render
  t.push_back(Key(make("render.width_px", T::Int, "px", "Frame width (even).", set_int(FIELD(s.render.width_px))))
                  .range(16, 7680)
                  .def(num(1280)));
  t.push_back(Key(make("render.height_px", T::Int, "px", "Frame height (even).", set_int(FIELD(s.render.height_px))))
                  .range(16, 4320)
                  .def(num(720)));
  t.push_back(Key(make("render.fps", T::Int, "1/s", "Frames per second.", set_int(FIELD(s.render.fps))))
                  .range(1, 240)
                  .def(num(30)));
  t.push_back(Key(make("render.vertical_exaggeration", T::Float, "", "Factor on drawn vertical displacements.",
                       set_double(FIELD(s.render.vertical_exaggeration))))
                  .range(0.0, 1e4, true)
                  .def(num(50.0)));
  t.push_back(Key(make("render.camera", T::String, "",
                       "The perspective view's camera: \"chase\", behind the followed pantograph looking along the "
                       "line; \"orbit\", circling its head once every 12 s at 10 m; \"flyby\", beside the line "
                       "from 45 m ahead of the head to 45 m behind it over the run; or \"closeup\", a few metres "
                       "behind and beside its head looking at the contact.",
                       set_enum(kCameraPaths, FIELD(s.render.camera))))
                  .choose(enum_choices(kCameraPaths))
                  .def(str("chase")));
  return t;
}
#undef FIELD

// Levenshtein distance, for "did you mean"
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string number_text(double x) {
  std::ostringstream o;
  o << x;
  std::string s = o.str();
  return s;
}

}  // namespace

const std::vector<KeySpec>& keys() {
  static const std::vector<KeySpec> table = build_table();
  return table;
}

const KeySpec* find(const std::string& normalized_key) {
  for (const auto& k : keys())
    if (k.key == normalized_key) return &k;
  return nullptr;
}

std::string normalize(const std::string& key, int* index) {
  const std::string prefix = "pantograph[";
  if (key.compare(0, prefix.size(), prefix) != 0) return key;
  auto close = key.find(']');
  if (close == std::string::npos) return key;
  if (index) {
    try {
      *index = std::stoi(key.substr(prefix.size(), close - prefix.size()));
    } catch (...) {
      *index = -1;
    }
  }
  return "pantograph[]" + key.substr(close + 1);
}

// the longest known key: a name much longer than it is close to none, and is not compared
std::size_t longest_key() {
  static const std::size_t n = [] {
    std::size_t m = 0;
    for (const auto& k : keys()) m = std::max(m, k.key.size());
    return m;
  }();
  return n;
}

std::string closest_key(const std::string& normalized_key) {
  // the edit distance costs length x length: no hint for a name over twice the longest key
  if (normalized_key.size() > 2 * longest_key()) return std::string();
  std::string best;
  std::size_t best_d = static_cast<std::size_t>(-1);
  // compare the last component too, so a misspelt leaf in the right table is found
  auto leaf = [](const std::string& s) { return s.substr(s.rfind('.') + 1); };
  for (const auto& k : keys()) {
    std::size_t d =
        std::min(edit_distance(normalized_key, k.key), edit_distance(leaf(normalized_key), leaf(k.key)) + 2);
    // a key written without its unit suffix ("run.speed" for "run.speed_kmh") is a near miss
    if (k.key.compare(0, normalized_key.size(), normalized_key) == 0) d = std::min<std::size_t>(d, 1);
    if (d < best_d) {
      best_d = d;
      best = k.key;
    }
  }
  std::size_t limit = std::max<std::size_t>(3, leaf(normalized_key).size() / 3);
  return best_d <= limit ? best : std::string();
}

std::string closest_section(const std::string& normalized_table) {
  if (normalized_table.size() > 2 * longest_key()) return std::string();
  std::string best;
  std::size_t best_d = static_cast<std::size_t>(-1);
  for (const auto& k : keys()) {
    for (std::size_t dot = k.key.find('.'); dot != std::string::npos; dot = k.key.find('.', dot + 1)) {
      const std::string section = k.key.substr(0, dot);
      const std::size_t d = edit_distance(normalized_table, section);
      if (d < best_d) {
        best_d = d;
        best = section;
      }
    }
  }
  return best_d <= 3 ? best : std::string();
}

std::string closest_choice(const KeySpec& k, const std::string& value) {
  if (value.size() > 2 * longest_key()) return std::string();
  std::string best;
  std::size_t best_d = static_cast<std::size_t>(-1);
  // at most a third of the shorter of the two edited (at least one edit), so "x" suggests nothing
  for (const auto& c : k.choices) {
    const std::size_t d = edit_distance(value, c);
    if (d <= std::max<std::size_t>(1, std::min(value.size(), c.size()) / 3) && d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

std::string describe_allowed(const KeySpec& k) {
  std::ostringstream o;
  if (k.type == ValueType::String) {
    if (k.choices.empty())
      return k.max_bytes ? "a string of at most " + std::to_string(k.max_bytes) + " bytes" : "any string";
    o << "one of ";
    for (std::size_t i = 0; i < k.choices.size(); ++i) o << (i ? ", " : "") << '"' << k.choices[i] << '"';
    return o.str();
  }
  std::string unit = k.unit.empty() ? "" : " " + k.unit;
  bool has_min = k.min > -1e299, has_max = k.max < 1e299;
  std::string what = k.type == ValueType::Int ? "an integer" : "a number";
  if (k.type == ValueType::FloatArray) {
    if (k.array_min_size == k.array_max_size)
      o << k.array_min_size << " numbers";
    else if (k.array_max_size >= 1000000)
      o << "an array of at least " << k.array_min_size << " number" << (k.array_min_size == 1 ? "" : "s");
    else
      o << "an array of " << k.array_min_size << " to " << k.array_max_size << " numbers";
    what = "";
    if (has_min || has_max) o << ", each";
  } else {
    o << what;
  }
  if (has_min && has_max && !k.min_exclusive && !k.max_exclusive && k.min == k.max)
    o << " equal to " << number_text(k.min);
  else if (has_min && has_max)
    o << " " << (k.min_exclusive ? "> " : ">= ") << number_text(k.min) << " and " << (k.max_exclusive ? "< " : "<= ")
      << number_text(k.max);
  else if (has_min)
    o << " " << (k.min_exclusive ? "> " : ">= ") << number_text(k.min);
  else if (has_max)
    o << " " << (k.max_exclusive ? "< " : "<= ") << number_text(k.max);
  o << unit;
  return o.str();
}

std::string float_text(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[400];
  const double a = std::fabs(x);
  const bool fixed = a == 0 || (a >= 1e-4 && a < 1e16);
  const auto r = fixed ? std::to_chars(buf, buf + sizeof buf, x, std::chars_format::fixed)
                       : std::to_chars(buf, buf + sizeof buf, x);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string value_text(const KeySpec& k, const Value& v) {
  switch (k.type) {
    case ValueType::String:
      return quoted_string(v.text);
    case ValueType::Int:
      return std::to_string(static_cast<long long>(v.number));
    case ValueType::Float:
      return float_text(v.number);
    case ValueType::FloatArray: {
      std::string s = "[";
      for (std::size_t i = 0; i < v.array.size(); ++i) s += (i ? ", " : "") + float_text(v.array[i]);
      return s + "]";
    }
  }
  return "";
}

std::string echo(std::string_view text, std::size_t max_chars) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  std::size_t shown = 0, i = 0;
  while (i < text.size() && shown < max_chars) {
    const auto c = static_cast<unsigned char>(text[i]);
    // the length of a well-formed UTF-8 sequence starting here, 0 if it is not one
    std::size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
    if (c == 0xc0 || c == 0xc1 || c >= 0xf5 || i + len > text.size()) len = 0;  // overlong or out of range
    for (std::size_t j = 1; j < len; ++j)
      if ((static_cast<unsigned char>(text[i + j]) & 0xc0) != 0x80) len = 0;
    // control characters, C1 controls (U+0080-U+009F, CSI among them) and stray bytes, escaped
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else if (len == 1 && (c < 0x20 || c == 0x7f)) {
      out += std::string("\\x") + hex[c >> 4] + hex[c & 0xf];
    } else if (len == 2 && c == 0xc2 && static_cast<unsigned char>(text[i + 1]) < 0xa0) {
      const auto d = static_cast<unsigned char>(text[i + 1]);
      out += std::string("\\u00") + hex[d >> 4] + hex[d & 0xf];
    } else if (len == 0) {
      out += std::string("\\x") + hex[c >> 4] + hex[c & 0xf];
      len = 1;
    } else {
      out.append(text.substr(i, len));
    }
    i += len;
    ++shown;
  }
  // a long text: its start, and how long it was
  if (i < text.size()) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

}  // namespace wirewave::spec

namespace wirewave {
const char* name_of(CatenaryKind kind) { return spec::enum_name(spec::kCatenaryKinds, kind); }
const char* name_of(PantographKind kind) { return spec::enum_name(spec::kPantographKinds, kind); }
const char* name_of(ModelKind kind) { return spec::enum_name(spec::kModelKinds, kind); }
const char* name_of(IntegratorKind kind) { return spec::enum_name(spec::kIntegratorKinds, kind); }
const char* name_of(SupplyKind kind) { return spec::enum_name(spec::kSupplyKinds, kind); }
const char* name_of(ErrorDistribution kind) { return spec::enum_name(spec::kErrorDistributions, kind); }
const char* name_of(SupportCondition condition) { return spec::enum_name(spec::kSupportConditions, condition); }
const char* name_of(CameraPath camera) { return spec::enum_name(spec::kCameraPaths, camera); }

// the line's spans: one length for all, or each its own
bool CatenaryDesc::uniform_spans() const {
  for (double l : span_lengths_m)
    if (l != span_length_m) return false;
  return true;
}

std::vector<double> CatenaryDesc::support_positions_m() const {
  std::vector<double> x{0.0};
  // (equal lengths as j L, the same numbers as one span length gives)
  const bool uniform = uniform_spans();
  for (int j = 0; j < span_count; ++j) x.push_back(uniform ? (j + 1) * span_length_m : x.back() + span_length(j));
  return x;
}

double CatenaryDesc::line_length_m() const { return support_positions_m().back(); }

double CatenaryDesc::design_height_m(double x_m) const {
  if (support_heights_m.empty()) return 0.0;
  const SpanAt span = span_at(x_m);
  const double u = std::clamp((x_m - span.start_m) / span.length_m, 0.0, 1.0);
  const auto j = static_cast<std::size_t>(span.index);
  return (1 - u) * support_heights_m[j] + u * support_heights_m[j + 1];
}

// the tension sections (docs/lines.md): section k runs from the anchor one span before overlap
// k - 1 to the anchor one span after overlap k; its wire is in reach from the overlap before's
// first support to the overlap after's last, and it is the running wire between the middles of
// the two overlaps' middle spans (where both wires are at one height)
std::vector<TensionSection> CatenaryDesc::tension_sections() const {
  const std::vector<double> x = support_positions_m();
  const int m = overlaps.span_count, half = overlaps.span_count / 2;
  const std::size_t n = overlaps.start_spans.size() + 1;
  std::vector<TensionSection> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    TensionSection& t = out[k];
    const bool first = k == 0, last = k + 1 == n;
    const int before = first ? 0 : overlap_start(k - 1), after = last ? 0 : overlap_start(k);
    t.overlap_before = first ? -1 : static_cast<int>(k) - 1;
    t.overlap_after = last ? -1 : static_cast<int>(k);
    t.first_support = first ? 0 : before - 1;
    t.last_support = last ? span_count : after + m + 1;
    t.start_m = x[static_cast<std::size_t>(t.first_support)];
    t.reach_from_m = first ? x.front() : x[static_cast<std::size_t>(before)];
    t.reach_to_m = last ? x.back() : x[static_cast<std::size_t>(after + m)];
    auto middle = [&](int o) {
      return 0.5 * (x[static_cast<std::size_t>(o + half)] + x[static_cast<std::size_t>(o + half + 1)]);
    };
    t.owns_from_m = first ? x.front() : middle(before);
    t.owns_to_m = last ? x.back() : middle(after);
  }
  return out;
}

std::size_t running_section(const std::vector<TensionSection>& sections, double x_m) {
  std::size_t k = 0;
  while (k + 1 < sections.size() && x_m >= sections[k].owns_to_m) ++k;
  return k;
}

// a section's own line: its spans, its design heights plus the overlaps' rise: the leaving wire
// r max(0, i - m/2) at the overlap's i-th support, the arriving one mirrored, each anchor one
// more rise above the overlap's last height (both wires and their messengers follow)
CatenaryDesc CatenaryDesc::section_catenary(const TensionSection& t) const {
  CatenaryDesc c = *this;
  c.overlaps = OverlapsDesc{};
  // its own wires (tensions, masses, bending stiffnesses), when the line gives each section's
  const auto k = static_cast<std::size_t>(t.overlap_before + 1);
  // (on a line of one section, the catenary's own: every model reads those)
  for (const SectionWireList& l : kSectionWireLists) {
    const std::vector<double>& v = overlaps.*(l.list);
    if (!overlaps.any() || k >= v.size()) continue;
    // (through a reference: GCC 12 drops the store of `(cond ? a : b).*member = x`)
    WireDesc& wire = l.contact ? c.contact_wire : c.messenger_wire;
    wire.*(l.property) = v[k];
  }
  c.span_count = t.last_support - t.first_support;
  if (!uniform_spans())
    c.span_lengths_m.assign(span_lengths_m.begin() + t.first_support, span_lengths_m.begin() + t.last_support);
  else
    c.span_lengths_m.clear();
  const int m = overlaps.span_count, half = overlaps.span_count / 2;
  const double r = overlaps.raise_m;
  std::vector<double> h;
  bool raised = false;
  for (int i = t.first_support; i <= t.last_support; ++i) {
    double z = support_heights_m.empty() ? 0.0 : support_heights_m[static_cast<std::size_t>(i)];
    if (t.overlap_after >= 0 && i >= overlap_start(static_cast<std::size_t>(t.overlap_after))) {
      const int o = overlap_start(static_cast<std::size_t>(t.overlap_after));
      z += i == o + m + 1 ? r * (m - half + 1) : r * std::max(0, i - o - half);
    }
    if (t.overlap_before >= 0 && i <= overlap_start(static_cast<std::size_t>(t.overlap_before)) + m) {
      const int o = overlap_start(static_cast<std::size_t>(t.overlap_before));
      z += i == o - 1 ? r * (m - half + 1) : r * std::max(0, o + m - i - half);
    }
    raised = raised || z != 0.0;
    h.push_back(z);
  }
  c.support_heights_m = raised || !support_heights_m.empty() ? h : std::vector<double>{};
  // the hard spots and worn stretches where it is the running wire (the wire the head runs on,
  // split mid-overlap: docs/lines.md), in its own coordinates
  if (overlaps.any()) {
    const std::vector<TensionSection> all = tension_sections();
    const auto own = static_cast<std::size_t>(t.overlap_before + 1);
    c.hard_spots = HardSpotsDesc{};
    for (std::size_t i = 0; i < hard_spots.positions_m.size(); ++i)
      if (running_section(all, hard_spots.positions_m[i]) == own) {
        c.hard_spots.positions_m.push_back(hard_spots.positions_m[i] - t.start_m);
        if (i < hard_spots.masses_kg.size()) c.hard_spots.masses_kg.push_back(hard_spots.masses_kg[i]);
        if (i < hard_spots.stiffnesses_N_m.size())
          c.hard_spots.stiffnesses_N_m.push_back(hard_spots.stiffnesses_N_m[i]);
      }
    c.wear = WearDesc{};
    for (std::size_t i = 0; i < wear.starts_m.size() && i < wear.ends_m.size() && i < wear.section_fractions.size();
         ++i) {
      const double a = std::max(wear.starts_m[i], t.owns_from_m), b = std::min(wear.ends_m[i], t.owns_to_m);
      if (a >= b) continue;
      c.wear.starts_m.push_back(a - t.start_m);
      c.wear.ends_m.push_back(b - t.start_m);
      c.wear.section_fractions.push_back(wear.section_fractions[i]);
    }
  }
  return c;
}

CatenaryDesc::SpanAt CatenaryDesc::span_at(double x_m) const {
  if (uniform_spans()) {
    const int j = std::clamp(static_cast<int>(std::floor(x_m / span_length_m)), 0, std::max(0, span_count - 1));
    return {j, j * span_length_m, span_length_m};
  }
  double start = 0;
  int j = 0;
  while (j + 1 < span_count && x_m >= start + span_length(j)) start += span_length(j++);
  return {j, start, span_length(j)};
}

// the hinged steady arm (docs/steady-arm.md): the wire's zigzag in plan, stagger +-s at supports
// L apart, turns by 2 atan(2 s / L) at each one; the arm balances that pull and the vertical force
// at its tip by virtual work on its circle about the hinge
double CatenaryDesc::steady_arm_pull_off_N() const {
  return 2.0 * contact_wire.tension_N * std::sin(std::atan(2.0 * supports.stagger_m / span_length_m));
}
double CatenaryDesc::steady_arm_lever_force_N() const {
  return steady_arm_pull_off_N() * std::tan(supports.steady_arm_angle_deg * M_PI / 180.0);
}
double CatenaryDesc::steady_arm_vertical_stiffness_N_m() const {
  if (!steady_arm_lever()) return supports.steady_arm_stiffness_N_m;
  const double c = std::cos(supports.steady_arm_angle_deg * M_PI / 180.0);
  return steady_arm_pull_off_N() / (supports.steady_arm_length_m * c * c * c);
}
const char* default_criteria_of(SupplyKind kind) {
  switch (kind) {
    case SupplyKind::Dc3kV:
      return "en50367_dc_3kv";
    case SupplyKind::Dc1500V:
      return "en50367_dc_1_5kv";
    case SupplyKind::Ac:
      break;
  }
  return "en50367_ac";
}
}  // namespace wirewave

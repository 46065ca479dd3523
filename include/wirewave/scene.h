#pragma once
// SceneDesc: the parsed, validated scene in SI units, with the source location of every key.
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "wirewave/criteria.h"
#include "wirewave/error.h"

namespace wirewave {

/// catenary.kind: a messenger with droppers, the same with stitch wires at the supports, or a
/// contact wire alone.
enum class CatenaryKind { Simple, Stitched, SingleWire };
/// pantograph[].kind: the paper's lumped-mass chain, or its constant lifting force.
enum class PantographKind { Lumped, ConstantForce };
/// run.model: the catenary model.
enum class ModelKind { Stiffness, StringModal, Fe };
/// run.integrator: the paper's eq. (13), or Newmark's average-acceleration rule.
enum class IntegratorKind { CentralDifference, Newmark };
/// Electrification of the line: it chooses the default criteria set.
enum class SupplyKind { Ac, Dc3kV, Dc1500V };
/// What random installation errors are drawn from: a normal, or a uniform of the same sd.
enum class ErrorDistribution { Normal, Uniform };
/// How form-finding treats the contact wire at a steady arm: held at its design height there (the
/// arm carries a share of the wire's weight), free (the droppers carry all of it, the arm is
/// installed unloaded at the height the wire takes), or lever (the hinged arm's geometry gives its
/// vertical force, docs/steady-arm.md).
enum class SupportCondition { Held, Free, Lever };
/// The perspective view's camera: behind the pantograph looking along the line (chase), circling
/// its head (orbit), flying past the train beside the line from ahead to behind over the run
/// (flyby), or close to its head looking at the contact (closeup).
enum class CameraPath { Chase, Orbit, Flyby, Closeup };

/// The scene-file name of a kind ("simple", "constant_force", "string_modal", "newmark", ...).
const char* name_of(CatenaryKind kind);
const char* name_of(PantographKind kind);
const char* name_of(ModelKind kind);
const char* name_of(IntegratorKind kind);
const char* name_of(SupplyKind kind);
const char* name_of(ErrorDistribution kind);
const char* name_of(SupportCondition condition);
const char* name_of(CameraPath camera);
/// The shipped criteria set a supply chooses when the scene names none.
const char* default_criteria_of(SupplyKind kind);

/// One wire (contact, messenger or stitch) as a tensioned beam.
struct WireDesc {
  double tension_N = 0.0;              ///< axial tension [N]
  double mass_per_length_kg_m = 0.0;   ///< [kg/m]
  double bending_stiffness_Nm2 = 0.0;  ///< EI [N m^2]
  double length_m = 0.0;               ///< stitch wire only: length centred on each support [m]
};

/// Droppers: same positions in every span.
struct DropperDesc {
  std::vector<double> positions_m;       ///< from the span's first support, strictly increasing [m]
  double stiffness_N_m = 1.0e5;          ///< axial stiffness in tension [N/m]
  double mass_kg = 0.0;                  ///< dropper's own mass, split to its ends [kg]
  double contact_clamp_mass_kg = 0.0;    ///< [kg]
  double messenger_clamp_mass_kg = 0.0;  ///< [kg]
  double clamp_width_m = 0.0;            ///< string_modal: dropper force spread (the paper's l_T) [m]
};

/// Interior supports (the end supports anchor both wires).
struct SupportDesc {
  double steady_arm_mass_kg = 0.0;                         ///< [kg]
  double steady_arm_stiffness_N_m = 0.0;                   ///< vertical spring on the contact wire [N/m]
  double messenger_support_stiffness_N_m = 5.0e5;          ///< vertical spring on the messenger [N/m]
  SupportCondition form_finding = SupportCondition::Held;  ///< the contact wire at the arm in form-finding
  /// The hinged steady arm's geometry (0 length: none, the spring above is the arm): its length
  /// from hinge to wire, its angle below the horizontal as installed, and the contact wire's
  /// stagger (registration offset, alternating side at successive supports).
  double steady_arm_length_m = 0.0;
  double steady_arm_angle_deg = 0.0;
  double stagger_m = 0.3;
};

/// Hard spots on the contact wire: section insulators, splices, clamps, registration fittings,
/// each a point mass and optionally a vertical spring to ground at a position along the line.
struct HardSpotsDesc {
  std::vector<double> positions_m;      ///< along the line, strictly increasing [m]
  std::vector<double> masses_kg;        ///< one per position [kg]
  std::vector<double> stiffnesses_N_m;  ///< empty (none), or one per position [N/m]
};

/// Worn stretches of the contact wire. Each keeps a share of its cross-section, so its mass per
/// length scales with that share and its bending stiffness with the share squared ([A]: the
/// section keeps its shape); its tension is unchanged (the tensioning device holds it).
struct WearDesc {
  std::vector<double> starts_m, ends_m;   ///< along the line, in order, not overlapping [m]
  std::vector<double> section_fractions;  ///< the share of the cross-section left, (0, 1]
  /// The share left at x: the stretch's that holds x, else 1.
  double fraction_at(double x_m) const {
    for (std::size_t i = 0; i < starts_m.size() && i < ends_m.size() && i < section_fractions.size(); ++i)
      if (x_m >= starts_m[i] && x_m <= ends_m[i]) return section_fractions[i];
    return 1.0;
  }
};

/// Dropper length errors of the line as built: each dropper is cut to its form-found length plus
/// its error (positive: longer, the contact wire hangs lower there), and the static equilibrium
/// of the whole line is solved again with those lengths.
struct DropperErrorsDesc {
  std::vector<double> lengths_m;  ///< one per dropper of the line, in line order; empty: none or random [m]
  double sd_m = 0.0;              ///< random errors' standard deviation (0: none) [m]
  ErrorDistribution distribution = ErrorDistribution::Normal;
  int seed = 1;  ///< random errors: the same seed gives the same errors
  /// Whether any dropper is cut off its form-found length.
  bool any() const { return listed() || sd_m > 0.0; }
  /// Whether the list sets any dropper off its length.
  bool listed() const {
    for (double e : lengths_m)
      if (e != 0.0) return true;
    return false;
  }
  /// The key a problem of the errors is located at: the list when it has errors, else sd_m.
  const char* key() const { return listed() ? "catenary.dropper_errors.lengths_m" : "catenary.dropper_errors.sd_m"; }
};

/// Contact-wire height deviations of the line as built: the height the installers set at every
/// dropper and steady arm is the design height plus the deviation there, and form-finding finds
/// the dropper lengths that hold the wire at those heights (between them the wire takes its
/// static shape). From a measured or chosen profile, or random in a band of wavelengths.
struct HeightDeviationDesc {
  std::string profile_csv;                   ///< a CSV of position_m, deviation_m (read with the scene), or ""
  std::vector<double> profile_positions_m;   ///< the profile as read: strictly increasing [m]
  std::vector<double> profile_deviations_m;  ///< upwards positive, one per position [m]
  double sd_m = 0.0;                         ///< random profile's standard deviation (0: none) [m]
  double shortest_wavelength_m = 30.0;       ///< random profile's band [m]
  double longest_wavelength_m = 300.0;       ///< [m]
  int seed = 1;                              ///< random profile: the same seed gives the same profile
  /// Whether the wire is set off its design height anywhere.
  bool any() const {
    for (double h : profile_deviations_m)
      if (h != 0.0) return true;
    return sd_m > 0.0;
  }
  /// The key a problem of the deviations is located at: the profile when there is one, else sd_m.
  const char* key() const {
    return profile_csv.empty() ? "catenary.height_deviation.sd_m" : "catenary.height_deviation.profile_csv";
  }
  /// The random profile's harmonics of a line of length line_m: the whole n whose wavelength
  /// line_m / n lies in the band, first to last (none: last < first).
  std::pair<int, int> harmonics(double line_m) const {
    const int first = std::max(1, static_cast<int>(std::ceil(line_m / longest_wavelength_m - 1e-9)));
    return {first, static_cast<int>(std::floor(line_m / shortest_wavelength_m + 1e-9))};
  }
};

/// The largest contact-wire gradient and change of gradient from span to span at a speed, and
/// where the limits come from.
struct GradientLimits {
  double gradient = 0, change = 0;
  std::string source;
};
GradientLimits contact_wire_gradient_limits(double speed_kmh);

/// Overlaps between tension sections: where the line passes from one section's wires to the
/// next one's (docs/lines.md). Overlap k spans the supports start_spans[k] .. start_spans[k] +
/// span_count; section k's contact wire is working up to the middle span and rises from there,
/// section k + 1's descends to working height there; each anchors one span beyond the overlap,
/// out of the pantograph's path.
struct OverlapsDesc {
  std::vector<double> start_spans;  ///< the first span of each overlap (whole numbers, increasing); empty: one section
  int span_count = 3;               ///< spans in each overlap (odd: the wires cross in the middle one)
  double raise_m = 0.2;             ///< the rise per span of the wire leaving working height [m] ([A])
  /// Each section's own contact wire and messenger: tension [N], mass per length [kg/m] and
  /// bending stiffness [N m^2], one per section (empty: every section the catenary's)
  std::vector<double> contact_wire_tensions_N, messenger_wire_tensions_N;
  std::vector<double> contact_wire_masses_kg_m, messenger_wire_masses_kg_m;
  std::vector<double> contact_wire_bending_stiffnesses_Nm2, messenger_wire_bending_stiffnesses_Nm2;
  bool any() const { return !start_spans.empty(); }
};

/// The per-section lists of OverlapsDesc, each with its scene key and the wire property it sets:
/// the one table of them (spec, validation, section_catenary).
struct SectionWireList {
  const char* key;                          ///< scene key
  std::vector<double> OverlapsDesc::*list;  ///< the list
  bool contact;                             ///< the contact wire's (else the messenger's)
  double WireDesc::*property;               ///< what it sets
  const char* values;                       ///< what its values are, in a message ("tensions")
};
inline const SectionWireList kSectionWireLists[] = {
    {"catenary.overlaps.contact_wire_tensions_N", &OverlapsDesc::contact_wire_tensions_N, true, &WireDesc::tension_N,
     "tensions"},
    {"catenary.overlaps.messenger_wire_tensions_N", &OverlapsDesc::messenger_wire_tensions_N, false,
     &WireDesc::tension_N, "tensions"},
    {"catenary.overlaps.contact_wire_masses_kg_m", &OverlapsDesc::contact_wire_masses_kg_m, true,
     &WireDesc::mass_per_length_kg_m, "masses"},
    {"catenary.overlaps.messenger_wire_masses_kg_m", &OverlapsDesc::messenger_wire_masses_kg_m, false,
     &WireDesc::mass_per_length_kg_m, "masses"},
    {"catenary.overlaps.contact_wire_bending_stiffnesses_Nm2", &OverlapsDesc::contact_wire_bending_stiffnesses_Nm2,
     true, &WireDesc::bending_stiffness_Nm2, "bending stiffnesses"},
    {"catenary.overlaps.messenger_wire_bending_stiffnesses_Nm2", &OverlapsDesc::messenger_wire_bending_stiffnesses_Nm2,
     false, &WireDesc::bending_stiffness_Nm2, "bending stiffnesses"},
};

/// A tension section of the line: its supports (line indices, the first and last its anchors), the
/// stretch where the pantograph can reach its contact wire, and its own catenary: the line's
/// spans from its first to its last support, with the overlaps' heights added to the design heights.
struct TensionSection {
  int first_support = 0, last_support = 0;
  int overlap_before = -1, overlap_after = -1;  ///< the overlaps it arrives from and leaves in (-1: a line end)
  double start_m = 0;                           ///< its first support's position along the line [m]
  double reach_from_m = 0, reach_to_m = 0;      ///< its contact wire within the head's reach [m]
  double owns_from_m = 0, owns_to_m = 0;        ///< the stretch it is the line's running wire (split mid-overlap) [m]
};

/// The section whose contact wire is the running one at x: the first whose stretch ends after x
/// (the crossing itself the next section's), the last beyond the line.
std::size_t running_section(const std::vector<TensionSection>& sections, double x_m);

/// The overhead line.
struct CatenaryDesc {
  CatenaryKind kind = CatenaryKind::Simple;
  int span_count = 10;
  double span_length_m = 60.0;         ///< every span's, or the span the dropper layout is drawn for
  std::vector<double> span_lengths_m;  ///< each span's own length, when they differ (empty: span_length_m)
  /// The contact wire's design height at each support above its nominal height, span_count + 1
  /// values (empty: all at the nominal height) [m]; the messenger follows it.
  std::vector<double> support_heights_m;
  double encumbrance_m = 1.2;  ///< messenger height above the contact wire at supports [m]
  double presag_m = 0.0;       ///< target mid-span sag of the contact wire [m]
  WireDesc contact_wire;
  WireDesc messenger_wire;  ///< unused for single_wire
  WireDesc stitch_wire;     ///< only for stitched
  DropperDesc droppers;     ///< unused for single_wire
  SupportDesc supports;
  HardSpotsDesc hard_spots;              ///< none by default
  WearDesc wear;                         ///< none by default
  DropperErrorsDesc dropper_errors;      ///< none by default
  HeightDeviationDesc height_deviation;  ///< none by default
  OverlapsDesc overlaps;                 ///< none by default: a line of one tension section
  SupplyKind supply = SupplyKind::Ac;    ///< electrification (chooses the default criteria set)
  double rayleigh_alpha_1_s = 0.0;       ///< C = alpha M + beta K [1/s]
  double rayleigh_beta_s = 0.0;          ///< [s]

  /// Span j's length [m]: span_lengths_m[j] when given, else span_length_m.
  double span_length(int j) const {
    return span_lengths_m.empty() ? span_length_m : span_lengths_m[static_cast<std::size_t>(j)];
  }
  /// Whether every span is span_length_m long (the dropper layout's span, unstretched).
  bool uniform_spans() const;
  /// The supports' positions from the line's start, span_count + 1 of them [m].
  std::vector<double> support_positions_m() const;
  /// The span holding x (the first or the last beyond the line's ends): its index, start and length.
  struct SpanAt {
    int index = 0;
    double start_m = 0, length_m = 0;
  };
  SpanAt span_at(double x_m) const;
  /// Dropper d of span j from the span's first support [m]: the layout droppers.positions_m,
  /// drawn for span_length_m, stretched to the span's own length.
  double dropper_position_m(int span, std::size_t d) const {
    const double l = span_length(span);
    return l == span_length_m ? droppers.positions_m[d] : droppers.positions_m[d] * l / span_length_m;
  }
  /// Total length of the line, the sum of its spans [m].
  double line_length_m() const;
  /// The mean span: span_length_m, or the line's length over its spans when they differ [m].
  double mean_span_m() const { return uniform_spans() ? span_length_m : line_length_m() / span_count; }
  /// The contact wire's design height above its nominal height at x, straight between the
  /// supports' heights (0 without them) [m].
  double design_height_m(double x_m) const;
  /// The line's tension sections in order (one, the whole line, without overlaps).
  std::vector<TensionSection> tension_sections() const;
  /// Section k's own catenary: its spans and support heights (its anchors' too); start_m shifts it.
  CatenaryDesc section_catenary(const TensionSection& section) const;
  /// Overlap k's first support index, and the support its wires cross above the middle of (the
  /// middle span's first).
  int overlap_start(std::size_t k) const { return static_cast<int>(overlaps.start_spans[k]); }
  /// Whether the line as built differs from the design in its statics (dropper length errors or
  /// height deviations): its static profile is then found twice, as designed and as built.
  bool as_built_differs() const { return dropper_errors.any() || height_deviation.any(); }

  /// The hinged steady arm (docs/steady-arm.md), when its length is given: the radial pull-off
  /// force H of the zigzag wire at an interior support (the plan-view change of the wire's
  /// direction times its tension) [N], the arm's vertical force at the wire as installed,
  /// H tan(angle) [N], and its vertical stiffness for a small rotation, H / (l cos^3(angle)) [N/m].
  bool steady_arm_lever() const { return supports.steady_arm_length_m > 0.0; }
  double steady_arm_pull_off_N() const;
  double steady_arm_lever_force_N() const;
  /// The steady arm's vertical spring on the contact wire: the lever's, or steady_arm_stiffness_N_m [N/m].
  double steady_arm_vertical_stiffness_N_m() const;
};

/// One pantograph; the first in a scene is the leading one.
struct PantographDesc {
  std::string name;
  std::string model;        ///< a library pantograph (a shipped name or a file), or "" for none
  std::string model_title;  ///< that file's title, as read
  std::string model_file;   ///< that file's path, as read (its keys are located there)
  PantographKind kind = PantographKind::Lumped;
  double offset_m = 0.0;                            ///< distance behind the leading pantograph [m]
  double static_force_N = 120.0;                    ///< F0 on the lowest mass (constant_force: the force) [N]
  double head_width_m = 0.0;                        ///< string_modal: contact force spread (the paper's l_F) [m]
  std::vector<double> masses_kg;                    ///< m1 = head first
  std::vector<double> stiffnesses_N_m;              ///< k_i joins mass i to i+1; the last joins the roof
  std::vector<double> dampings_Ns_m;                ///< c_i, same layout as k_i
  std::vector<double> aero_force_N{0.0, 0.0, 0.0};  ///< c0 + c1 v + c2 v^2 (v in km/h) on the head [N]
  /// End stops on element i's travel from its static working position, up and down [m]; 0 or an
  /// empty list: no stop.
  std::vector<double> end_stop_gaps_up_m, end_stop_gaps_down_m;
  double end_stop_stiffness_N_m = 1e6;  ///< a closed stop's spring [N/m]
  std::vector<double> friction_N;       ///< Coulomb friction force across element i [N]; empty: none
  /// Collector strips on the head: 1, or 2 (then mass 1 with its k_1, c_1 is each strip on its own
  /// suspension to mass 2, the head frame), the second strip_spacing_m behind the first.
  int strips = 1;
  double strip_spacing_m = 0.4;

  /// Whether the chain has an end stop or a friction element (a nonlinear chain).
  bool nonlinear() const {
    auto any = [](const std::vector<double>& v) {
      for (double x : v)
        if (x != 0.0) return true;
      return false;
    };
    return any(end_stop_gaps_up_m) || any(end_stop_gaps_down_m) || any(friction_N);
  }
};

/// How to run.
struct RunDesc {
  ModelKind model = ModelKind::Stiffness;
  std::optional<IntegratorKind> integrator;  ///< none: the model's default
  double speed_kmh = 250.0;
  double start_m = 0.0;            ///< leading-pantograph position at t = 0 [m]
  double end_m = 0.0;              ///< leading-pantograph position at the end [m]
  double time_step_s = 0.0;        ///< 0: the model's safe default [s]
  double element_length_m = 0.25;  ///< mesh size of the static (and fe) wire model [m]
  int modes = 300;                 ///< string_modal only
  double moving_window_s = 0.0;    ///< fe: the moving window's reach, as a wave's time to run it [s]; 0: whole line

  /// Train speed in m/s.
  double speed_m_s() const { return speed_kmh / 3.6; }
};

/// The least reach of the fe model's moving window, run.moving_window_s [A]: on the shipped
/// three-section lines 6 s moved a statistic by more than 1 % against the whole line, 7 s by at
/// most 0.06 % (docs/lines.md).
inline constexpr double kLeastMovingWindow_s = 7.0;

/// What to evaluate.
struct AnalysisDesc {
  double window_start_m = 0.0;                           ///< evaluation section start [m]
  double window_end_m = 0.0;                             ///< evaluation section end [m]
  double lowpass_hz = 20.0;                              ///< contact-force low-pass cut-off [Hz]
  std::vector<double> band_edges_hz = {0.0, 5.0, 20.0};  ///< frequency bands of the force sd [Hz]
  double arcing_min_duration_s = 0.005;                  ///< shortest contact loss counted as an arc [s]
  double design_uplift_m = 0.0;                          ///< designed steady-arm uplift space [m]; 0: not given
  std::string criteria;  ///< criteria set as given: a shipped name, a path, or "" (the supply's)

  /// Whether x lies in the evaluation window, the one test: closed, with 1 nm of slack for
  /// positions computed as start + v t.
  bool in_window(double x_m) const { return x_m >= window_start_m - 1e-9 && x_m <= window_end_m + 1e-9; }
};

/// How to draw (used by the renderer).
struct RenderDesc {
  int width_px = 1280;
  int height_px = 720;
  int fps = 30;
  double vertical_exaggeration = 50.0;
  CameraPath camera = CameraPath::Chase;  ///< the perspective view's camera
};

/// A whole scene, SI units, defaults filled, cross-checked.
struct SceneDesc {
  int schema_version = 1;
  std::string name;
  std::string description;
  std::string source_path;  ///< the file it was read from
  CatenaryDesc catenary;
  std::vector<PantographDesc> pantographs;
  double contact_stiffness_N_m = 50000.0;
  RunDesc run;
  AnalysisDesc analysis;
  RenderDesc render;
  /// The criteria set the verdict uses: analysis.criteria read, or the default set of catenary.supply.
  CriteriaSet criteria;
  /// Provenance mark and source per dotted key, from the scene's [provenance] table.
  std::map<std::string, std::string> provenance;
  /// Where each key given in the file or by --set came from (dotted key -> location).
  std::map<std::string, SourceLoc> locations;
  /// Where each table of the file begins ("run", "catenary.droppers", "pantograph[1]" -> location), so
  /// that a problem of a key left to its default points at the table that would hold it.
  std::map<std::string, SourceLoc> table_locations;
  /// Keys whose value is the default (not given in the file or by --set).
  std::vector<std::string> defaulted_keys;
  /// Every key's value as TOML text, as read or defaulted (for reports), dotted key -> text.
  std::map<std::string, std::string> value_text;
  /// Set by the loader (load_scene, finish_scene): a fingerprint of every key's value, so that
  /// build_model() can tell a validated scene from one built or changed in code (0: never validated).
  unsigned long long validated_fingerprint = 0;
};

/// A command-line override "KEY=VALUE" (VALUE in TOML syntax).
struct Override {
  std::string key;
  std::string value;
  std::string error;  ///< non-empty if the argument was not of the form KEY=VALUE
};

/// Parse an override argument "KEY=VALUE" (a malformed one carries its error, reported on load).
Override parse_override(const std::string& text);

/// Read, override, validate and fill a scene. Throws SceneError with every problem found.
SceneDesc load_scene(const std::string& path, const std::vector<Override>& overrides = {});

/// The same from TOML text (path is used for messages only).
SceneDesc load_scene_text(const std::string& text, const std::string& path,
                          const std::vector<Override>& overrides = {});

/// Validate and complete a scene built in code exactly as the loader does a file: it is written
/// as TOML (a key at its default left out; a derived key -- name, run.start_m, run.end_m, the
/// window, pantograph names -- left out, to be derived again, while it holds SceneDesc's initial
/// value or, in a loaded scene, the value the loader derived) and loaded, so the checks, messages
/// (located at `origin`:LINE of that text) and defaults are the file's.
/// Throws SceneError. build_model() takes only a scene that came from here or from load_scene.
SceneDesc finish_scene(const SceneDesc& scene, const std::string& origin = "(scene built in code)");

/// A string quoted for JSON and TOML alike (the one escaper of both): " \ newline, return and tab
/// escaped, every other control character (DEL included), < > and & as \u00XX, so the text is
/// valid in either and safe inside HTML.
std::string quoted_string(const std::string& text);

/// The scene as the TOML text finish_scene loads (keys at their default left out).
std::string scene_text(const SceneDesc& scene);

/// True if the scene came from the loader and no key's value changed since.
bool is_finished(const SceneDesc& scene);

/// A pantograph of the library (pantographs/ in the shipped data): its name (the file's stem),
/// file and title, and its values as a scene reads them.
struct LibraryPantograph {
  std::string name, path, title, description;
  PantographDesc desc;
  std::map<std::string, std::string> provenance;  ///< per pantograph key ("masses_kg")
};

/// Whether a pantograph[].model value is a file's path (it has a '/' or ends in .toml), not a
/// shipped name.
inline bool is_pantograph_path(const std::string& model) {
  return model.find('/') != std::string::npos || (model.size() > 5 && model.compare(model.size() - 5, 5, ".toml") == 0);
}

/// One library pantograph: a shipped name, or a pantograph file's path; validated as a scene
/// that uses it would be (throws SceneError, located in the file).
LibraryPantograph load_library_pantograph(const std::string& name_or_path);

/// The shipped library pantographs, by name (throws SceneError for a shipped file with problems).
std::vector<LibraryPantograph> shipped_pantographs();

/// Markdown reference of every scene key, generated from the spec table.
std::string scene_reference_markdown();

}  // namespace wirewave

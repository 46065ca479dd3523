#pragma once
// The one spec table of scene keys: it validates, fills defaults and generates the reference doc.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wirewave/scene.h"

namespace wirewave::spec {

/// Largest scene file read, in bytes: 4 MiB, some 900 times the largest shipped scene (4.7 KB), so
/// no real scene comes near it, and whatever the parser and the messages cost per byte stays bounded.
constexpr std::size_t kMaxSceneBytes = std::size_t{4} << 20;

/// Deepest nesting of a scene: table-header parts, dotted-key parts, arrays and inline tables, each
/// counted once along a path. A real scene needs 5 (`[provenance]` and a three-part key, or
/// `[[pantograph]]` and an array); 16 leaves room and keeps every recursion over the tree shallow.
constexpr int kMaxNesting = 16;

/// Longest name (scene, pantograph), in bytes: a title, not a document (the longest shipped: 59).
constexpr std::size_t kMaxNameBytes = 256;

/// Longest free text (description, provenance source), in bytes: a paragraph (the longest shipped: 205).
constexpr std::size_t kMaxTextBytes = 4096;

/// Most pantographs in a scene: a train raises 1 to 4; a scene of 250 000 empty [[pantograph]] tables
/// (4 MB) took 20 s and 480 MB to refuse, key by key.
constexpr std::size_t kMaxPantographs = 64;

/// Most problems listed for one scene: a real scene has about 60 keys, so this many means a generated or
/// hostile file, whose every line would otherwise print a message (the rest are counted in one last line).
constexpr std::size_t kMaxProblems = 1000;

/// Text from a scene or the command line made safe to echo in a one-line message: control characters
/// (C0, DEL, C1) and bytes that are not UTF-8 are escaped visibly (\n, \t, \x1b, \u009b), and past
/// max_chars characters the rest is cut, ending "... (N bytes)".
std::string echo(std::string_view text, std::size_t max_chars = 60);

/// The TOML value types a scene key can have.
enum class ValueType { Float, Int, String, FloatArray };

/// A key's value after type checking (only the member matching the type is used).
struct Value {
  double number = 0.0;
  std::string text;
  std::vector<double> array;
};

/// One scene key: name, type, unit, range, default, documentation, and where it goes.
struct KeySpec {
  std::string key;  ///< dotted; per-pantograph keys start with "pantograph[]."
  ValueType type = ValueType::Float;
  std::string unit;     ///< SI unit as written in docs ("N/m"), "" for none
  double min = -1e300;  ///< smallest allowed number (each element for arrays)
  double max = 1e300;   ///< largest allowed number
  bool min_exclusive = false;
  bool max_exclusive = false;
  std::vector<std::string> choices;      ///< allowed strings (String keys), empty: any
  std::optional<Value> default_value;    ///< used when absent; none: required or derived
  std::string default_note;              ///< a derived default, described (e.g. "last support")
  std::string gate_key;                  ///< key whose value decides whether this key applies
  std::vector<std::string> gate_values;  ///< values of gate_key for which this key applies
  bool required_when_gated = false;      ///< must be given when its gate applies
  std::size_t array_min_size = 0;        ///< FloatArray: minimum number of elements
  std::size_t array_max_size = 1000000;  ///< FloatArray: maximum number of elements
  std::size_t max_bytes = 0;             ///< String keys without choices: longest value in bytes, 0: any
  std::string doc;                       ///< one line for the reference
  /// Store the value; index is the pantograph number for per-pantograph keys.
  std::function<void(SceneDesc&, int index, const Value&)> set;
  /// Read the value back (the same field `set` writes).
  std::function<Value(const SceneDesc&, int index)> get;
};

/// Every scene key, in reference order.
const std::vector<KeySpec>& keys();

/// The spec of a normalized key ("pantograph[]." form), or nullptr.
const KeySpec* find(const std::string& normalized_key);

/// "pantograph[3].masses_kg" -> "pantograph[].masses_kg"; other keys unchanged.
std::string normalize(const std::string& key, int* index = nullptr);

/// Length of the longest key of the table (per-pantograph keys in their "pantograph[]." form).
std::size_t longest_key();

/// The known key closest to an unknown one, or "" if none is close (none for a name over twice the longest).
std::string closest_key(const std::string& normalized_key);

/// The known table closest to an unknown one, or "" if none is close (none for a name over twice the longest key).
std::string closest_section(const std::string& normalized_table);

/// The allowed value of a String key closest to a wrong one ("stiched" -> "stitched"), or "" if
/// none is close (at most a third of the shorter one's length edited, at least one edit allowed).
std::string closest_choice(const KeySpec& k, const std::string& value);

/// Human-readable range of a key, e.g. "> 0 N", "one of stiffness", "2 to 10 values".
std::string describe_allowed(const KeySpec& k);

/// A float as the shortest TOML text that reads back to the same double, with a '.' or an exponent
/// so that TOML reads a float: fixed notation from 1e-4 to 1e16 (5.8, 6.0, 500000.0, 0.0005), an
/// exponent outside (1e-07).
std::string float_text(double x);

/// A value as TOML text, the one way a value is printed (the reference's defaults, run.toml, the
/// report's scene table, a study's values): exact (it reads back to the same value), as short as
/// that allows, floats with a '.' or an exponent (6.0, not 6).
std::string value_text(const KeySpec& k, const Value& v);

}  // namespace wirewave::spec

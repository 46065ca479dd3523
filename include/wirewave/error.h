#pragma once
// Typed errors thrown by the library; the CLI turns them into messages and exit codes.
#include <stdexcept>
#include <string>
#include <vector>

namespace wirewave {

/// Where a value came from: a file position, or a command-line override.
struct SourceLoc {
  std::string file;  ///< scene path, or "--set" for command-line overrides
  int line = 0;      ///< 1-based line, 0 when unknown
  int column = 0;    ///< 1-based column, 0 when unknown

  /// "FILE:LINE:COL" (or just "--set" / "FILE" when there is no position).
  std::string str() const;
};

/// One problem in a scene: where, which key, what is wrong and what is allowed.
struct SceneProblem {
  SourceLoc loc;
  std::string key;           ///< dotted key, e.g. "pantograph[1].offset_m"
  std::string message;       ///< what is wrong, ending with what is allowed in parentheses
  bool consistency = false;  ///< found by the cross-checks of values that are each valid

  /// "FILE:LINE:COL: error: KEY: message", the format of every scene error.
  std::string str() const;
};

/// A scene that cannot be run; carries every problem found, not just the first (exit code 2).
class SceneError : public std::runtime_error {
 public:
  explicit SceneError(std::vector<SceneProblem> problems);
  const std::vector<SceneProblem>& problems() const { return problems_; }

 private:
  std::vector<SceneProblem> problems_;
};

/// A SceneError of one problem.
SceneError scene_error(const SourceLoc& loc, const std::string& key, const std::string& message);

/// A run that failed while computing: divergence, NaN, singular system (exit code 1).
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace wirewave

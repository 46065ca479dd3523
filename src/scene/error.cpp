// The typed errors of include/wirewave/error.h: a located problem, its one-line text, and the
// exception that carries every problem of a scene.
#include "wirewave/error.h"

#include <sstream>

#include "spec.h"

namespace wirewave {

std::string SourceLoc::str() const {
  std::ostringstream o;
  o << file;
  if (line > 0) o << ':' << line << ':' << column;
  return o.str();
}

// one line whatever the parts hold: control characters escaped, nothing cut
std::string SceneProblem::str() const {
  return spec::echo(loc.str() + ": error: " + key + ": " + message, std::string::npos);
}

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

}  // namespace wirewave

#pragma once
// Output folders that wirewave owns. Every writing command puts its files into a fresh temporary
// sibling folder and renames it into place at the end, so a failed or interrupted run leaves the
// previous result as it was. A folder wirewave wrote carries a manifest (.wirewave-manifest) of
// every file and folder in it with its size and modification time; an existing folder is
// replaced only while it is such a folder and holds exactly those entries, unchanged. Nothing
// else (a user's folder, a file, the working folder or a parent of it, the home folder, a
// folder holding the run's inputs) is ever replaced or removed.
#include <functional>
#include <string>
#include <vector>

namespace wirewave {

/// Name of the manifest file in every folder wirewave writes.
inline constexpr const char* kManifestName = ".wirewave-manifest";

/// Throw SceneError (exit 2, located at `option`, e.g. "--output") when `dir` may not be written
/// or replaced: empty, `/`, the home or working folder or a parent of either, a parent of (or the
/// same as) one of `inputs` (scene files, folders read), an existing file or symbolic link, an
/// existing non-empty folder without a manifest, or one whose entries differ from its manifest.
/// The message says why and what to do. Nothing is touched.
void check_output_dir(const std::string& dir, const std::vector<std::string>& inputs = {},
                      const std::string& option = "--output");

/// Write files into `dir` all-or-nothing: check it (check_output_dir, before `fill` runs),
/// `fill(tmp_dir)` writes into a fresh temporary sibling folder, its manifest is written, and the
/// folder is swapped into place under a lock on the parent folder (concurrent writers to the same
/// `dir` are serialised: the last one wins, whole). On an exception in `fill`, SIGINT/SIGTERM
/// (wirewave/interrupt.h) or a failed rename, the temporary folder is removed and an existing
/// `dir` is left as it was. Temporary folders of wirewave processes that died are removed.
void write_dir_atomically(const std::string& dir, const std::function<void(const std::string&)>& fill,
                          const std::vector<std::string>& inputs = {}, const std::string& option = "--output");

}  // namespace wirewave

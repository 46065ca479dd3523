// Output folders wirewave owns: refusal rules, the manifest, and the locked all-or-nothing swap.
#include "wirewave/output_folder.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "wirewave/error.h"
#include "wirewave/interrupt.h"

namespace wirewave {

namespace fs = std::filesystem;

namespace {

constexpr const char* kManifestHeader = "wirewave-manifest 1";
constexpr const char* kIncompleteName = ".wirewave-incomplete";

// a path for a message: quoted, control characters escaped, long ones shortened
std::string shown(const fs::path& p) {
  const std::string s = p.string();
  std::string o = "'";
  for (unsigned char c : s.substr(0, 240)) {
    if (c < 0x20 || c == 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", c);
      o += b;
    } else {
      o += static_cast<char>(c);
    }
  }
  if (s.size() > 240) o += "...";
  return o + "'";
}

SceneError refused(const std::string& option, const std::string& message) {
  return scene_error({option, 0, 0}, option, message);
}

// absolute, with the symbolic links of its existing part resolved, without a trailing slash
fs::path resolved(const fs::path& p) {
  std::error_code ec;
  fs::path r = fs::weakly_canonical(fs::absolute(p), ec);
  if (ec) r = fs::absolute(p).lexically_normal();
  if (r.filename().empty() && r.has_parent_path() && r != r.root_path()) r = r.parent_path();
  return r;
}

// `inner` is `outer` or below it (both resolved)
bool is_within(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

// one entry of a folder as the manifest records it
struct Entry {
  char kind = 'f';               // 'f' file, 'd' folder, 'l' symbolic link or other
  unsigned long long size = 0;   // bytes (files)
  long long mtime_ns = 0;        // modification time (files)
  unsigned long long inode = 0;  // files: a copy or `sed -i` makes a new one
  long long ctime_ns = 0;        // files: status change time, which no user can set back
  bool operator==(const Entry& o) const {
    return kind == o.kind && size == o.size && mtime_ns == o.mtime_ns && inode == o.inode && ctime_ns == o.ctime_ns;
  }
};

bool lstat_entry(const fs::path& p, Entry& e) {
  struct stat st {};
  if (::lstat(p.c_str(), &st) != 0) return false;
  e.kind = S_ISREG(st.st_mode) ? 'f' : S_ISDIR(st.st_mode) ? 'd' : 'l';
  e.size = e.kind == 'f' ? static_cast<unsigned long long>(st.st_size) : 0;
  e.mtime_ns = e.kind == 'f' ? static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec : 0;
  e.inode = e.kind == 'f' ? static_cast<unsigned long long>(st.st_ino) : 0;
  e.ctime_ns = e.kind == 'f' ? static_cast<long long>(st.st_ctim.tv_sec) * 1000000000LL + st.st_ctim.tv_nsec : 0;
  return true;
}

// every entry below `root` (relative paths, symbolic links not followed), without the manifest
std::map<std::string, Entry> list_entries(const fs::path& root) {
  std::map<std::string, Entry> out;
  for (auto it = fs::recursive_directory_iterator(root, fs::directory_options::none);
       it != fs::recursive_directory_iterator(); ++it) {
    const std::string rel = it->path().lexically_relative(root).string();
    if (rel == kManifestName) continue;
    Entry e;
    if (lstat_entry(it->path(), e)) out[rel] = e;
  }
  return out;
}

std::string manifest_text(const std::map<std::string, Entry>& entries) {
  std::ostringstream o;
  o << kManifestHeader << "\n"
    << "# Every entry wirewave wrote in this folder: kind (f file, d folder), size, modification time [ns],\n"
    << "# inode, status change time [ns], path.\n"
    << "# wirewave replaces this folder only while it holds these entries alone, unchanged.\n";
  for (const auto& [path, e] : entries)
    o << e.kind << ' ' << e.size << ' ' << e.mtime_ns << ' ' << e.inode << ' ' << e.ctime_ns << ' ' << path << "\n";
  return o.str();
}

// the manifest of a folder; false when it has none or it is not wirewave's
bool read_manifest(const fs::path& dir, std::map<std::string, Entry>& entries) {
  std::ifstream in(dir / kManifestName, std::ios::binary);
  std::string line;
  if (!in || !std::getline(in, line) || line != kManifestHeader) return false;
  entries.clear();
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    Entry e;
    std::string path;
    ls >> e.kind >> e.size >> e.mtime_ns >> e.inode >> e.ctime_ns;
    ls.get();
    std::getline(ls, path);
    if (!ls.eof() && ls.fail()) return false;
    entries[path] = e;
  }
  return true;
}

// an existing target may be replaced: an empty folder, or a wirewave folder exactly as it wrote it
void check_existing(const fs::path& target, const std::string& option) {
  Entry self;
  if (!lstat_entry(target, self)) return;  // nothing there yet
  if (self.kind == 'l')
    throw refused(option, shown(target) +
                              " is a symbolic link or a special file: wirewave writes only real folders "
                              "(give the folder it points to, or a new folder)");
  if (self.kind == 'f')
    throw refused(option,
                  shown(target) + " is a file, not a folder: wirewave never replaces it (give a new folder name)");
  std::error_code ec;
  if (::access(target.c_str(), R_OK | W_OK | X_OK) != 0 || fs::is_empty(target, ec) || ec) {
    if (::access(target.c_str(), R_OK | W_OK | X_OK) != 0 || ec)
      throw refused(option, shown(target) + " cannot be read and replaced by this user (" +
                                std::string(std::strerror(errno)) + "): give another folder");
    return;
  }
  std::map<std::string, Entry> wrote;
  if (!read_manifest(target, wrote))
    throw refused(option, shown(target) + " exists and was not written by wirewave (it has no readable " +
                              kManifestName +
                              "): wirewave replaces only its own output folders (give a new or "
                              "empty folder)");
  std::vector<std::string> foreign, changed, locked;
  for (const auto& [path, e] : list_entries(target)) {
    const auto w = wrote.find(path);
    if (w == wrote.end() || w->second.kind != e.kind)
      foreign.push_back(path);
    else if (e.kind == 'f' && !(w->second == e))
      changed.push_back(path);
    else if (e.kind == 'd' && ::access((target / path).c_str(), W_OK | X_OK) != 0)
      locked.push_back(path);
  }
  auto some = [](const std::vector<std::string>& v) {
    std::string s;
    for (std::size_t i = 0; i < v.size() && i < 3; ++i) s += (i ? ", " : "") + shown(v[i]);
    return v.size() > 3 ? s + " and " + std::to_string(v.size() - 3) + " more" : s;
  };
  if (!foreign.empty())
    throw refused(option, shown(target) + " holds entries wirewave did not write (" + some(foreign) +
                              "): move them out or give another folder; wirewave never removes them");
  if (!locked.empty())
    throw refused(option, shown(target) + " holds folders this user cannot empty (" + some(locked) +
                              ", not writable): make them writable or give another folder");
  if (!changed.empty())
    throw refused(option, shown(target) + " holds files changed since wirewave wrote them (" + some(changed) +
                              "): copy them elsewhere or give another folder; wirewave never overwrites them");
}

// a wirewave folder exactly as its manifest says (for removing a set-aside or stale one)
bool matches_manifest(const fs::path& dir) {
  std::map<std::string, Entry> wrote;
  if (!read_manifest(dir, wrote)) return false;
  for (const auto& [path, e] : list_entries(dir)) {
    const auto w = wrote.find(path);
    if (w == wrote.end() || !(w->second == e)) return false;
  }
  return true;
}

// the folders wirewave itself leaves inside a folder it fills (the temporary folder of a nested
// writer that was killed, e.g. a study case stopped by its time limit): never part of an output
void remove_nested_leftovers(const fs::path& dir) {
  std::vector<fs::path> found;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (it->is_directory(ec) && !it->is_symlink(ec) && n.size() > 1 && n[0] == '.' &&
        (n.find(".wirewave-tmp-") != std::string::npos || n.find(".wirewave-old-") != std::string::npos)) {
      found.push_back(it->path());
      it.disable_recursion_pending();
    }
  }
  for (const auto& f : found) fs::remove_all(f, ec);
}

// the folder to write: the resolved parent and the name as given
fs::path target_of(const std::string& dir) {
  fs::path lex = fs::absolute(fs::path(dir)).lexically_normal();
  if (lex.filename().empty() && lex != lex.root_path()) lex = lex.parent_path();
  if (lex == lex.root_path()) return lex;
  return resolved(lex.parent_path()) / lex.filename();
}

// an exclusive lock on a folder (flock on its descriptor; no lock file is left behind)
class FolderLock {
 public:
  explicit FolderLock(const fs::path& dir) : fd_(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
    if (fd_ < 0)
      throw fs::filesystem_error("cannot open the folder to lock it", dir,
                                 std::error_code(errno, std::generic_category()));
    while (::flock(fd_, LOCK_EX) != 0) {
      if (errno != EINTR) break;
      check_interrupt();
    }
  }
  ~FolderLock() { ::close(fd_); }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_;
};

// temporary and set-aside folders of wirewave processes that died (killed hard) beside `target`
void remove_stale(const fs::path& parent, const std::string& name) {
  std::error_code ec;
  for (const auto& de : fs::directory_iterator(parent, ec)) {
    const std::string n = de.path().filename().string();
    for (const char* kind : {".wirewave-tmp-", ".wirewave-old-"}) {
      const std::string prefix = "." + name + kind;
      if (n.size() <= prefix.size() || n.compare(0, prefix.size(), prefix) != 0) continue;
      const std::string digits = n.substr(prefix.size());
      if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
      const pid_t pid = static_cast<pid_t>(std::atol(digits.c_str()));
      if (pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) continue;
      std::error_code rm;
      const fs::path target = parent / name;
      if (std::string(kind) == ".wirewave-old-") {
        // a previous output set aside by a run that died: it goes back where it was when nothing
        // took its place, and is removed only while it is exactly what wirewave wrote
        Entry e;
        if (!lstat_entry(target, e))
          fs::rename(de.path(), target, rm);
        else if (matches_manifest(de.path()))
          fs::remove_all(de.path(), rm);
      } else if (fs::exists(de.path() / kIncompleteName, rm) || fs::exists(de.path() / kManifestName, rm)) {
        // a temporary folder only while it carries wirewave's marker (being filled) or manifest
        // (filled, not yet swapped in): a folder of the user's that happens to have this name stays
        fs::remove_all(de.path(), rm);
      }
    }
  }
}

}  // namespace

void check_output_dir(const std::string& dir, const std::vector<std::string>& inputs, const std::string& option) {
  if (dir.empty()) throw refused(option, "empty folder name (give the folder to write, e.g. -o out)");
  // names the file system takes, with room for the hidden sibling ".NAME.wirewave-tmp-PID"
  if (dir.size() > 3000) throw refused(option, "a path of " + std::to_string(dir.size()) + " bytes (at most 3000)");
  if (fs::path(dir).lexically_normal().filename().string().size() > 200)
    throw refused(option,
                  "a folder name longer than 200 bytes (wirewave writes beside it under a longer "
                  "hidden name, and names end at 255 bytes)");
  std::error_code ec;
  const fs::path target = target_of(dir);
  const fs::path real = resolved(target);
  if (real == real.root_path())
    throw refused(option, shown(dir) + " is the root folder: wirewave never replaces it (give a new folder)");
  // the working folder, the home folder and the inputs are never inside what gets replaced
  if (is_within(resolved(fs::current_path()), real))
    throw refused(option, shown(dir) +
                              " is the working folder or a parent of it: wirewave never replaces it "
                              "(give a new subfolder, e.g. -o out)");
  if (const char* home = std::getenv("HOME"); home && *home && is_within(resolved(home), real))
    throw refused(option, shown(dir) +
                              " is the home folder or a parent of it: wirewave never replaces it "
                              "(give a new subfolder)");
  // a file or link is named as such before it is named as an input
  if (Entry self; lstat_entry(target, self) && self.kind != 'd') check_existing(target, option);
  for (const auto& in : inputs)
    if (!in.empty() && is_within(resolved(in), real))
      throw refused(option, shown(dir) + " holds " + shown(in) +
                                ", an input of this run: wirewave never replaces its own inputs (give another folder)");
  // under the parent's lock, so a concurrent writer's swap cannot fall between reading the
  // manifest and listing the entries
  if (fs::is_directory(target.parent_path(), ec)) {
    FolderLock lock(target.parent_path());
    check_existing(target, option);
  }
  // the nearest existing folder on the way: a folder this user can write in
  fs::path up = target.parent_path();
  while (!up.empty() && up != up.root_path() && !fs::exists(fs::symlink_status(up, ec))) up = up.parent_path();
  if (!fs::is_directory(up, ec) || ec)
    throw refused(option, shown(up) + ", on the way to " + shown(dir) +
                              ", is not a folder (or cannot be resolved): give another folder");
  if (::access(up.c_str(), W_OK | X_OK) != 0)
    throw refused(option, shown(up) + " is not writable by this user (" + std::string(std::strerror(errno)) +
                              "): give a folder you can write in");
}

void write_dir_atomically(const std::string& dir, const std::function<void(const std::string&)>& fill,
                          const std::vector<std::string>& inputs, const std::string& option) {
  check_output_dir(dir, inputs, option);
  const fs::path target = target_of(dir);
  const fs::path parent = target.parent_path();
  const std::string name = target.filename().string();
  const std::string pid = std::to_string(::getpid());
  // the parents this run creates, removed again (when still empty) if it fails
  std::vector<fs::path> created;
  for (fs::path up = parent; !up.empty() && !fs::exists(up); up = up.parent_path()) created.push_back(up);
  auto remove_created = [&] {
    std::error_code ec;
    for (const auto& c : created)
      if (fs::is_empty(c, ec)) fs::remove(c, ec);
  };
  fs::create_directories(parent);
  remove_stale(parent, name);

  // a fresh temporary sibling on the same file system, so the rename is atomic
  const fs::path tmp = parent / ("." + name + ".wirewave-tmp-" + pid);
  const fs::path old = parent / ("." + name + ".wirewave-old-" + pid);
  try {
    fs::remove_all(tmp);
    fs::create_directory(tmp);
    { std::ofstream(tmp / kIncompleteName) << "a wirewave run (process " << pid << ") is writing this folder\n"; }
    fill(tmp.string());
    check_interrupt();  // a signal during fill: no swap
    fs::remove(tmp / kIncompleteName);
    remove_nested_leftovers(tmp);
    {
      std::ofstream m(tmp / kManifestName, std::ios::binary);
      m << manifest_text(list_entries(tmp));
      m.close();
      if (!m)
        throw fs::filesystem_error("cannot write the manifest", tmp / kManifestName,
                                   std::make_error_code(std::errc::io_error));
    }
    // swap under the parent's lock: the old folder aside, the new one in, the old one removed
    bool had = false;
    {
      FolderLock lock(parent);
      check_existing(target, option);  // it may have changed while this run was computing
      Entry e;
      had = lstat_entry(target, e);
      std::error_code ec;
      if (had) fs::rename(target, old, ec);
      if (ec)
        throw RunError("cannot replace " + shown(target) + " (" + ec.message() +
                       "; a mount point or a folder in use?): it is left as it was");
      // set aside, it is still exactly wirewave's (nothing slipped in since the check)
      if (had && !(fs::is_empty(old, ec) && !ec) && !matches_manifest(old)) {
        fs::rename(old, target, ec);
        check_existing(target, option);  // names what changed
        throw RunError("cannot replace " + shown(target) + ": it changed while being replaced; it is left as it was");
      }
      fs::rename(tmp, target, ec);
      if (ec) {
        std::error_code back;
        if (had) fs::rename(old, target, back);
        throw RunError("cannot move the new folder into " + shown(target) + " (" + ec.message() + "): " +
                       (back ? "the previous one is kept as " + shown(old) : std::string("it is left as it was")));
      }
    }
    // the swap is done: a previous output that cannot be removed now stays hidden beside it, and
    // the next run writing this folder removes it (remove_stale)
    std::error_code ec;
    if (had) fs::remove_all(old, ec);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    remove_created();
    throw;
  }
}

}  // namespace wirewave

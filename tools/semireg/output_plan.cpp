#include "output_plan.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <utility>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/io/atomic_file.hpp"

namespace semireg::tool {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void refuse(const OutputPlan::Path& p, const std::string& why) {
  throw InvalidOptions(p.option + " '" + p.path + "': " + why);
}

std::string lower_extension(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : " ") + x;
  return s;
}

//! What a file name will be once written: its own inode when it exists, else its name in the
//! inode of its (symlink-resolved) directory.
struct Identity {
  dev_t dev = 0;
  ino_t ino = 0;
  std::string name;  // empty for an existing file
  bool operator==(const Identity& o) const {
    return dev == o.dev && ino == o.ino && name == o.name;
  }
};

fs::path parent_of(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

Identity output_identity(const OutputPlan::Path& p) {
  if (p.path.empty()) refuse(p, "empty file name");
  const fs::path name = fs::path(p.path).filename();
  if (name.empty() || name == "." || name == "..")
    refuse(p, "not a file name (it names a directory)");
  struct stat st;
  if (::lstat(p.path.c_str(), &st) == 0) {
    if (S_ISLNK(st.st_mode))
      refuse(p,
             "is a symbolic link; semireg replaces files by renaming and would replace the "
             "link itself (name its target instead)");
    if (S_ISDIR(st.st_mode)) refuse(p, "is a directory");
    if (!S_ISREG(st.st_mode))
      refuse(p, "exists and is not a regular file (a device, FIFO or socket)");
  } else if (errno != ENOENT) {
    refuse(p, std::string("cannot be examined (") + std::strerror(errno) + ")");
  }
  const fs::path dir = parent_of(p.path);
  struct stat dst;
  if (::stat(dir.c_str(), &dst) != 0 || !S_ISDIR(dst.st_mode))
    refuse(p, "the directory '" + dir.string() + "' does not exist");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    refuse(p, "the directory '" + dir.string() + "' is not writable");
  if (::stat(p.path.c_str(), &st) == 0) return {st.st_dev, st.st_ino, ""};
  return {dst.st_dev, dst.st_ino, name.string()};
}

}  // namespace

void OutputPlan::add_input(const std::string& option, const std::string& path) {
  inputs.push_back({option, path, {}});
}
void OutputPlan::add_file(const std::string& option, const std::string& path,
                          std::vector<std::string> extensions) {
  files.push_back({option, path, std::move(extensions)});
}
void OutputPlan::add_directory(const std::string& option, const std::string& path) {
  directories.push_back({option, path, {}});
}

void OutputPlan::check() const {
  for (const Path& d : directories) {
    if (d.path.empty()) refuse(d, "empty directory name");
    std::error_code ec;
    fs::path p(d.path);
    if (fs::exists(p, ec)) {
      if (!fs::is_directory(p, ec)) refuse(d, "exists and is not a directory");
      if (::access(d.path.c_str(), W_OK | X_OK) != 0) refuse(d, "the directory is not writable");
      continue;
    }
    // Absent: created later, below the nearest existing ancestor, which must be writable.
    fs::path up = fs::absolute(p, ec).parent_path();
    while (!up.empty() && !fs::exists(up, ec) && up != up.root_path()) up = up.parent_path();
    if (!fs::is_directory(up, ec)) refuse(d, "'" + up.string() + "' is not a directory");
    if (::access(up.c_str(), W_OK | X_OK) != 0)
      refuse(d, "cannot be created: '" + up.string() + "' is not writable");
  }
  std::vector<std::pair<Identity, const Path*>> seen;
  for (const Path& in : inputs) {
    protect_input(in.path);  // also against outputs the plan does not name (--dump-dir panels)
    struct stat st;
    if (::stat(in.path.c_str(), &st) == 0) seen.push_back({{st.st_dev, st.st_ino, ""}, &in});
  }
  const size_t num_inputs = seen.size();
  for (const Path& f : files) {
    const Identity id = output_identity(f);
    for (size_t i = 0; i < seen.size(); ++i)
      if (seen[i].first == id)
        refuse(f,
               "is the same file as " +
                   (i < num_inputs ? "the input " : "the output " + seen[i].second->option + " ") +
                   "'" + seen[i].second->path + "'; writing it would destroy that file");
    seen.push_back({id, &f});
    if (!force_name && !f.extensions.empty() &&
        std::find(f.extensions.begin(), f.extensions.end(), lower_extension(f.path)) ==
            f.extensions.end())
      refuse(f, "the extension does not match what is written (" + joined(f.extensions) + ")" +
                    (offer_force_name ? "; rename it, or pass --force-name to keep this name"
                                      : "; rename it"));
  }
}

NewDirectoryCleanup::NewDirectoryCleanup(std::string dir) : dir_(std::move(dir)) {
  std::error_code ec;
  existed_ = dir_.empty() || fs::exists(dir_, ec);
}

NewDirectoryCleanup::~NewDirectoryCleanup() {
  std::error_code ec;
  if (!existed_ && fs::is_empty(dir_, ec)) fs::remove(dir_, ec);  // a success wrote into it
}

}  // namespace semireg::tool

#pragma once
// Every output path of a command, checked before any computation (docs/cli.md, "Output files"):
// a command that would destroy an input, replace a special file or write where it cannot fails in
// milliseconds with exit 2 instead of after the whole run.
#include <string>
#include <vector>

namespace semireg::tool {

struct OutputPlan {
  struct Path {
    std::string option;  //!< as the user spelled it, for messages: "-o", "--report", "input"
    std::string path;
    std::vector<std::string> extensions;  //!< lower case with the dot; empty: any
  };
  std::vector<Path> inputs;
  std::vector<Path> files;        //!< written with write_file_atomically
  std::vector<Path> directories;  //!< created if absent (outputs are written inside)
  bool force_name = false;        //!< --force-name: skip the extension rule of `files`
  bool offer_force_name = false;  //!< the command has --force-name (the message says so)

  void add_input(const std::string& option, const std::string& path);
  void add_file(const std::string& option, const std::string& path,
                std::vector<std::string> extensions = {});
  void add_directory(const std::string& option, const std::string& path);

  //! Each file: a non-empty name whose existing target is a regular file, in an existing writable
  //! directory, with an allowed extension; not the same file (device and inode, the parent's
  //! symlinks resolved) as an input or another output. Each directory: a directory or absent
  //! below a writable one. \throws InvalidOptions naming the option, the path and the rule.
  void check() const;
};

//! A directory a command may create (levels -o DIR, --dump-dir DIR): if it did not exist at
//! construction, the destructor removes it again when it is empty (a failed command's outputs
//! are gone, so is the directory made for them). Empty path: nothing.
class NewDirectoryCleanup {
 public:
  explicit NewDirectoryCleanup(std::string dir);
  ~NewDirectoryCleanup();
  NewDirectoryCleanup(const NewDirectoryCleanup&) = delete;
  NewDirectoryCleanup& operator=(const NewDirectoryCleanup&) = delete;

 private:
  std::string dir_;
  bool existed_ = true;
};

}  // namespace semireg::tool

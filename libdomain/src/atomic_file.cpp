#include "semireg/domain/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "semireg/domain/error.hpp"

namespace semireg {

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write) {
  namespace fs = std::filesystem;
  fs::path target(path);
  if (target.filename().empty()) throw IoError(path + ": not a file name");
  std::error_code ec;
  if (fs::is_directory(target, ec)) throw IoError(path + ": is a directory");
  // Same directory, so the rename is atomic; the extension stays last for tools that sniff it.
  std::random_device rd;
  fs::path tmp = target;
  tmp.replace_filename("." + target.stem().string() + ".tmp" + std::to_string(rd() % 1000000) +
                       target.extension().string());
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) throw IoError(path + ": cannot open for writing (" + std::strerror(errno) + ")");
      write(out);
      out.flush();
      if (!out) throw IoError(path + ": write failed");
    }
    fs::rename(tmp, target, ec);
    if (ec) throw IoError(path + ": cannot move the temporary file into place (" + ec.message() + ")");
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
}

}  // namespace semireg

#pragma once
//! \file input_file.hpp
//! Opening an input file without surprises: only regular files are read (a directory, FIFO,
//! device or socket is refused before anything is read, and opening never blocks on a FIFO
//! without a writer), and reads never go past the size the file had when it was opened.
#include <cstddef>
#include <cstdint>
#include <string>

namespace semireg {

class InputFile {
 public:
  //! Opens `path` for reading. `kind` names what was expected ("mesh file", "hierarchy (.smr)
  //! file") in the messages. \throws InvalidInput "<path>: cannot open: ..." or "<path>: is a
  //! directory|FIFO|device|socket, not a <kind>".
  InputFile(const std::string& path, const std::string& kind);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  //! Size in bytes when opened.
  std::uint64_t size() const { return size_; }
  //! Reads exactly `n` bytes from the current position. \throws InvalidInput if the file ends
  //! first (it shrank) or a read fails.
  void read(void* dst, std::size_t n);
  //! The rest of the file, up to the size it had when opened.
  std::string read_rest();

 private:
  std::string path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
  std::uint64_t pos_ = 0;
};

}  // namespace semireg

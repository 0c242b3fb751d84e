#include "semireg/domain/io/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "semireg/domain/core/error.hpp"

namespace semireg {

namespace {
const char* special_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}
}  // namespace

InputFile::InputFile(const std::string& path, const std::string& kind) : path_(path) {
  // O_NONBLOCK: opening a FIFO without a writer would otherwise wait forever; it is refused below.
  fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    const int e = errno;
    const std::string why = e == ENOENT ? "no such file" : std::strerror(e);
    throw InvalidInput(path + ": cannot open: " + why);
  }
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    const std::string what = S_ISREG(st.st_mode) ? "cannot be examined" : special_kind(st.st_mode);
    ::close(fd_);
    fd_ = -1;
    throw InvalidInput(path + ": is " + what + ", not a " + kind);
  }
  size_ = static_cast<std::uint64_t>(st.st_size);
  // Regular files never block; clear the flag so reads behave normally.
  ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) & ~O_NONBLOCK);
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

void InputFile::read(void* dst, std::size_t n) {
  if (n > size_ - pos_)
    throw InvalidInput(path_ + ": truncated: needs " + std::to_string(n) + " more bytes at byte " +
                       std::to_string(pos_) + ", the file has " + std::to_string(size_));
  auto* p = static_cast<char*>(dst);
  std::size_t done = 0;
  while (done < n) {
    const ssize_t got = ::read(fd_, p + done, n - done);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw InvalidInput(path_ + ": read error: " + std::strerror(errno));
    if (got == 0)
      throw InvalidInput(path_ + ": the file shrank while being read (at byte " +
                         std::to_string(pos_ + done) + ")");
    done += static_cast<std::size_t>(got);
  }
  pos_ += n;
}

std::string InputFile::read_rest() {
  std::string s(static_cast<std::size_t>(size_ - pos_), '\0');
  if (!s.empty()) read(s.data(), s.size());
  return s;
}

}  // namespace semireg

#include "semireg/domain/io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <random>
#include <streambuf>
#include <utility>
#include <vector>

#include "semireg/domain/core/error.hpp"

namespace semireg {
namespace {

namespace fs = std::filesystem;

// The temporaries a signal handler must remove: a fixed table, because the handler may not
// allocate or lock. 0 free, 2 being filled, 1 holds a name.
constexpr int kSlots = 256;
char g_names[kSlots][PATH_MAX];
std::atomic<int> g_used[kSlots];
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler reads g_used");

int claim_slot(const std::string& name) {
  if (name.size() >= PATH_MAX) return -1;  // written unprotected: no handler can name it
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (g_used[i].compare_exchange_strong(expected, 2)) {
      std::memcpy(g_names[i], name.c_str(), name.size() + 1);
      g_used[i].store(1);
      return i;
    }
  }
  return -1;
}

void release_slot(int slot) {
  if (slot >= 0) g_used[slot].store(0);
}

extern "C" void remove_temporaries_and_die(int sig) {
  for (int i = 0; i < kSlots; ++i)
    if (g_used[i].load() == 1) ::unlink(g_names[i]);
  ::signal(sig, SIG_DFL);
  ::raise(sig);  // blocked until the handler returns, then the default action ends the process
}

std::string errno_text() { return std::strerror(errno); }

std::mutex g_inputs_mutex;
std::vector<std::pair<dev_t, ino_t>> g_inputs;  // protect_input()

//! Refuses an existing target that is not a regular file (the rename would replace it).
void check_replaceable(const std::string& path) {
  struct stat st;
  if (::lstat(path.c_str(), &st) != 0) return;  // absent (or unreachable: the rename will say)
  if (!S_ISREG(st.st_mode))
    throw IoError(path + ": exists and is not a regular file (" +
                  (S_ISLNK(st.st_mode)    ? "a symbolic link"
                   : S_ISDIR(st.st_mode)  ? "a directory"
                   : S_ISFIFO(st.st_mode) ? "a FIFO"
                                          : "a device or socket") +
                  "); refusing to replace it");
  std::lock_guard<std::mutex> lock(g_inputs_mutex);
  for (const auto& [dev, ino] : g_inputs)
    if (st.st_dev == dev && st.st_ino == ino)
      throw IoError(path + ": is an input of this command; refusing to replace it");
}

//! An output file being written: the exclusively created temporary beside its target.
struct Temporary {
  std::string target;
  std::string name;
  int fd = -1;
  int slot = -1;

  explicit Temporary(const std::string& path) : target(path) {
    const fs::path t(path);
    if (t.filename().empty() || t.filename() == "." || t.filename() == "..")
      throw IoError(path + ": not a file name");
    check_replaceable(path);
    const fs::path dir = t.parent_path().empty() ? fs::path(".") : t.parent_path();
    static const char kChars[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
    std::random_device rd;
    for (int attempt = 0; attempt < 100; ++attempt) {
      std::string tag;
      for (int k = 0; k < 6; ++k) tag += kChars[rd() % (sizeof kChars - 1)];
      // Same directory, so the rename is atomic; the extension stays last for tools that sniff it.
      name = (dir / ("." + t.stem().string() + kTemporaryInfix + tag + t.extension().string()))
                 .string();
      fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
      if (fd >= 0) {
        slot = claim_slot(name);
        return;
      }
      if (errno != EEXIST)
        throw IoError(path + ": cannot create a temporary file in " + dir.string() + " (" +
                      errno_text() + ")");
    }
    throw IoError(path + ": cannot create a temporary file in " + dir.string() +
                  " (100 names taken)");
  }
  ~Temporary() { discard(); }
  Temporary(const Temporary&) = delete;
  Temporary& operator=(const Temporary&) = delete;
  Temporary(Temporary&& o) noexcept
      : target(std::move(o.target)), name(std::move(o.name)), fd(o.fd), slot(o.slot) {
    o.fd = -1;
    o.slot = -1;
    o.name.clear();
  }

  void close_file() {
    if (fd < 0) return;
    const int rc = ::close(fd);
    fd = -1;
    if (rc != 0) throw IoError(target + ": write failed (" + errno_text() + ")");
  }
  void move_into_place() {
    close_file();
    check_replaceable(target);
    if (::rename(name.c_str(), target.c_str()) != 0)
      throw IoError(target + ": cannot move the temporary file into place (" + errno_text() + ")");
    release_slot(slot);
    slot = -1;
    name.clear();
  }
  void discard() noexcept {
    if (fd >= 0) ::close(fd);
    fd = -1;
    if (!name.empty()) ::unlink(name.c_str());
    name.clear();
    release_slot(slot);
    slot = -1;
  }
};

//! std::ostream onto a file descriptor; remembers the first write error.
class FdBuf : public std::streambuf {
 public:
  explicit FdBuf(int fd) : fd_(fd) { setp(buf_, buf_ + sizeof buf_); }
  int error() const { return error_; }

 protected:
  int overflow(int c) override {
    if (!drain()) return traits_type::eof();
    if (c != traits_type::eof()) {
      *pptr() = static_cast<char>(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  bool drain() {
    const char* p = pbase();
    while (p < pptr()) {
      const ssize_t n = ::write(fd_, p, static_cast<size_t>(pptr() - p));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        if (!error_) error_ = n < 0 ? errno : EIO;
        return false;
      }
      p += n;
    }
    setp(buf_, buf_ + sizeof buf_);
    return true;
  }
  int fd_;
  int error_ = 0;
  char buf_[1 << 16];
};

std::mutex g_batch_mutex;
std::vector<Temporary>* g_batch = nullptr;  // the open OutputBatch's written temporaries

void finish(Temporary&& tmp) {
  tmp.close_file();
  {
    std::lock_guard<std::mutex> lock(g_batch_mutex);
    if (g_batch) {
      g_batch->push_back(std::move(tmp));
      return;
    }
  }
  tmp.move_into_place();
}

}  // namespace

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write) {
  Temporary tmp(path);  // removed by its destructor if anything below throws
  {
    FdBuf buf(tmp.fd);
    std::ostream out(&buf);
    write(out);
    out.flush();
    if (!out || buf.error())
      throw IoError(path + ": write failed" +
                    (buf.error() ? " (" + std::string(std::strerror(buf.error())) + ")" : ""));
  }
  finish(std::move(tmp));
}

void write_file_atomically_named(const std::string& path,
                                 const std::function<void(const std::string& name)>& write) {
  Temporary tmp(path);
  // The writer reopens the temporary through its descriptor, never through a name in the
  // directory that someone could swap for a symlink.
  write("/proc/self/fd/" + std::to_string(tmp.fd));
  finish(std::move(tmp));
}

OutputBatch::OutputBatch() {
  std::lock_guard<std::mutex> lock(g_batch_mutex);
  if (g_batch) throw std::logic_error("OutputBatch: one is already open");
  g_batch = new std::vector<Temporary>();
}

OutputBatch::~OutputBatch() {
  std::vector<Temporary>* pending;
  {
    std::lock_guard<std::mutex> lock(g_batch_mutex);
    pending = g_batch;
    g_batch = nullptr;
  }
  delete pending;  // each Temporary's destructor removes its file
}

void OutputBatch::commit() {
  std::vector<Temporary> pending;
  {
    std::lock_guard<std::mutex> lock(g_batch_mutex);
    if (g_batch) pending.swap(*g_batch);
  }
  for (Temporary& t : pending) t.move_into_place();  // a throw leaves the rest to ~Temporary
}

void protect_input(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) return;  // the reader will say what is wrong with it
  std::lock_guard<std::mutex> lock(g_inputs_mutex);
  g_inputs.emplace_back(st.st_dev, st.st_ino);
}

void install_temporary_cleanup() {
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;  // nohup
    struct sigaction sa {};
    sa.sa_handler = remove_temporaries_and_die;
    sigemptyset(&sa.sa_mask);
    ::sigaction(sig, &sa, nullptr);
  }
}

}  // namespace semireg

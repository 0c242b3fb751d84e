#include "batch_runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/multires/hierarchy_io.hpp"

namespace semireg::tool {
namespace {

//! Starts `argv` with stdout and stderr to `log`; the worker gets SIGTERM if the batch dies (a
//! killed batch leaves no conversions behind, and their temporaries are removed).
pid_t spawn(const std::vector<std::string>& args, const std::string& log, int threads) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  // The environment as is, with CHOLMOD's OpenMP pool sized like the worker's TBB.
  const std::string omp = "OMP_NUM_THREADS=" + std::to_string(threads);
  std::vector<char*> envp;
  for (char** e = environ; *e != nullptr; ++e)
    if (std::strncmp(*e, "OMP_NUM_THREADS=", 16) != 0) envp.push_back(*e);
  envp.push_back(const_cast<char*>(omp.c_str()));
  envp.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw ProcessingError(std::string("batch: fork failed: ") + std::strerror(errno));
  if (pid > 0) return pid;
  // Child: async-signal-safe calls only until exec.
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent) _exit(127);
  const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int null_fd = open("/dev/null", O_RDONLY);
  if (fd < 0 || null_fd < 0) _exit(126);
  dup2(null_fd, 0);
  dup2(fd, 1);
  dup2(fd, 2);
  execve(argv[0], argv.data(), envp.data());
  _exit(127);
}

//! The last error line the worker printed ("semireg: error: ..."), for the row's message.
std::string error_line(const std::string& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.rfind("semireg: ", 0) == 0) last = line.substr(9);
  return last;
}

//! Fills the row's numbers from the worker's --report.
void read_report(const std::string& path, BatchRow& row) {
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in);
  row.faces = j.at("input").at("faces").get<long>();
  row.base_faces = j.at("base").at("faces").get<long>();
  row.levels = j.at("num_levels").get<int>();
  const nlohmann::json& finest = j.at("levels").back().at("limit_error");
  if (finest.is_object()) {
    row.rms_percent = finest.at("remesh_to_input").at("rms_percent").get<double>();
    row.hausdorff_percent = finest.at("hausdorff_percent").get<double>();
  }
  const nlohmann::json& w = j.value("warnings", nlohmann::json::array());
  row.warnings = static_cast<int>(w.size());
  if (!w.empty()) row.message = w[0].value("message", "");
}

struct Running {
  size_t index;
  BatchRow row;
  Timer timer;
};

class Batch {
 public:
  Batch(const BatchLayout& layout, const std::vector<BatchInput>& inputs,
        const BatchRunOptions& options)
      : layout_(layout), inputs_(inputs), o_(options), rows_(inputs.size()) {}

  std::vector<BatchRow> run() {
    std::vector<size_t> todo = keep_up_to_date();
    write_summary_now();
    size_t next = 0;
    while (next < todo.size() || !running_.empty()) {
      while (running_.size() < static_cast<size_t>(o_.jobs) && next < todo.size())
        launch(todo[next++]);
      if (!running_.empty()) wait_one();
    }
    std::vector<BatchRow> out;
    for (auto& r : rows_) out.push_back(*r);
    return out;
  }

 private:
  //! Rows kept from earlier runs; the indices of the inputs to convert.
  std::vector<size_t> keep_up_to_date() {
    std::vector<size_t> todo;
    for (size_t i = 0; i < inputs_.size(); ++i) {
      const BatchInput& in = inputs_[i];
      BatchRow row = fresh_row(in);
      if (!in.problem.empty()) {
        finish(i, fail(std::move(row), in.path + ": " + in.problem));
        continue;
      }
      try {
        row.input_hash = multires::hash_file(in.path);
      } catch (const Error& e) {
        finish(i, fail(std::move(row), e.what()));
        continue;
      }
      if (auto kept = up_to_date(layout_, in, o_.options_key, row.input_hash))
        rows_[i] = std::move(*kept);
      else
        todo.push_back(i);
      hashes_[i] = row.input_hash;
    }
    return todo;
  }

  BatchRow fresh_row(const BatchInput& in) const {
    BatchRow row;
    row.input = in.path;
    row.name = in.name;
    row.options = o_.options_key;
    return row;
  }

  static BatchRow fail(BatchRow row, const std::string& message) {
    row.status = "failed";
    row.run = "converted";
    row.message = message;
    return row;
  }

  void launch(size_t i) {
    const BatchInput& in = inputs_[i];
    std::vector<std::string> args = {
        o_.executable, "--threads=" + std::to_string(o_.threads_per_job),
        "convert",     in.path,
        "-o",          layout_.smr(in),
        "--report",    layout_.report(in)};
    args.insert(args.end(), o_.convert_args.begin(), o_.convert_args.end());
    Running r{i, fresh_row(in), Timer()};
    r.row.input_hash = hashes_[i];
    const pid_t pid = spawn(args, layout_.log(in), o_.threads_per_job);
    running_.emplace(pid, std::move(r));
  }

  void wait_one() {
    int status = 0;
    pid_t pid;
    do pid = waitpid(-1, &status, 0);
    while (pid < 0 && errno == EINTR);
    if (pid < 0) throw ProcessingError(std::string("batch: wait failed: ") + std::strerror(errno));
    auto it = running_.find(pid);
    if (it == running_.end()) return;
    Running r = std::move(it->second);
    running_.erase(it);
    r.row.seconds = r.timer.seconds();
    finish(r.index, outcome(r.index, std::move(r.row), status));
  }

  BatchRow outcome(size_t i, BatchRow row, int status) const {
    const BatchInput& in = inputs_[i];
    row.run = "converted";
    if (WIFSIGNALED(status)) {
      row.status = "failed";
      row.message = "killed by signal " + std::to_string(WTERMSIG(status));
      return row;
    }
    row.exit_code = WEXITSTATUS(status);
    if (row.exit_code != 0) {
      row.status = "failed";
      row.message = error_line(layout_.log(in));
      if (row.message.empty()) row.message = "exit code " + std::to_string(row.exit_code);
      return row;
    }
    try {
      read_report(layout_.report(in), row);
      row.status = "ok";
    } catch (const std::exception& e) {
      row.status = "failed";
      row.message = "the report " + layout_.report(in) + " cannot be read: " + e.what();
    }
    return row;
  }

  void finish(size_t i, BatchRow row) {
    write_row(layout_, inputs_[i], row);
    ++done_;
    progress("batch",
             "[" + std::to_string(done_) + "/" + std::to_string(inputs_.size()) + "] " + row.name +
                 ": " + row.status +
                 (row.message.empty() || row.status == "ok" ? "" : " (" + row.message + ")"));
    rows_[i] = std::move(row);
    write_summary_now();
  }

  void write_summary_now() const {
    std::vector<BatchRow> done;
    for (const auto& r : rows_)
      if (r) done.push_back(*r);
    write_summary(o_.summary_stem, done, o_.options_key);
  }

  const BatchLayout& layout_;
  const std::vector<BatchInput>& inputs_;
  const BatchRunOptions& o_;
  std::vector<std::optional<BatchRow>> rows_;
  std::map<size_t, std::string> hashes_;
  std::map<pid_t, Running> running_;
  size_t done_ = 0;
};

}  // namespace

std::vector<BatchRow> run_batch(const BatchLayout& layout, const std::vector<BatchInput>& inputs,
                                const BatchRunOptions& options) {
  return Batch(layout, inputs, options).run();
}

std::vector<BatchRow> collect_rows(const BatchLayout& layout, const std::vector<BatchInput>& inputs,
                                   const std::string& options_key) {
  std::vector<BatchRow> rows;
  for (const BatchInput& in : inputs) {
    std::optional<BatchRow> r = read_row(layout, in);
    if (r && r->options == options_key && r->input == in.path) {
      rows.push_back(std::move(*r));
      continue;
    }
    BatchRow m;
    m.input = in.path;
    m.name = in.name;
    m.status = "missing";
    m.options = options_key;
    m.message = r ? "the stored row is for other options" : "no result (the task did not finish)";
    rows.push_back(std::move(m));
  }
  return rows;
}

}  // namespace semireg::tool

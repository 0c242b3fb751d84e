#include "batch_slurm.hpp"

#include <sys/stat.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/io/atomic_file.hpp"

namespace semireg::tool {
namespace {

namespace fs = std::filesystem;

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string command_line(const std::vector<std::string>& args) {
  std::string s;
  for (const std::string& a : args) s += (s.empty() ? "" : " ") + quoted(a);
  return s;
}

std::string header(const std::string& name, const std::string& log, const SlurmOptions& o) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Written by semireg batch --slurm (docs/batch.md).\n"
    << "#SBATCH --job-name=" << name << "\n"
    << "#SBATCH --output=" << log << "\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  if (!o.time.empty()) s << "#SBATCH --time=" << o.time << "\n";
  if (!o.mem.empty()) s << "#SBATCH --mem=" << o.mem << "\n";
  if (o.threads > 0) s << "#SBATCH --cpus-per-task=" << o.threads << "\n";
  return s.str();
}

void write_script(const std::string& path, const std::string& text) {
  write_file_atomically(path, [&](std::ostream& out) { out << text; });
  ::chmod(path.c_str(), 0755);
}

//! The base command of a task or the merge: semireg [--threads T] batch MANIFEST -o OUTDIR.
std::vector<std::string> batch_command(const std::string& exe, const std::string& manifest,
                                       const std::string& outdir, int threads) {
  std::vector<std::string> a = {exe};
  if (threads > 0) a.insert(a.end(), {"--threads", std::to_string(threads)});
  a.insert(a.end(), {"batch", manifest, "-o", outdir});
  return a;
}

//! Runs sbatch --parsable with `args`; the job id it prints.
std::string sbatch(const std::vector<std::string>& args) {
  const std::string cmd = "sbatch --parsable " + command_line(args) + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) throw ProcessingError("batch: cannot run sbatch");
  std::string out;
  std::array<char, 256> buf;
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = ::pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  for (char& c : out)
    if (c == '\n' || c == '\r') c = ' ';  // errors are one line (docs/cli.md)
  if (status != 0 || out.empty())
    throw ProcessingError("batch: sbatch failed (" + cmd +
                          "): " + (out.empty() ? "no output" : out));
  return out.substr(0, out.find(';'));  // "<id>;<cluster>" on multi-cluster setups
}

}  // namespace

SlurmJobs write_slurm_jobs(const BatchLayout& layout, const std::vector<BatchInput>& inputs,
                           const std::string& executable,
                           const std::vector<std::string>& convert_args, const SlurmOptions& o) {
  SlurmJobs jobs;
  const fs::path work = fs::absolute(layout.work());
  const std::string outdir = fs::absolute(layout.outdir).string();
  fs::create_directories(work / "slurm");
  jobs.manifest = (work / "inputs.txt").string();
  std::string list;
  for (const BatchInput& in : inputs) list += fs::absolute(in.path).string() + "\n";
  write_file_atomically(jobs.manifest, [&](std::ostream& out) { out << list; });

  jobs.tasks = static_cast<int>((inputs.size() + static_cast<size_t>(o.per_task) - 1) /
                                static_cast<size_t>(o.per_task));
  std::vector<std::string> task = batch_command(executable, jobs.manifest, outdir, o.threads);
  task.insert(task.end(), {"--per-task", std::to_string(o.per_task), "--task"});
  std::vector<std::string> merge = batch_command(executable, jobs.manifest, outdir, o.threads);
  merge.push_back("--merge");
  for (const std::string& a : convert_args) merge.push_back(a);

  std::string array = header("semireg-batch", (work / "slurm" / "task_%a.log").string(), o);
  array += "#SBATCH --array=0-" + std::to_string(jobs.tasks - 1) + "\n";
  array += "exec " + command_line(task) + " \"$SLURM_ARRAY_TASK_ID\"";
  for (const std::string& a : convert_args) array += " " + quoted(a);
  array += "\n";
  jobs.array_script = (work / "slurm" / "array.sbatch").string();
  write_script(jobs.array_script, array);

  SlurmOptions merge_opts = o;
  merge_opts.threads = 0;  // the merge reads rows: one core
  jobs.merge_script = (work / "slurm" / "merge.sbatch").string();
  write_script(jobs.merge_script,
               header("semireg-merge", (work / "slurm" / "merge.log").string(), merge_opts) +
                   "exec " + command_line(merge) + "\n");
  if (!o.submit) return jobs;
  jobs.array_job = sbatch({jobs.array_script});
  jobs.merge_job = sbatch({"--dependency=afterany:" + jobs.array_job, jobs.merge_script});
  return jobs;
}

}  // namespace semireg::tool

// semireg batch INPUTS... -o OUTDIR: convert a collection, locally (--jobs) or on Slurm (--slurm).
// The convert options are convert's own: declared by running convert's setup on a private
// CLI11 app, forwarded to every `semireg convert` worker and checked by the same parser.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "batch_plan.hpp"
#include "batch_runner.hpp"
#include "batch_slurm.hpp"
#include "command.hpp"
#include "output_plan.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "threads_option.hpp"

namespace semireg::tool {
namespace {

namespace fs = std::filesystem;

//! The convert options batch accepts, mirrored from convert's own declaration.
struct ConvertForwarding {
  struct Forwarded {
    std::string spelled;  // "--levels"
    bool flag;
    CLI::Option* mine;
  };
  std::vector<Forwarded> options;

  //! Adds to `sub` every option of convert except the ones batch sets per input.
  void mirror(CLI::App& sub) {
    CLI::App convert_app;
    // The runner owns the variables convert's options write into: keep it while the app lives.
    const Runner keep = convert_setup()(convert_app);
    for (const CLI::Option* opt : convert_app.get_options()) {
      if (!opt->nonpositional() || opt->get_lnames().empty()) continue;
      const std::string name = opt->get_lnames()[0];
      if (name == "help" || name == "output" || name == "report" || name == "force-name" ||
          name == "html")  // one page per conversion would be one path for all: not forwarded
        continue;
      const bool flag = opt->get_items_expected_max() == 0;
      const std::string spelled = "--" + name;
      if (sub.get_option_no_throw(spelled) != nullptr) continue;  // batch's own meaning wins
      CLI::Option* mine = flag ? sub.add_flag(spelled, opt->get_description())
                               : sub.add_option(spelled, opt->get_description());
      if (!flag) mine->type_name(opt->get_type_name());
      mine->group("Convert options (passed to every conversion; see semireg convert --help)");
      options.push_back({spelled, flag, mine});
    }
  }

  //! The options given, in a canonical order (by name), as convert's arguments.
  std::vector<std::string> arguments() const {
    std::vector<std::pair<std::string, std::vector<std::string>>> given;
    for (const Forwarded& f : options) {
      if (f.mine->count() == 0) continue;
      std::vector<std::string> a = {f.spelled};
      if (!f.flag)
        for (const std::string& v : f.mine->results()) a.push_back(v);
      given.emplace_back(f.spelled, std::move(a));
    }
    std::sort(given.begin(), given.end());
    std::vector<std::string> out;
    for (auto& [name, a] : given) out.insert(out.end(), a.begin(), a.end());
    return out;
  }

  //! convert's parser on the forwarded options: its ranges and choices, its messages.
  static void check(const std::vector<std::string>& args) {
    CLI::App convert_app;
    const Runner keep = convert_setup()(convert_app);  // owns what parse() writes into
    std::vector<std::string> argv = {"INPUT", "-o", "OUTPUT.smr"};
    argv.insert(argv.end(), args.begin(), args.end());
    std::reverse(argv.begin(), argv.end());  // CLI11 takes them last first
    try {
      convert_app.parse(argv);
    } catch (const CLI::ParseError& e) {
      throw InvalidOptions(std::string("batch: convert option: ") + e.what());
    }
  }

  static const Setup& convert_setup() {
    for (const Command& c : registry())
      if (c.name == "convert") return c.setup;
    throw std::logic_error("batch: the convert command is not registered");
  }
};

struct BatchArgs {
  std::vector<std::string> inputs;
  std::string outdir;
  int jobs = 1;
  int task = -1;  // --task I: only the I-th slice of --per-task inputs
  int per_task = 1;
  bool merge = false;
  bool slurm = false, script_only = false;
  SlurmOptions slurm_options;
  ConvertForwarding convert;
};

std::string self_executable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw ProcessingError("batch: cannot find the semireg executable (/proc/self/exe)");
  return p.string();
}

std::string options_key(const std::vector<std::string>& args) {
  return json_text(nlohmann::json(args));
}

int report_outcome(const std::vector<BatchRow>& rows, const std::string& summary) {
  const auto failed =
      std::count_if(rows.begin(), rows.end(), [](const BatchRow& r) { return r.status != "ok"; });
  const auto kept =
      std::count_if(rows.begin(), rows.end(), [](const BatchRow& r) { return r.run == "kept"; });
  progress("batch", std::to_string(rows.size()) +
                        " inputs: " + std::to_string(rows.size() - static_cast<size_t>(failed)) +
                        " ok (" + std::to_string(kept) + " kept from an earlier run), " +
                        std::to_string(failed) + " not; summary " + summary + ".csv");
  if (failed == 0) return kOk;
  std::fprintf(stderr, "semireg: error: batch: %ld of %zu inputs failed (see %s.csv)\n",
               static_cast<long>(failed), rows.size(), summary.c_str());
  return kProcessingFailure;
}

int run_slurm(const BatchArgs& a, const BatchLayout& layout, const std::vector<BatchInput>& all,
              const std::vector<std::string>& convert_args) {
  SlurmOptions o = a.slurm_options;
  o.per_task = a.per_task;
  o.threads = requested_threads();
  o.submit = !a.script_only;
  const SlurmJobs jobs = write_slurm_jobs(layout, all, self_executable(), convert_args, o);
  std::printf("manifest: %s\narray script: %s (%d tasks)\nmerge script: %s\n",
              jobs.manifest.c_str(), jobs.array_script.c_str(), jobs.tasks,
              jobs.merge_script.c_str());
  if (jobs.array_job.empty())
    std::printf("submit with: id=$(sbatch --parsable %s) && sbatch --dependency=afterany:$id %s\n",
                jobs.array_script.c_str(), jobs.merge_script.c_str());
  else
    std::printf("submitted: array job %s, merge job %s; the summary will be %s/summary.csv\n",
                jobs.array_job.c_str(), jobs.merge_job.c_str(), layout.outdir.c_str());
  return kOk;
}

int run_batch_command(const BatchArgs& a) {
  const std::vector<std::string> convert_args = a.convert.arguments();
  ConvertForwarding::check(convert_args);
  if (a.slurm && (a.merge || a.task >= 0))
    throw InvalidOptions("batch: --slurm submits the tasks and the merge; not with --task/--merge");
  const std::vector<BatchInput> all = expand_inputs(a.inputs);  // a usage error creates nothing
  OutputPlan plan;  // the same directory rules as levels -o DIR and --dump-dir
  plan.add_directory("-o", a.outdir);
  plan.check();
  const BatchLayout layout{a.outdir};
  layout.create();
  const std::string key = options_key(convert_args);
  if (a.slurm) return run_slurm(a, layout, all, convert_args);
  const std::string summary = (fs::path(a.outdir) / "summary").string();
  if (a.merge) {
    const std::vector<BatchRow> rows = collect_rows(layout, all, key);
    write_summary(summary, rows, key);
    return report_outcome(rows, summary);
  }
  BatchRunOptions o;
  o.executable = self_executable();
  o.convert_args = convert_args;
  o.options_key = key;
  o.jobs = a.jobs;
  o.threads_per_job = std::max(1, available_threads() / a.jobs);
  o.summary_stem = summary;
  std::vector<BatchInput> mine = all;
  if (a.task >= 0) {
    mine = task_slice(all, a.task, a.per_task);
    o.summary_stem =
        (fs::path(layout.work()) / "slurm" / ("summary_task_" + std::to_string(a.task))).string();
    fs::create_directories(fs::path(layout.work()) / "slurm");
    if (mine.empty()) return kOk;  // an array larger than the list: nothing to do
  }
  progress("batch", std::to_string(mine.size()) + " inputs, " + std::to_string(o.jobs) +
                        " at a time, " + std::to_string(o.threads_per_job) + " threads each");
  return report_outcome(run_batch(layout, mine, o), o.summary_stem);
}

const Register reg(
    "batch",
    "Convert many meshes (files, folders, manifests) into OUTDIR, locally or on Slurm, with a "
    "summary and resume",
    [](CLI::App& sub) -> Runner {
      auto a = std::make_shared<BatchArgs>();
      sub.add_option("inputs", a->inputs,
                     "Mesh files, folders (their mesh files, recursively) or manifests (one path "
                     "per line)")
          ->required();
      sub.add_option("-o,--output", a->outdir,
                     "Output folder: <name>.smr, <name>.report.json, summary.csv, summary.json")
          ->required();
      sub.add_option("--jobs", a->jobs, "Conversions side by side (the threads are divided)")
          ->check(CLI::Range(1, 256))
          ->capture_default_str();
      sub.add_option("--task", a->task,
                     "Convert only inputs [I*P, (I+1)*P) with P = --per-task (a Slurm array task)")
          ->check(CLI::Range(0, 10000000));
      sub.add_option("--per-task", a->per_task, "Inputs per --task / per Slurm array task")
          ->check(CLI::Range(1, 10000000))
          ->capture_default_str();
      sub.add_flag("--merge", a->merge,
                   "Write the summary from the rows the tasks stored (no conversions)");
      sub.add_flag("--slurm", a->slurm,
                   "Write and submit a Slurm job array and a dependent merge job");
      sub.add_flag("--slurm-script-only", a->script_only,
                   "With --slurm: write the scripts, do not submit");
      sub.add_option("--partition", a->slurm_options.partition, "Slurm partition");
      sub.add_option("--time", a->slurm_options.time, "Slurm time limit per task (e.g. 1:00:00)");
      sub.add_option("--mem", a->slurm_options.mem, "Slurm memory per task (e.g. 8G)");
      a->convert.mirror(sub);
      return [a] { return run_batch_command(*a); };
    });

}  // namespace
}  // namespace semireg::tool

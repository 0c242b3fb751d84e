#pragma once
// `semireg batch --slurm`: a job array (one task per --per-task inputs, each a `semireg batch
// --task I` of the same manifest, so the same resume rules) and a merge job that runs after it
// (docs/batch.md).
#include <string>
#include <vector>

#include "batch_plan.hpp"

namespace semireg::tool {

struct SlurmOptions {
  std::string partition;  //!< empty: the cluster's default
  std::string time;       //!< per task, sbatch --time syntax; empty: the partition's limit
  std::string mem;        //!< per task, sbatch --mem syntax; empty: the default
  int per_task = 1;       //!< inputs per array task
  int threads = 0;        //!< --cpus-per-task and --threads of each task; 0: not set
  bool submit = true;     //!< false: --slurm-script-only
};

//! What was written (and submitted).
struct SlurmJobs {
  std::string manifest, array_script, merge_script;
  int tasks = 0;
  std::string array_job, merge_job;  //!< job ids; empty when not submitted
};

//! Writes OUTDIR/batch/inputs.txt (the inputs, absolute, in order) and the two scripts in
//! OUTDIR/batch/slurm/, then submits them with sbatch unless `submit` is false.
//! \throws ProcessingError when sbatch fails (its message included).
SlurmJobs write_slurm_jobs(const BatchLayout& layout, const std::vector<BatchInput>& inputs,
                           const std::string& executable,
                           const std::vector<std::string>& convert_args,
                           const SlurmOptions& options);

}  // namespace semireg::tool

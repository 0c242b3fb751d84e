#pragma once
// `semireg batch`: runs one `semireg convert` process per input, `jobs` side by side, and keeps
// the summary current as results arrive (docs/batch.md).
#include <string>
#include <vector>

#include "batch_plan.hpp"

namespace semireg::tool {

struct BatchRunOptions {
  std::string executable;                 //!< the semireg binary the workers run
  std::vector<std::string> convert_args;  //!< convert options, forwarded as given
  std::string options_key;                //!< canonical form of convert_args (resume rule)
  int jobs = 1;                           //!< conversions side by side
  int threads_per_job = 1;                //!< --threads of each conversion
  std::string summary_stem;               //!< <stem>.csv and <stem>.json, rewritten per result
};

//! Every input in order: a row kept from an earlier run when up to date, else converted now
//! (failures are rows too). The summary holds the rows finished so far, in input order.
std::vector<BatchRow> run_batch(const BatchLayout& layout, const std::vector<BatchInput>& inputs,
                                const BatchRunOptions& options);

//! The rows of every input as stored by earlier runs or tasks; inputs without an up-to-date row
//! are "missing" (`semireg batch --merge`).
std::vector<BatchRow> collect_rows(const BatchLayout& layout, const std::vector<BatchInput>& inputs,
                                   const std::string& options_key);

}  // namespace semireg::tool

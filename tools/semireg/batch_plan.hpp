#pragma once
// `semireg batch`: the list of inputs with their output names, the row each conversion leaves
// behind (OUTDIR/batch/rows/<name>.json), the resume rule and the summary tables (docs/batch.md).
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace semireg::tool {

//! One input of a batch and where its results go.
struct BatchInput {
  std::string path;     //!< as listed (a manifest's relative lines joined to its folder)
  std::string name;     //!< output stem: OUTDIR/<name>.smr, unique within the batch
  std::string problem;  //!< non-empty: not convertible as listed (a manifest line that is missing)
};

//! INPUTS expanded in order: a mesh file (.obj .off .ply .stl) as is, a folder's mesh files
//! (recursive, sorted), any other file as a manifest (one path per line, '#' comments, relative
//! to the manifest). Repeated files (same canonical path) once; stems that clash get _2, _3, ...
//! \throws InvalidOptions for an INPUT that does not exist, or when nothing is left.
std::vector<BatchInput> expand_inputs(const std::vector<std::string>& inputs);

//! The inputs of task `task` when each task takes `per_task` consecutive inputs.
std::vector<BatchInput> task_slice(const std::vector<BatchInput>& all, int task, int per_task);

//! What one conversion left behind: a line of the summary.
struct BatchRow {
  std::string input;
  std::string name;
  std::string status;  //!< "ok", "failed" or (merge only) "missing"
  std::string run;     //!< "converted" in this run, "kept" (up to date), "" (missing)
  int exit_code = -1;  //!< of `semireg convert`; -1 when it did not run
  std::optional<long> faces, base_faces;
  std::optional<int> levels;
  std::optional<double> rms_percent;        //!< finest level, remesh to input, % of the diagonal
  std::optional<double> hausdorff_percent;  //!< finest level, % of the diagonal
  int warnings = 0;
  double seconds = 0;  //!< wall time of the conversion
  std::string message;
  std::string input_hash;  //!< "fnv1a64:..." of the input's bytes when converted
  std::string options;     //!< the convert options it ran with (canonical JSON)

  nlohmann::json to_json() const;
  static BatchRow from_json(const nlohmann::json& j);
};

//! OUTDIR's layout.
struct BatchLayout {
  std::string outdir;
  std::string smr(const BatchInput& in) const;
  std::string report(const BatchInput& in) const;
  std::string log(const BatchInput& in) const;
  std::string row(const BatchInput& in) const;
  std::string work() const;  //!< OUTDIR/batch: rows/, logs/, slurm/
  //! Creates OUTDIR and its work folders. \throws InvalidOptions when it cannot.
  void create() const;
};

//! The row stored for `in`, if any (an unreadable row counts as none).
std::optional<BatchRow> read_row(const BatchLayout& layout, const BatchInput& in);
//! Stores `row` for `in` atomically.
void write_row(const BatchLayout& layout, const BatchInput& in, const BatchRow& row);

//! The resume rule: `in` converted OK before with the same options, its .smr still there and
//! the input's bytes unchanged (`input_hash`). Returns that row, marked "kept".
std::optional<BatchRow> up_to_date(const BatchLayout& layout, const BatchInput& in,
                                   const std::string& options, const std::string& input_hash);

//! Writes `<stem>.csv` and `<stem>.json` (each atomically) with `rows` in order.
void write_summary(const std::string& stem, const std::vector<BatchRow>& rows,
                   const std::string& options);

}  // namespace semireg::tool

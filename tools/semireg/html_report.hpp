#pragma once
// The visual report of a conversion (`semireg convert --html`, `semireg report`): one
// self-contained HTML page with the run, the decomposition panels, the per-level error plots and
// fold counts, and a three.js viewer of every level (docs/report.md). The page is the template
// tools/semireg/report_template.html with three.js 0.187 (vendored at build time) and the data
// of the run inlined; the drawing happens in the page, this file only gathers and packs data.
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "semireg/domain/mesh/mesh.hpp"
#include "semireg/multires/hierarchy.hpp"

namespace semireg::tool {

//! One decomposition panel (a --dump-dir PNG) with its caption.
struct ReportPanel {
  std::string file;     //!< name in the dump folder ("regions.png")
  std::string title;    //!< short title
  std::string caption;  //!< what it shows
  std::string png;      //!< the file's bytes
};

//! Everything the page shows; any part may be missing (a failed run, `semireg report` without
//! the JSON report), and the page then says what is missing and why (`missing`).
struct HtmlReportData {
  std::string command;  //!< "convert" or "report"
  nlohmann::json run;   //!< the convert JSON report (the keys --report writes), or null
  std::string failure;  //!< non-empty: the run failed, this is the reason (the error message)
  int exit_code = 0;    //!< the command's exit code (4 for a processing failure)
  nlohmann::json log;   //!< [[seconds, stage, message], ...]: the progress lines of the run
  std::vector<ReportPanel> panels;
  const multires::Hierarchy* hierarchy = nullptr;  //!< null: no geometry (failed run)
  const domain::TriMesh* input = nullptr;          //!< the input, for the error colours
  //! The input with a colour per face by region (the dump's partition.ply), or none.
  std::optional<std::pair<domain::TriMesh, std::vector<domain::Color>>> partition;
  //! Finest-level vertices whose sample was a wrong-sheet guard / a fallback (resampling).
  std::vector<domain::Vec3> guards, fallbacks;
  std::vector<std::string> missing;  //!< what the page lacks, in words
};

//! What went into a page (printed by the tool, checked by the tests).
struct HtmlReportStats {
  long bytes = 0;            //!< size of the page
  int decimated_levels = 0;  //!< levels shown with a coarser triangulation
  int shown_faces_max = 0;   //!< the display cap in faces per level
  double seconds = 0;        //!< time to gather and write
};

//! The most faces a level is shown with; larger levels are shown on the connectivity of the
//! finest coarser level within the cap, at the level's own points (docs/report.md).
inline constexpr int kReportDisplayFaces = 131072;

//! The panels of a --dump-dir folder, in the paper's order (Figure 5 c-j; lens panels after).
//! Files that are not there are skipped.
std::vector<ReportPanel> read_report_panels(const std::string& dump_dir);

//! The dump's partition.ply (the input with a colour per face), or none when the file is absent.
//! \throw InvalidInput when it is there but not the format decomposition_dumps writes.
std::optional<std::pair<domain::TriMesh, std::vector<domain::Color>>> read_partition(
    const std::string& dump_dir);

//! What `convert --html` gathers while it runs: the progress lines (also under -q, which then
//! only stops their printing) and, when the user gave no --dump-dir, a private dump folder for
//! the panels (removed by the destructor).
class HtmlCapture {
 public:
  //! `user_dump_dir`: the --dump-dir given, or "" (with `panels`, a private folder is made in the
  //! temp dir; without, as for --domain simplify, there are no panels).
  HtmlCapture(const std::string& user_dump_dir, bool panels);
  ~HtmlCapture();
  HtmlCapture(const HtmlCapture&) = delete;
  HtmlCapture& operator=(const HtmlCapture&) = delete;
  const std::string& dump_dir() const { return dump_dir_; }
  bool private_dump_dir() const { return private_; }
  nlohmann::json log() const;  //!< [[seconds, stage, message], ...]

 private:
  std::string dump_dir_;
  bool private_ = false;
  std::shared_ptr<nlohmann::json> log_;
};

//! Writes the page to `path` atomically. \throw IoError.
HtmlReportStats write_html_report(const std::string& path, const HtmlReportData& data);

}  // namespace semireg::tool

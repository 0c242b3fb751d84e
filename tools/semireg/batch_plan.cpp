#include "batch_plan.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>

#include "command.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/io/atomic_file.hpp"

namespace semireg::tool {
namespace {

namespace fs = std::filesystem;

bool is_mesh_file(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ".obj" || e == ".off" || e == ".ply" || e == ".stl";
}

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

//! Collects inputs in order, each file once.
class Expander {
 public:
  void add_argument(const std::string& arg) {
    std::error_code ec;
    const fs::file_status st = fs::status(arg, ec);
    if (!fs::exists(st)) throw InvalidOptions("batch: input '" + arg + "' does not exist");
    if (fs::is_directory(st))
      add_folder(arg);
    else if (is_mesh_file(arg))
      add_file(arg, "");
    else
      add_manifest(arg);
  }
  std::vector<BatchInput> take() { return std::move(out_); }

 private:
  void add_folder(const fs::path& dir) {
    std::vector<fs::path> files;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(dir, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
      if (it->is_regular_file() && is_mesh_file(it->path())) files.push_back(it->path());
    if (ec) throw InvalidOptions("batch: folder '" + dir.string() + "': " + ec.message());
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) add_file(f.string(), "");
  }

  void add_manifest(const fs::path& manifest) {
    std::ifstream in(manifest);
    if (!in) throw InvalidOptions("batch: manifest '" + manifest.string() + "' cannot be read");
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
      line = trimmed(line);
      if (line.empty() || line[0] == '#') continue;
      fs::path p(line);
      if (p.is_relative()) p = manifest.parent_path() / p;
      std::error_code ec;
      if (fs::is_directory(p, ec))
        add_folder(p);
      else if (!fs::exists(p, ec))
        add_file(p.string(),
                 "does not exist (" + manifest.string() + " line " + std::to_string(number) + ")");
      else
        add_file(p.string(), "");
    }
  }

  void add_file(const std::string& path, const std::string& problem) {
    std::error_code ec;
    const std::string key = fs::weakly_canonical(path, ec).string();
    if (!seen_.insert(ec ? path : key).second) return;
    const std::string stem = fs::path(path).stem().string();
    std::string name = stem.empty() ? "input" : stem;
    for (int k = 2; !names_.insert(name).second; ++k) name = stem + "_" + std::to_string(k);
    out_.push_back({path, name, problem});
  }

  std::vector<BatchInput> out_;
  std::set<std::string> seen_, names_;
};

nlohmann::json optional_json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

template <typename T>
std::string csv_optional(const std::optional<T>& v) {
  if (!v) return "";
  std::ostringstream s;
  s << std::setprecision(10) << *v;
  return s.str();
}

std::string csv_text(const std::vector<BatchRow>& rows) {
  std::ostringstream s;
  s << "input,name,status,run,exit_code,faces,base_faces,levels,rms_error_percent,"
       "hausdorff_percent,warnings,seconds,message\n";
  for (const BatchRow& r : rows)
    s << csv_field(r.input) << ',' << csv_field(r.name) << ',' << r.status << ',' << r.run << ','
      << r.exit_code << ',' << csv_optional(r.faces) << ',' << csv_optional(r.base_faces) << ','
      << csv_optional(r.levels) << ',' << csv_optional(r.rms_percent) << ','
      << csv_optional(r.hausdorff_percent) << ',' << r.warnings << ','
      << csv_optional(std::optional<double>(r.seconds)) << ',' << csv_field(r.message) << '\n';
  return s.str();
}

}  // namespace

std::vector<BatchInput> expand_inputs(const std::vector<std::string>& inputs) {
  Expander e;
  for (const std::string& a : inputs) e.add_argument(a);
  std::vector<BatchInput> out = e.take();
  if (out.empty())
    throw InvalidOptions("batch: the inputs name no mesh files (.obj .off .ply .stl)");
  return out;
}

std::vector<BatchInput> task_slice(const std::vector<BatchInput>& all, int task, int per_task) {
  const size_t begin = static_cast<size_t>(task) * static_cast<size_t>(per_task);
  if (begin >= all.size()) return {};
  const size_t end = std::min(all.size(), begin + static_cast<size_t>(per_task));
  return {all.begin() + static_cast<std::ptrdiff_t>(begin),
          all.begin() + static_cast<std::ptrdiff_t>(end)};
}

nlohmann::json BatchRow::to_json() const {
  auto opt_long = [](const std::optional<long>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  return {{"input", utf8_safe(input)},
          {"name", utf8_safe(name)},
          {"status", status},
          {"run", run},
          {"exit_code", exit_code},
          {"faces", opt_long(faces)},
          {"base_faces", opt_long(base_faces)},
          {"levels", levels ? nlohmann::json(*levels) : nlohmann::json(nullptr)},
          {"rms_error_percent", optional_json(rms_percent)},
          {"hausdorff_percent", optional_json(hausdorff_percent)},
          {"warnings", warnings},
          {"seconds", seconds},
          {"message", utf8_safe(message)},
          {"input_hash", input_hash},
          {"options", options}};
}

BatchRow BatchRow::from_json(const nlohmann::json& j) {
  BatchRow r;
  r.input = j.at("input").get<std::string>();
  r.name = j.at("name").get<std::string>();
  r.status = j.at("status").get<std::string>();
  r.run = j.value("run", "");
  r.exit_code = j.value("exit_code", -1);
  if (j.at("faces").is_number()) r.faces = j["faces"].get<long>();
  if (j.at("base_faces").is_number()) r.base_faces = j["base_faces"].get<long>();
  if (j.at("levels").is_number()) r.levels = j["levels"].get<int>();
  if (j.at("rms_error_percent").is_number()) r.rms_percent = j["rms_error_percent"].get<double>();
  if (j.at("hausdorff_percent").is_number())
    r.hausdorff_percent = j["hausdorff_percent"].get<double>();
  r.warnings = j.value("warnings", 0);
  r.seconds = j.value("seconds", 0.0);
  r.message = j.value("message", "");
  r.input_hash = j.value("input_hash", "");
  r.options = j.value("options", "");
  return r;
}

std::string BatchLayout::smr(const BatchInput& in) const {
  return (fs::path(outdir) / (in.name + ".smr")).string();
}
std::string BatchLayout::report(const BatchInput& in) const {
  return (fs::path(outdir) / (in.name + ".report.json")).string();
}
std::string BatchLayout::log(const BatchInput& in) const {
  return (fs::path(work()) / "logs" / (in.name + ".log")).string();
}
std::string BatchLayout::row(const BatchInput& in) const {
  return (fs::path(work()) / "rows" / (in.name + ".json")).string();
}
std::string BatchLayout::work() const { return (fs::path(outdir) / "batch").string(); }

void BatchLayout::create() const {
  for (const fs::path& d :
       {fs::path(outdir), fs::path(work()) / "rows", fs::path(work()) / "logs"}) {
    std::error_code ec;
    fs::create_directories(d, ec);
    if (ec || !fs::is_directory(d))
      throw InvalidOptions("batch: -o '" + outdir + "': cannot create '" + d.string() + "' (" +
                           (ec ? ec.message() : "not a directory") + ")");
  }
}

std::optional<BatchRow> read_row(const BatchLayout& layout, const BatchInput& in) {
  std::ifstream f(layout.row(in));
  if (!f) return std::nullopt;
  try {
    return BatchRow::from_json(nlohmann::json::parse(f));
  } catch (const std::exception&) {
    return std::nullopt;  // a row from another version, or damaged: convert again
  }
}

void write_row(const BatchLayout& layout, const BatchInput& in, const BatchRow& row) {
  const std::string text = json_text(row.to_json(), 2) + "\n";
  write_file_atomically(layout.row(in), [&](std::ostream& out) { out << text; });
}

std::optional<BatchRow> up_to_date(const BatchLayout& layout, const BatchInput& in,
                                   const std::string& options, const std::string& input_hash) {
  std::optional<BatchRow> r = read_row(layout, in);
  std::error_code ec;
  if (!r || r->status != "ok" || r->options != options || r->input_hash != input_hash ||
      r->input != in.path || !fs::is_regular_file(layout.smr(in), ec))
    return std::nullopt;
  r->run = "kept";
  return r;
}

void write_summary(const std::string& stem, const std::vector<BatchRow>& rows,
                   const std::string& options) {
  nlohmann::json counts = {{"ok", 0}, {"failed", 0}, {"missing", 0}};
  nlohmann::json list = nlohmann::json::array();
  for (const BatchRow& r : rows) {
    counts[r.status] = counts.value(r.status, 0) + 1;
    list.push_back(r.to_json());
  }
  const nlohmann::json j = {
      {"inputs", rows.size()}, {"counts", counts}, {"options", options}, {"rows", list}};
  const std::string json = json_text(j, 2) + "\n", csv = csv_text(rows);
  write_file_atomically(stem + ".json", [&](std::ostream& out) { out << json; });
  write_file_atomically(stem + ".csv", [&](std::ostream& out) { out << csv; });
}

}  // namespace semireg::tool

// semireg edit IN.smr -o OUT.smr [operations...]: multiresolution editing from the command line
// (docs/editing.md). The operations run in the order given: --replace-level J MESH (an edited
// level mesh as `semireg levels` wrote it; finer levels follow in their new frames),
// --detail-gain J=G|all=G, --translate x,y,z, --scale s, --rotate axis,degrees, --matrix FILE,
// --transfer-details FROM.smr (levels from --levels J..K). The provenance records the edits.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "command.hpp"
#include "memory_option.hpp"
#include "output_plan.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/core/version.hpp"
#include "semireg/domain/io/mesh_io.hpp"
#include "semireg/multires/edit.hpp"
#include "semireg/multires/hierarchy_io.hpp"

namespace semireg::tool {
namespace {

struct EditArgs {
  std::string input;
  std::string output;
  std::vector<std::string> replace_level;  // J, MESH, J, MESH, ...
  std::vector<std::string> detail_gain;
  std::vector<std::string> translate;
  std::vector<double> scale;
  std::vector<std::string> rotate;
  std::vector<std::string> matrix;
  std::vector<std::string> transfer;
  std::string levels;
  bool force_name = false;
};

// "a,b,c" -> numbers; InvalidOptions naming the option when a field is not a finite number.
std::vector<double> numbers(const std::string& option, const std::string& text) {
  std::vector<double> out;
  std::stringstream s(text);
  std::string field;
  while (std::getline(s, field, ',')) {
    char* end = nullptr;
    const double x = std::strtod(field.c_str(), &end);
    if (field.empty() || *end != '\0' || !std::isfinite(x))
      throw InvalidOptions(option + " " + text + ": '" + field + "' is not a number");
    out.push_back(x);
  }
  return out;
}

int level_number(const std::string& option, const std::string& text) {
  char* end = nullptr;
  const long j = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || j < 0 || j > 100)
    throw InvalidOptions(option + ": '" + text + "' is not a level number");
  return int(j);
}

// --rotate x,30 | y,30 | z,30 | ax,ay,az,degrees
multires::Similarity rotation(const std::string& text) {
  std::vector<double> v;
  Eigen::Vector3d axis;
  const std::string name = text.substr(0, text.find(','));
  if (name == "x" || name == "y" || name == "z") {
    axis = name == "x"   ? Eigen::Vector3d::UnitX()
           : name == "y" ? Eigen::Vector3d::UnitY()
                         : Eigen::Vector3d::UnitZ();
    v = numbers("--rotate", text.substr(name.size() + (name.size() < text.size() ? 1 : 0)));
    if (v.size() != 1) throw InvalidOptions("--rotate " + text + ": expected AXIS,DEGREES");
  } else {
    v = numbers("--rotate", text);
    if (v.size() != 4)
      throw InvalidOptions("--rotate " + text + ": expected x|y|z,DEGREES or AX,AY,AZ,DEGREES");
    axis = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  multires::Similarity m;
  m.rotation = multires::axis_rotation(axis, v.back());
  return m;
}

// --matrix FILE: 16 numbers (whitespace or commas, '#' comments), a row-major 4x4 homogeneous
// matrix acting on column vectors; exit 3 naming the file when it is not a similarity.
multires::Similarity matrix_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InvalidInput(path + ": cannot open the --matrix file");
  std::vector<double> v;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    line = line.substr(0, line.find('#'));
    for (char& c : line)
      if (c == ',' || c == '\t' || c == '\r') c = ' ';
    std::istringstream s(line);
    std::string field;
    while (s >> field) {
      char* end = nullptr;
      const double x = std::strtod(field.c_str(), &end);
      if (*end != '\0' || !std::isfinite(x))
        throw InvalidInput(path + ":" + std::to_string(line_no) + ": '" + field +
                           "' is not a finite number (--matrix wants 16 numbers, a 4x4 matrix)");
      v.push_back(x);
    }
  }
  if (v.size() != 16)
    throw InvalidInput(path + ": " + std::to_string(v.size()) +
                       " numbers, --matrix wants 16 (a row-major 4x4 matrix)");
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = v[size_t(4 * r + c)];
  try {
    return multires::similarity_from_matrix(m, path);
  } catch (const InvalidOptions& e) {
    throw InvalidInput(e.what());  // a bad file, not a bad option: exit 3 like other inputs
  }
}

std::pair<int, int> level_range(const std::string& text, int num_levels) {
  if (text.empty()) return {1, num_levels - 1};
  const size_t dots = text.find("..");
  if (dots == std::string::npos) {
    const int j = level_number("--levels", text);
    return {j, j};
  }
  return {level_number("--levels", text.substr(0, dots)),
          level_number("--levels", text.substr(dots + 2))};
}

//! Every path edit reads or writes, checked before any work (docs/cli.md, "Output files").
void check_outputs(const EditArgs& a) {
  OutputPlan plan;
  plan.add_input("input", a.input);
  for (size_t k = 1; k < a.replace_level.size(); k += 2)
    plan.add_input("--replace-level", a.replace_level[k]);
  for (const std::string& from : a.transfer) plan.add_input("--transfer-details", from);
  for (const std::string& m : a.matrix) plan.add_input("--matrix", m);
  plan.add_file("-o", a.output, {".smr"});
  plan.force_name = a.force_name;
  plan.offer_force_name = true;
  plan.check();
}

int run_edit(const EditArgs& a, const CLI::App& sub) {
  Timer timer;
  check_outputs(a);
  OutputBatch outputs;
  multires::Hierarchy h = multires::read_hierarchy(a.input);  // InvalidInput -> exit 3
  nlohmann::json edits = nlohmann::json::array();
  // parse_order lists an option once per value it took: k counts them (--replace-level takes two).
  std::map<const CLI::Option*, size_t> seen;
  for (const CLI::Option* opt : sub.parse_order()) {
    const std::string name = opt->get_name();
    size_t k = seen[opt]++;
    if (name == "--replace-level") {
      if (k % 2 == 1) continue;
      k /= 2;
      const int level = level_number(name, a.replace_level.at(2 * k));
      const std::string& path = a.replace_level.at(2 * k + 1);
      domain::TriMesh mesh = domain::read_mesh(path);
      h.edit(level, multires::level_control_from_mesh(h, level, mesh, path));
      edits.push_back({{"op", "replace-level"},
                       {"level", level},
                       {"mesh", utf8_safe(path)},
                       {"mesh_hash", multires::hash_file(path)}});
      progress("edit", "level " + std::to_string(level) + " replaced by " + path);
    } else if (name == "--detail-gain") {
      const std::string& g = a.detail_gain.at(k);
      const size_t eq = g.find('=');
      if (eq == std::string::npos)
        throw InvalidOptions("--detail-gain " + g + ": expected J=G or all=G");
      const std::vector<double> gain = numbers(name, g.substr(eq + 1));
      if (gain.size() != 1) throw InvalidOptions("--detail-gain " + g + ": expected one gain");
      const std::string lv = g.substr(0, eq);
      const int level = lv == "all" ? -1 : level_number(name, lv);
      multires::scale_details(&h, level, gain[0]);
      edits.push_back({{"op", "detail-gain"}, {"level", lv}, {"gain", gain[0]}});
      progress("edit", "details of " + (level < 0 ? std::string("every level") : "level " + lv) +
                           " x " + g.substr(eq + 1));
    } else if (name == "--translate" || name == "--scale" || name == "--rotate" ||
               name == "--matrix") {
      multires::Similarity m;
      nlohmann::json e = {{"op", name.substr(2)}};
      if (name == "--translate") {
        const std::vector<double> t = numbers(name, a.translate.at(k));
        if (t.size() != 3)
          throw InvalidOptions("--translate " + a.translate.at(k) + ": expected x,y,z");
        m.translation = Eigen::Vector3d(t[0], t[1], t[2]);
        e["by"] = t;
      } else if (name == "--scale") {
        m.scale = a.scale.at(k);
        if (!(m.scale > 0)) throw InvalidOptions("--scale: must be > 0");
        e["by"] = m.scale;
      } else if (name == "--matrix") {
        const std::string& path = a.matrix.at(k);
        m = matrix_file(path);
        e["file"] = utf8_safe(path);
        e["file_hash"] = multires::hash_file(path);
        e["scale"] = m.scale;
        e["translation"] = {m.translation.x(), m.translation.y(), m.translation.z()};
      } else {
        m = rotation(a.rotate.at(k));
        e["by"] = a.rotate.at(k);
      }
      multires::transform_hierarchy(&h, m);
      edits.push_back(e);
      progress("edit", name.substr(2) + " applied to every level");
    } else if (name == "--transfer-details") {
      const std::string& from = a.transfer.at(k);
      const multires::Hierarchy src = multires::read_hierarchy(from);
      const auto [first, last] = level_range(a.levels, h.num_levels);
      multires::transfer_details(&h, src, first, last, from);
      edits.push_back({{"op", "transfer-details"},
                       {"from", utf8_safe(from)},
                       {"from_hash", multires::hash_file(from)},
                       {"levels", std::to_string(first) + ".." + std::to_string(last)}});
      progress("edit", "details of levels " + std::to_string(first) + ".." + std::to_string(last) +
                           " from " + from);
    }
  }
  if (edits.empty()) progress("edit", "no operation given: the hierarchy is copied unchanged");

  // Provenance: the original options with the edits appended (an earlier edit's list continues).
  nlohmann::json opts = nlohmann::json::object();
  if (!h.provenance.options_json.empty()) {
    nlohmann::json old = nlohmann::json::parse(h.provenance.options_json, nullptr, false);
    if (old.is_object()) opts = old;
  }
  if (!opts.contains("edits") || !opts["edits"].is_array()) opts["edits"] = nlohmann::json::array();
  for (const auto& e : edits)
    opts["edits"].push_back(
        {{"input", utf8_safe(a.input)}, {"input_hash", multires::hash_file(a.input)}, {"edit", e}});
  h.provenance.options_json = json_text(opts);
  h.provenance.version = version();

  progress("edit", "writing " + a.output);
  multires::write_hierarchy(h, a.output);
  finish_command("edit", "", nlohmann::json(), {}, timer.seconds(), outputs);
  return kOk;
}

const Register reg(
    "edit",
    "Edit a .smr hierarchy: replace a level, scale details, move it, transfer details (in order)",
    [](CLI::App& sub) -> Runner {
      auto a = std::make_shared<EditArgs>();
      sub.add_option("input", a->input, "Hierarchy file (.smr)")->required();
      sub.add_option("-o,--output", a->output, "Output hierarchy file (.smr)")->required();
      sub.add_option(
             "--replace-level", a->replace_level,
             "J MESH: level J's control mesh as `semireg levels` wrote it, vertices moved (same "
             "vertices and faces); finer levels follow with their details")
          ->type_size(2)
          ->allow_extra_args(false);
      sub.add_option("--detail-gain", a->detail_gain,
                     "J=G or all=G: multiply level J's details by G")
          ->allow_extra_args(false);
      sub.add_option("--translate", a->translate, "x,y,z: move the whole hierarchy")
          ->allow_extra_args(false);
      sub.add_option("--scale", a->scale, "s > 0: scale the whole hierarchy about the origin")
          ->allow_extra_args(false);
      sub.add_option("--rotate", a->rotate,
                     "x|y|z,DEGREES or AX,AY,AZ,DEGREES: rotate about the origin")
          ->allow_extra_args(false);
      sub.add_option("--matrix", a->matrix,
                     "FILE: a 4x4 similarity matrix (16 numbers, row-major, column vectors; "
                     "uniform scale x rotation + translation) applied to the whole hierarchy")
          ->allow_extra_args(false);
      sub.add_option(
             "--transfer-details", a->transfer,
             "FROM.smr: take the details of another hierarchy on the same base connectivity")
          ->allow_extra_args(false);
      sub.add_option("--levels", a->levels,
                     "J..K (or J): the levels --transfer-details copies (default: all)");
      sub.add_flag("--force-name", a->force_name,
                   "Write the .smr under an -o name without the .smr extension");
      add_max_memory_option(sub);
      CLI::App* app = &sub;
      return [a, app]() -> int { return run_edit(*a, *app); };
    });

}  // namespace
}  // namespace semireg::tool

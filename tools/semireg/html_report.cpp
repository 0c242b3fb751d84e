#include "html_report.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "command.hpp"
#include "report_assets.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/core/version.hpp"
#include "semireg/domain/dump/decomposition_dumps.hpp"
#include "semireg/domain/io/atomic_file.hpp"
#include "semireg/domain/io/input_file.hpp"
#include "semireg/domain/query/surface_query.hpp"

namespace semireg::tool {
namespace {

namespace fs = std::filesystem;

std::string base64(const std::string& bytes) {
  static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const auto a = static_cast<unsigned char>(bytes[i]),
               b = static_cast<unsigned char>(bytes[i + 1]),
               c = static_cast<unsigned char>(bytes[i + 2]);
    out += abc[a >> 2];
    out += abc[((a & 3) << 4) | (b >> 4)];
    out += abc[((b & 15) << 2) | (c >> 6)];
    out += abc[c & 63];
  }
  if (i < bytes.size()) {
    const auto a = static_cast<unsigned char>(bytes[i]);
    const auto b = i + 1 < bytes.size() ? static_cast<unsigned char>(bytes[i + 1]) : 0;
    out += abc[a >> 2];
    out += abc[((a & 3) << 4) | (b >> 4)];
    out += i + 1 < bytes.size() ? abc[(b & 15) << 2] : '=';
    out += '=';
  }
  return out;
}

// Little-endian on every machine we build on (x86-64, arm64); the page reads typed arrays.
template <typename T>
std::string packed(const std::vector<T>& values) {
  std::string bytes(values.size() * sizeof(T), '\0');
  if (!values.empty()) std::memcpy(bytes.data(), values.data(), bytes.size());
  return base64(bytes);
}

std::string points_b64(const Eigen::MatrixX3d& p, Eigen::Index rows) {
  std::vector<float> v(static_cast<size_t>(rows) * 3);
  for (Eigen::Index i = 0; i < rows; ++i)
    for (int k = 0; k < 3; ++k) v[static_cast<size_t>(i) * 3 + k] = static_cast<float>(p(i, k));
  return packed(v);
}

std::string points_b64(const std::vector<domain::Vec3>& p) {
  std::vector<float> v;
  v.reserve(p.size() * 3);
  for (const domain::Vec3& q : p)
    for (int k = 0; k < 3; ++k) v.push_back(static_cast<float>(q[k]));
  return packed(v);
}

std::string faces_b64(const std::vector<domain::Face>& faces) {
  std::vector<std::uint32_t> v;
  v.reserve(faces.size() * 3);
  for (const domain::Face& f : faces)
    for (int k = 0; k < 3; ++k) v.push_back(static_cast<std::uint32_t>(f[k]));
  return packed(v);
}

using Edge = std::array<int, 2>;

//! The edges of level `level + 1` that lie on `edges` of level `level`: each edge (a, b) splits
//! at its edge vertex m, the one vertex the corner children of a and b in a face on ab share
//! (children of face f are 4f..4f+3, coarse vertices keep their indices: loop_refiner.hpp).
std::vector<Edge> split_edges(const multires::LoopRefiner& r, int level,
                              const std::vector<Edge>& edges) {
  const auto& faces = r.faces(level);
  const auto& fine = r.faces(level + 1);
  std::map<Edge, int> face_of;  // directed edge -> face
  for (size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) face_of[{faces[f][k], faces[f][(k + 1) % 3]}] = static_cast<int>(f);
  std::vector<Edge> out;
  out.reserve(edges.size() * 2);
  for (const Edge& e : edges) {
    auto it = face_of.find(e);
    if (it == face_of.end()) it = face_of.find({e[1], e[0]});
    if (it == face_of.end()) continue;
    const auto child_with = [&](int v) -> const domain::Face* {
      for (int c = 0; c < 4; ++c) {
        const domain::Face& t = fine[static_cast<size_t>(4 * it->second + c)];
        if (t[0] == v || t[1] == v || t[2] == v) return &t;
      }
      return nullptr;
    };
    const domain::Face* ca = child_with(e[0]);
    const domain::Face* cb = child_with(e[1]);
    if (!ca || !cb) continue;
    for (int m : *ca)
      if (m != e[0] && std::find(cb->begin(), cb->end(), m) != cb->end()) {
        out.push_back({e[0], m});
        out.push_back({m, e[1]});
        break;
      }
  }
  return out;
}

std::string edges_b64(const std::vector<Edge>& edges) {
  std::vector<std::uint32_t> v;
  v.reserve(edges.size() * 2);
  for (const Edge& e : edges) {
    v.push_back(static_cast<std::uint32_t>(e[0]));
    v.push_back(static_cast<std::uint32_t>(e[1]));
  }
  return packed(v);
}

std::vector<Edge> base_edges(const domain::TriMesh& base) {
  std::vector<Edge> out;  // every undirected edge once, boundary edges included
  for (const domain::Face& f : base.faces)
    for (int k = 0; k < 3; ++k)
      out.push_back({std::min(f[k], f[(k + 1) % 3]), std::max(f[k], f[(k + 1) % 3])});
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

//! The display level of level j: the finest level <= j within kReportDisplayFaces faces.
int display_level(const multires::LoopRefiner& r, int j) {
  int k = j;
  while (k > 0 && r.num_faces(k) > kReportDisplayFaces) --k;
  return k;
}

//! Distance of each point to the input surface.
std::vector<float> distances_to(const domain::TriMesh& input, const Eigen::MatrixX3d& p,
                                Eigen::Index rows) {
  std::vector<domain::Vec3> pts(static_cast<size_t>(rows));
  for (Eigen::Index i = 0; i < rows; ++i) pts[static_cast<size_t>(i)] = p.row(i).transpose();
  const std::vector<double> d = domain::SurfaceQuery(input).distances(pts);
  return std::vector<float>(d.begin(), d.end());
}

//! Every level's control mesh and limit surface (decimated for display above the cap), the base
//! and crease edges on each display connectivity, the finest level's distance to the input.
nlohmann::json levels_json(const multires::Hierarchy& h, const domain::TriMesh* input,
                           HtmlReportStats* stats) {
  const multires::LoopRefiner& r = *h.refiner;
  nlohmann::json levels = nlohmann::json::array();
  std::vector<std::vector<Edge>> base_at{base_edges(h.base)};
  std::vector<std::vector<Edge>> crease_at(1);
  for (const domain::CreaseEdge& c : h.base.creases)
    crease_at[0].push_back({std::min(c.v0, c.v1), std::max(c.v0, c.v1)});
  for (int j = 0; j < h.num_levels; ++j) {
    const int k = display_level(r, j);
    while (static_cast<int>(base_at.size()) <= k) {
      const int at = static_cast<int>(base_at.size()) - 1;
      base_at.push_back(split_edges(r, at, base_at[static_cast<size_t>(at)]));
      crease_at.push_back(split_edges(r, at, crease_at[static_cast<size_t>(at)]));
    }
    const Eigen::MatrixX3d& control = h.control[static_cast<size_t>(j)];
    Eigen::MatrixX3d limit;
    r.limit_at(j, control, &limit, nullptr);
    const Eigen::Index shown = r.num_vertices(k);
    nlohmann::json l = {{"level", j},
                        {"vertices", r.num_vertices(j)},
                        {"faces", r.num_faces(j)},
                        {"shown_from_level", k},
                        {"shown_vertices", shown},
                        {"shown_faces", r.num_faces(k)},
                        {"faces_b64", faces_b64(r.faces(k))},
                        {"control_b64", points_b64(control, shown)},
                        {"limit_b64", points_b64(limit, shown)},
                        {"base_edges", base_at[static_cast<size_t>(k)].size()},
                        {"base_edges_b64", edges_b64(base_at[static_cast<size_t>(k)])},
                        {"crease_edges", crease_at[static_cast<size_t>(k)].size()},
                        {"crease_edges_b64", edges_b64(crease_at[static_cast<size_t>(k)])}};
    if (k != j) ++stats->decimated_levels;
    if (j == h.num_levels - 1 && input) {
      const std::vector<float> d = distances_to(*input, limit, shown);
      l["error_b64"] = packed(d);
      l["error_max"] = d.empty() ? 0.f : *std::max_element(d.begin(), d.end());
    }
    levels.push_back(std::move(l));
  }
  return levels;
}

nlohmann::json partition_json(const domain::TriMesh& m, const std::vector<domain::Color>& colors) {
  std::vector<std::uint8_t> rgb;
  rgb.reserve(colors.size() * 3);
  for (const domain::Color& c : colors)
    for (int k = 0; k < 3; ++k)
      rgb.push_back(static_cast<std::uint8_t>(std::lround(std::clamp(c[k], 0.f, 1.f) * 255.f)));
  return {{"vertices", m.num_vertices()},
          {"faces", m.num_faces()},
          {"positions_b64", points_b64(m.positions)},
          {"faces_b64", faces_b64(m.faces)},
          {"colors_b64", packed(rgb)}};
}

//! The region palette for the legend: region_color of each region the run reports.
nlohmann::json palette_json(const nlohmann::json& run) {
  int regions = 0;
  const nlohmann::json::json_pointer at("/base/decompose/stages/quantize/num_regions");
  if (run.is_object() && run.contains(at) && run[at].is_number()) regions = run[at].get<int>();
  nlohmann::json p = nlohmann::json::array();
  for (int r = 0; r < std::min(regions, 256); ++r) {
    const domain::Color c = domain::region_color(r);
    p.push_back({c[0], c[1], c[2]});
  }
  return p;
}

nlohmann::json panels_json(const std::vector<ReportPanel>& panels) {
  nlohmann::json a = nlohmann::json::array();
  for (const ReportPanel& p : panels)
    a.push_back({{"file", p.file},
                 {"title", p.title},
                 {"caption", p.caption},
                 {"src", "data:image/png;base64," + base64(p.png)}});
  return a;
}

nlohmann::json page_json(const HtmlReportData& d, HtmlReportStats* stats) {
  nlohmann::json j;
  j["command"] = d.command;
  j["version"] = version();
  j["three_version"] = three_js_version();
  j["run"] = d.run;
  j["failure"] = d.failure;
  j["exit_code"] = d.exit_code;
  j["log"] = d.log.is_array() ? d.log : nlohmann::json::array();
  j["panels"] = panels_json(d.panels);
  j["palette"] = palette_json(d.run);
  j["display_faces"] = kReportDisplayFaces;
  j["missing"] = d.missing;
  if (d.hierarchy) {
    progress(d.command, "html: packing " + std::to_string(d.hierarchy->num_levels) + " levels");
    j["levels"] = levels_json(*d.hierarchy, d.input, stats);
    j["guards_b64"] = points_b64(d.guards);
    j["fallbacks_b64"] = points_b64(d.fallbacks);
    j["num_guards"] = d.guards.size();
    j["num_fallbacks"] = d.fallbacks.size();
  }
  if (d.partition) j["partition"] = partition_json(d.partition->first, d.partition->second);
  return j;
}

//! `text` with every `marker` replaced by `value` (markers are unique in the template).
void replace(std::string& text, const std::string& marker, const std::string& value) {
  const size_t at = text.find(marker);
  if (at == std::string::npos) throw ProcessingError("html report: template lacks " + marker);
  text.replace(at, marker.size(), value);
}

}  // namespace

std::vector<ReportPanel> read_report_panels(const std::string& dump_dir) {
  static const std::vector<std::array<const char*, 3>> known = {
      {"param.png", "Parameterization (Fig. 5c)",
       "The cut mesh M1 flattened into the unit square: mesh edges grey, the two sides of each "
       "seam in their own colour, the real boundary white."},
      {"shape.png", "Shape image (Fig. 5d)", "Normals of p(M1) as colours, (n + 1) / 2 per axis."},
      {"quantized.png", "Quantized image (Fig. 5e)",
       "The smoothed shape image with each pixel coloured by its K-means cluster centre."},
      {"regions.png", "Regions (Fig. 5f)",
       "The connected regions after cleanup, one colour per region (the legend's palette)."},
      {"curves.png", "Curves (Fig. 5g)",
       "Region curves white, domain boundary yellow, seams cyan over the dimmed regions; "
       "junctions red, boundary nodes magenta."},
      {"triangulation.png", "Triangulation (Fig. 5i, j)",
       "The constrained Delaunay triangulation in the plane: simplified curves solid, added edges "
       "dashed, Steiner points marked, faces tinted by region."},
      {"stretch.png", "Stretch map (Fig. 8a)",
       "Zoom lens: the smoothed log compression of the parameterization, black least, white most."},
      {"zoom_mask.png", "Zoom mask (Fig. 8b)",
       "Zoom lens: the thresholded mask white, the accepted lenses red."}};
  std::vector<ReportPanel> out;
  std::error_code ec;
  if (dump_dir.empty() || !fs::is_directory(dump_dir, ec)) return out;
  const auto add = [&](const fs::path& p, const std::string& title, const std::string& caption) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    if (in.bad()) throw IoError(p.string() + ": cannot read the panel");
    out.push_back({p.filename().string(), title, caption, bytes.str()});
  };
  for (const auto& k : known)
    if (fs::is_regular_file(fs::path(dump_dir) / k[0], ec))
      add(fs::path(dump_dir) / k[0], k[1], k[2]);
  std::vector<fs::path> lens;  // lens_<k>_{shape,regions,curves}.png: the zoom lens' own panels
  for (const auto& e : fs::directory_iterator(dump_dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("lens_", 0) == 0 && e.path().extension() == ".png") lens.push_back(e.path());
  }
  std::sort(lens.begin(), lens.end());
  for (const fs::path& p : lens)
    add(p, "Lens " + p.stem().string().substr(5),
        "The zoom lens' own decomposition (its shape image, regions or curves), Fig. 8.");
  return out;
}

std::optional<std::pair<domain::TriMesh, std::vector<domain::Color>>> read_partition(
    const std::string& dump_dir) {
  const fs::path path = fs::path(dump_dir) / "partition.ply";
  std::error_code ec;
  if (dump_dir.empty() || !fs::is_regular_file(path, ec)) return std::nullopt;
  std::ifstream in(path);
  const auto bad = [&](const std::string& what) {
    return InvalidInput(path.string() + ": " + what);
  };
  long nv = -1, nf = -1;
  for (std::string line; std::getline(in, line) && line != "end_header";) {
    std::istringstream s(line);
    std::string element, name;
    long n = 0;
    if (s >> element >> name >> n && element == "element") (name == "vertex" ? nv : nf) = n;
  }
  if (nv < 0 || nf < 0) throw bad("no vertex or face element in the header");
  std::pair<domain::TriMesh, std::vector<domain::Color>> out;
  out.first.positions.resize(static_cast<size_t>(nv));
  for (auto& p : out.first.positions)
    if (!(in >> p.x() >> p.y() >> p.z())) throw bad("short vertex list");
  out.first.faces.resize(static_cast<size_t>(nf));
  out.second.resize(static_cast<size_t>(nf));
  for (long f = 0; f < nf; ++f) {
    int n = 0, c[3] = {0, 0, 0};
    domain::Face& t = out.first.faces[static_cast<size_t>(f)];
    if (!(in >> n >> t[0] >> t[1] >> t[2] >> c[0] >> c[1] >> c[2]) || n != 3)
      throw bad("face " + std::to_string(f) + " is not a coloured triangle");
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= nv) throw bad("face " + std::to_string(f) + " index out of range");
      out.second[static_cast<size_t>(f)][k] = static_cast<float>(c[k]) / 255.f;
    }
  }
  return out;
}

HtmlCapture::HtmlCapture(const std::string& user_dump_dir, bool panels)
    : dump_dir_(user_dump_dir), log_(std::make_shared<nlohmann::json>(nlohmann::json::array())) {
  if (dump_dir_.empty() && panels) {
    std::string name = (fs::temp_directory_path() / "semireg-html-XXXXXX").string();
    if (!mkdtemp(name.data())) throw IoError("convert --html: cannot create a temporary folder");
    dump_dir_ = name;
    private_ = true;
  }
  const bool print = progress_enabled();  // -q: recorded, not printed
  set_progress_enabled(true);
  auto log = log_;
  auto timer = std::make_shared<Timer>();
  set_progress_sink([print, log, timer](const std::string& stage, const std::string& message) {
    log->push_back({timer->seconds(), stage, message});
    if (print) std::fprintf(stderr, "[%s] %s\n", stage.c_str(), message.c_str());
  });
}

HtmlCapture::~HtmlCapture() {
  std::error_code ec;
  if (private_) fs::remove_all(dump_dir_, ec);
}

nlohmann::json HtmlCapture::log() const { return *log_; }

HtmlReportStats write_html_report(const std::string& path, const HtmlReportData& data) {
  Timer timer;
  HtmlReportStats stats;
  stats.shown_faces_max = kReportDisplayFaces;
  std::string json = json_text(page_json(data, &stats));
  // Inside <script>, "</" could end the element early; "<\/" is the same JSON string.
  for (size_t at = 0; (at = json.find("</", at)) != std::string::npos; at += 3)
    json.replace(at, 2, "<\\/");
  std::string page = report_template();
  replace(page, "@SEMIREG_THREE_CORE@", three_core_js());
  replace(page, "@SEMIREG_THREE_MODULE@", three_module_js());
  replace(page, "@SEMIREG_ORBIT_CONTROLS@", orbit_controls_js());
  replace(page, "@SEMIREG_DATA@", json);
  write_file_atomically(path, [&](std::ostream& out) { out << page; });
  stats.bytes = static_cast<long>(page.size());
  stats.seconds = timer.seconds();
  return stats;
}

}  // namespace semireg::tool

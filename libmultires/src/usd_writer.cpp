#include "semireg/multires/usd_writer.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>

#include "semireg/domain/core/error.hpp"

namespace semireg::multires {

void UsdExportOptions::validate(int num_levels) const {
  if (!all_levels && (level < -1 || level >= num_levels))
    throw InvalidOptions("export: level " + std::to_string(level) +
                         ": the hierarchy has levels 0 to " + std::to_string(num_levels - 1));
  if (up_axis != "Y" && up_axis != "Z")
    throw InvalidOptions("export: up_axis '" + up_axis + "': must be Y or Z");
  if (!(meters_per_unit > 0) || !std::isfinite(meters_per_unit))
    throw InvalidOptions("export: meters_per_unit must be a finite number > 0");
  bool ident = !prim_name.empty() && !std::isdigit(static_cast<unsigned char>(prim_name[0]));
  for (char c : prim_name)
    ident = ident && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
  if (!ident)
    throw InvalidOptions("export: prim_name '" + prim_name +
                         "': must be letters, digits and _ , not starting with a digit");
}

std::string usd_variant_name(int level) { return "level_" + std::to_string(level); }

namespace {

// %.9g: a float (point3f) read back is the float nearest the double we hold.
std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

std::string tuple(double a, double b, double c) {
  return "(" + num(a) + ", " + num(b) + ", " + num(c) + ")";
}

// Writes `items` values as a USD array, a few per line (long arrays stay readable in a diff).
template <class F>
void write_array(std::ostream& out, const std::string& indent, size_t items, F item) {
  out << "[";
  for (size_t i = 0; i < items; ++i) {
    if (i) out << (i % 8 == 0 ? ",\n" + indent + "    " : ", ");
    out << item(i);
  }
  out << "]";
}

// UsdGeomMesh's crease and corner arrays for a level's inherited tags (OpenSubdiv's sharpness,
// as UsdGeomMesh takes it): each crease edge a run of two vertices.
void write_tags(const domain::TriMesh& m, std::ostream& out, const std::string& indent) {
  if (!m.creases.empty()) {
    out << indent << "int[] creaseIndices = ";
    write_array(out, indent, 2 * m.creases.size(), [&](size_t i) {
      const auto& c = m.creases[i / 2];
      return std::to_string(i % 2 ? c.v1 : c.v0);
    });
    out << "\n" << indent << "int[] creaseLengths = ";
    write_array(out, indent, m.creases.size(), [](size_t) { return std::string("2"); });
    out << "\n" << indent << "float[] creaseSharpnesses = ";
    write_array(out, indent, m.creases.size(),
                [&](size_t i) { return num(m.creases[i].sharpness); });
    out << "\n";
  }
  if (!m.corners.empty()) {
    out << indent << "int[] cornerIndices = ";
    write_array(out, indent, m.corners.size(),
                [&](size_t i) { return std::to_string(m.corners[i].v); });
    out << "\n" << indent << "float[] cornerSharpnesses = ";
    write_array(out, indent, m.corners.size(),
                [&](size_t i) { return num(m.corners[i].sharpness); });
    out << "\n";
  }
}

// The attributes of level j's control mesh (points, topology, extent, finest-level colours,
// crease and corner tags).
void write_level(const Hierarchy& h, int j, std::ostream& out, const std::string& indent,
                 UsdExportReport* report) {
  const domain::TriMesh m = h.level_mesh(j);
  for (int v = 0; v < m.num_vertices(); ++v)
    if (!m.positions[size_t(v)].allFinite())
      throw InvalidInput("export: level " + std::to_string(j) + " vertex " + std::to_string(v) +
                         " is not finite");
  const auto [lo, hi] = domain::bounding_box(m);
  out << indent << "float3[] extent = [" << tuple(lo.x(), lo.y(), lo.z()) << ", "
      << tuple(hi.x(), hi.y(), hi.z()) << "]\n";
  out << indent << "int[] faceVertexCounts = ";
  write_array(out, indent, m.faces.size(), [](size_t) { return std::string("3"); });
  out << "\n" << indent << "int[] faceVertexIndices = ";
  write_array(out, indent, m.faces.size() * 3,
              [&](size_t i) { return std::to_string(m.faces[i / 3][i % 3]); });
  out << "\n" << indent << "point3f[] points = ";
  write_array(out, indent, m.positions.size(), [&](size_t i) {
    const auto& p = m.positions[i];
    return tuple(p.x(), p.y(), p.z());
  });
  out << "\n";
  if (m.has_colors()) {
    out << indent << "color3f[] primvars:displayColor = ";
    write_array(out, indent, m.colors.size(), [&](size_t i) {
      const auto& c = m.colors[i];
      return tuple(c[0], c[1], c[2]);
    });
    out << " (\n" << indent << "    interpolation = \"vertex\"\n" << indent << ")\n";
  }
  write_tags(m, out, indent);
  // Levels are written coarse to fine: the last one is the default (finest) variant.
  report->points = m.num_vertices();
  report->faces = m.num_faces();
  report->colors = m.has_colors();
  report->creases = static_cast<int>(m.creases.size());
  report->corners = static_cast<int>(m.corners.size());
  ++report->levels_written;
}

}  // namespace

UsdExportReport write_usda(const Hierarchy& h, std::ostream& out, const UsdExportOptions& o) {
  o.validate(h.num_levels);
  UsdExportReport report;
  const int finest = h.num_levels - 1;
  const int level = o.level < 0 ? finest : o.level;
  out << "#usda 1.0\n(\n"
      << "    defaultPrim = \"" << o.prim_name << "\"\n"
      << "    doc = \"semireg export: Loop subdivision control mesh"
      << (o.all_levels ? "es of every level" : " of level " + std::to_string(level)) << "\"\n"
      << "    metersPerUnit = " << num(o.meters_per_unit) << "\n"
      << "    upAxis = \"" << o.up_axis << "\"\n)\n\n";
  out << "def Mesh \"" << o.prim_name << "\"";
  if (o.all_levels)
    out << " (\n    variants = {\n        string level = \"" << usd_variant_name(finest)
        << "\"\n    }\n    prepend variantSets = \"level\"\n)";
  out << "\n{\n";
  // Our faces are counter-clockwise seen from outside: USD's rightHanded.
  out << "    uniform token orientation = \"rightHanded\"\n"
      << "    uniform token subdivisionScheme = \"loop\"\n"
      << "    token interpolateBoundary = \"edgeAndCorner\"\n";
  if (!o.all_levels) {
    write_level(h, level, out, "    ", &report);
  } else {
    out << "    variantSet \"level\" = {\n";
    for (int j = 0; j < h.num_levels; ++j) {
      out << "        \"" << usd_variant_name(j) << "\" {\n";
      write_level(h, j, out, "            ", &report);
      out << "        }\n";
    }
    out << "    }\n";
  }
  out << "}\n";
  return report;
}

}  // namespace semireg::multires

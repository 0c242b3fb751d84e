#pragma once
//! \file usd_writer.hpp
//! A hierarchy as USD text (.usda, docs/export.md): one UsdGeomMesh prim per export with
//! `subdivisionScheme = "loop"`, so renderers that subdivide (OpenSubdiv) see the Loop limit
//! surface of the written control mesh. Written directly, without a USD library. Crease and
//! corner arrays (creaseIndices, creaseLengths, creaseSharpnesses, cornerIndices,
//! cornerSharpnesses) are written when the level has tags: each level's as the Loop refinement
//! inherited them (LoopRefiner::creases), so every variant renders the same limit surface.
#include <ostream>
#include <string>
#include <vector>

#include "semireg/multires/hierarchy.hpp"

namespace semireg::multires {

struct UsdExportOptions {
  int level = -1;                  //!< the level written (-1: the finest); ignored with all_levels
  bool all_levels = false;         //!< every level as a variant of the variant set `level`
  std::string up_axis = "Y";       //!< stage upAxis: "Y" or "Z"
  double meters_per_unit = 1.0;    //!< stage metersPerUnit, > 0
  std::string prim_name = "mesh";  //!< the Mesh prim (and defaultPrim): a USD identifier
  //! \throws InvalidOptions naming the field and the rule (`num_levels`: the hierarchy's).
  void validate(int num_levels) const;
};

struct UsdExportReport {
  int levels_written = 0;
  int points = 0;  //!< of the default (written or finest) level
  int faces = 0;
  bool colors = false;  //!< primvars:displayColor written (finest level)
  int creases = 0;      //!< crease edges written for the default level (2-vertex runs)
  int corners = 0;      //!< corner vertices written for the default level
  std::vector<std::string> warnings;
};

//! Variant name of level j in the variant set `level` ("level_0", ...).
std::string usd_variant_name(int level);

//! Writes the .usda text of `h` to `out`. Faces are counter-clockwise seen from outside, so the
//! orientation is "rightHanded". \throws InvalidOptions (options), InvalidInput (a non-finite
//! control point: nothing useful can be written).
UsdExportReport write_usda(const Hierarchy& h, std::ostream& out, const UsdExportOptions& options);

}  // namespace semireg::multires

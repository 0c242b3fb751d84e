#pragma once
//! \file mesh_io.hpp
//! Reading and writing triangle meshes: OBJ, OFF (COFF colours), PLY (ascii and binary,
//! vertex colours), STL (ascii and binary). The readers are semireg's own (docs/io.md says why):
//! they never drop an element silently and name the first offending element in every error.
#include <string>
#include <vector>

#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::domain {

//! What read_mesh found and changed while reading.
struct ReadReport {
  std::string
      format;  //!< "off", "coff", "obj", "ply-ascii", "ply-binary", "stl-ascii", "stl-binary"
  int num_input_vertices = 0;         //!< vertices as stored in the file (STL: 3 per facet)
  int num_input_polygons = 0;         //!< faces as stored in the file, any number of sides
  int num_polygons_triangulated = 0;  //!< input faces with more than 3 sides, split into triangles
  int num_welded_vertices = 0;        //!< vertices merged into an exactly coincident one (STL only)
  bool had_colors = false;            //!< per-vertex colours were read
  //! What follows the content the header announced (OFF lines after the announced faces, PLY
  //! data after the last element, ascii STL lines after `endsolid`), e.g. "5 more lines after
  //! the 4 faces the OFF header announces (first: line 11)"; empty when nothing does. Ignored
  //! with a warning, or an error with ReadOptions::strict.
  std::string trailing_content;
  std::vector<std::string> warnings;  //!< ignored content (face colours, normals, extra elements)
};

struct ReadOptions {
  //! Content after what the header announced (ReadReport::trailing_content) is an error instead
  //! of a warning: the header's counts may be wrong, and the mesh read would be short.
  bool strict = false;
};

//! Reads OBJ, OFF (COFF colours), PLY (ascii/binary, vertex colours), STL (ascii/binary).
//! The extension (case-insensitive: .obj .off .ply .stl) chooses the format family; the content
//! chooses ascii or binary (binary STL: exactly 84 + 50 n bytes). Polygons with more than three
//! sides are triangulated by ear clipping in their best-fit plane (docs/io.md). Exactly coincident
//! vertices of STL files are welded (an STL file stores every facet corner separately).
//! No validation of the surface beyond what parsing needs: see validate_and_repair / load_mesh.
//! \throw InvalidInput "<file>: <problem> (first: ...)" for anything wrong: missing file,
//!        directory, empty or truncated file, syntax error, counts that do not match the content,
//!        non-finite coordinates, out-of-range or negative indices, a face repeating a vertex,
//!        an unsupported extension; with `options.strict`, content after what the header
//!        announced.
TriMesh read_mesh(const std::string& path, const ReadOptions& options,
                  ReadReport* report = nullptr);
//! read_mesh with the default ReadOptions (trailing content is a warning).
TriMesh read_mesh(const std::string& path, ReadReport* report = nullptr);

//! Writes OBJ/OFF/PLY chosen by the extension, with colours when the mesh has them: OFF as COFF
//! (0-255 integers), PLY binary little-endian with double coordinates and uchar colours, OBJ with
//! the common `v x y z r g b` extension (OpenMesh's OBJ writer cannot write colours). Coordinates
//! are written so that they read back bit-identical. Uses write_file_atomically.
//! \throw InvalidOptions unknown extension, IoError when the file cannot be written.
void write_mesh(const TriMesh& mesh, const std::string& path);

//! write_mesh with #V per-vertex unit normals: OBJ `vn` lines (faces `f a//a b//b c//c`), PLY
//! float `nx ny nz` after the coordinates. read_mesh reads both back (ignoring the normals).
//! \throw InvalidOptions for .off (no normals there), ProcessingError when the count is not #V.
void write_mesh(const TriMesh& mesh, const std::string& path, const std::vector<Vec3>& normals);

}  // namespace semireg::domain

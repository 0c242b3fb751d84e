#pragma once
//! \file decomposition_dumps.hpp
//! Everything the decomposition draws: the `--dump-dir` panels of every stage (paper Figure 5
//! c–j, Figure 8 a–b), the face clustering output, and the DumpWriter observer that writes them
//! as the stages report their results. No stage file includes the image writer; they only
//! compute. One palette: region_color. Every file is written atomically (IoError on failure, no
//! partial file).
#include <functional>
#include <string>
#include <vector>

#include "semireg/domain/decompose/cut.hpp"
#include "semireg/domain/decompose/decompose_observer.hpp"
#include "semireg/domain/decompose/edge_curves.hpp"
#include "semireg/domain/decompose/parameterize.hpp"
#include "semireg/domain/decompose/quantize.hpp"
#include "semireg/domain/decompose/shape_image.hpp"
#include "semireg/domain/decompose/triangulate.hpp"
#include "semireg/domain/decompose/zoom_lens.hpp"
#include "semireg/domain/dump/image_io.hpp"
#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::domain {

//! The one region palette of every panel: a distinct, deterministic colour for region `region`
//! (golden-ratio hue walk); grey for -1.
Color region_color(int region);

//! quantized.png: every valid pixel coloured by its K-means cluster centre ((n + 1) / 2),
//! background black. Row y = 0 (smallest v) is the bottom row of the picture.
void write_quantized_png(const std::string& path, const RegionMap& regions);

//! regions.png: a distinct colour per region (region_color), background black.
void write_regions_png(const std::string& path, const RegionMap& regions);

//! curves.png: the regions (dimmed), the curves on top (region curves white, domain boundary
//! yellow, seams cyan), nodes marked (junctions red, boundary nodes magenta), at `scale` × the
//! image resolution (1..8).
void write_curves_png(const std::string& path, const RegionMap& regions, const ShapeImage& image,
                      const CurveNetwork& network, int scale = 2);

//! Maps a uv point to the surface (p^-1, e.g. InverseMap).
using LiftFunction = std::function<Vec3(const Vec2&)>;

//! wireframe.obj: every curve mapped to 3D as an OBJ polyline (`v` records, one `l` record per
//! curve). Points that are M1 vertices (boundary/seam curves, boundary nodes) use the exact
//! vertex position of `cut.mesh`; every other point goes through `lift`. Seam twins are written
//! once (side 0).
void write_wireframe_obj(const std::string& path, const CurveNetwork& network, const CutMesh& cut,
                         const LiftFunction& lift);

//! partition.ply: the INPUT mesh (ascii PLY) with each face coloured by its region
//! (region_color of regions.face_region of an M1 face mapped through cut.input_face).
//! \throw InvalidInput when cut.input_face does not index `input`'s faces.
void write_partition_ply(const std::string& path, const TriMesh& input, const CutMesh& cut,
                         const RegionMap& regions);

//! Dump panel `param.png` (Figure 5c): the flat mesh as a wireframe (grey), seam sides (one
//! colour per side), real boundary (white), on black; `image_size` pixels on the longest side.
//! \throw IoError (no partial file).
void write_param_panel(const std::string& path, const CutMesh& cut, const Parameterization& param,
                       int image_size = 1024);

//! Dump panel `shape.png` (Figure 5d): values v shown as (v + 1) / 2, background black.
//! \throw IoError (no partial file).
void write_shape_panel(const std::string& path, const ShapeImage& image);

//! stretch.png (paper Figure 8a): the smoothed log compression, contrast-stretched between its
//! 1st and 99th percentile (black = least, white = most compressed), background dark blue.
void write_stretch_png(const std::string& path, const ShapeImage& image,
                       const ZoomLensResult& zoom);
//! zoom_mask.png (Figure 8b): the thresholded mask white, the accepted lenses' pixels red.
void write_zoom_mask_png(const std::string& path, const ShapeImage& image,
                         const ZoomLensResult& zoom);

//! triangulation.png (paper Figure 5 i, j): the uv triangulation, constraints solid, the edges
//! the triangulation added dashed, Steiner points marked, faces tinted by region
//! (region_color dimmed, the colours of regions.png).
//! \throw IoError (no partial file).
void write_triangulation_png(const std::string& path, const PlanarTriangulation& tri,
                             int image_size = 1024);
//! The triangulation.png canvas (`image_size` pixels on the longest side plus an 8-pixel margin).
//! \throw InvalidInput for an empty triangulation.
RgbImage draw_triangulation(const PlanarTriangulation& tri, int image_size = 1024);

//! The `--dump-dir` writer: a DecomposeObserver that draws what each stage made into `dir`
//! (param.png, shape.png, quantized.png, regions.png, partition.ply, with the zoom lens
//! stretch.png, zoom_mask.png and lens_k_{shape,regions,curves}.png, lens_k.obj; curves.png,
//! wireframe.obj, triangulation.png, base.obj), each file atomically.
class DumpWriter : public DecomposeObserver {
 public:
  //! Creates `dir` if missing (IoError if it cannot). `input` (the mesh being decomposed, for
  //! partition.ply) must outlive the writer.
  DumpWriter(std::string dir, const TriMesh& input);
  void flattened(const FlatDomain& domain) override;
  void shape_image(const ShapeImage& image) override;
  void regions(const FlatDomain& domain, const RegionMap& regions) override;
  void zoom_lens(const ShapeImage& image, const ZoomLensResult& zoom) override;
  void curves(const FlatDomain& domain, const ShapeImage& image, const RegionMap& regions,
              const CurveNetwork& network) override;
  void triangulation(const PlanarTriangulation& tri) override;
  void base_mesh(const BaseMesh& base) override;
  const std::vector<std::string>& files() const { return files_; }  //!< in writing order
  double seconds() const { return seconds_; }                       //!< time spent writing

 private:
  template <class Write>
  void write(const std::string& name, const Write& write_file);
  std::string dir_;
  const TriMesh& input_;
  std::vector<std::string> files_;
  double seconds_ = 0.0;
};

}  // namespace semireg::domain

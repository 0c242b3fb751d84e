#pragma once
//! \file quantize.hpp
//! Paper §3.2: smooth the shape image, colour-quantize it with K-means, and clean the result up
//! into regions (connected components merged across seams, small ones merged by 3D area).
#include <cstdint>
#include <string>
#include <vector>

#include "semireg/domain/decompose/cut.hpp"
#include "semireg/domain/decompose/shape_image.hpp"
#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::domain {

struct QuantizeOptions {
  int num_clusters = 14;       //!< K, in [1, 64]; K = 14 seeds with the 14 cube directions
                               //!< (paper), any other K with k-means++ (fixed `seed`)
  double blur_sigma_px = 1.5;  //!< Gaussian blur before clustering, in pixels; 0 = none, <= 20
  int max_iterations = 300;    //!< K-means iteration cap, >= 1 (reported if reached; late
                               //!< iterations are cheap: Hamerly bounds skip settled pixels)
  double min_region_area_fraction = 0.01;  //!< regions below this fraction of the total 3D
                                           //!< area merge into a neighbour; in [0, 0.5)
  std::uint64_t seed = 1;                  //!< seed of the k-means++ initialisation (K != 14)
  void validate() const;  //!< throws InvalidOptions naming the field, value and rule
};

//! The regions of a shape image (one per pixel) and per M1 face.
struct RegionMap {
  int width = 0;           //!< = ShapeImage::width
  int height = 0;          //!< = ShapeImage::height
  std::vector<int> label;  //!< #pixels region id in [0, num_regions), -1 background
  int num_regions = 0;
  std::vector<Vec3> mean_normal;  //!< #regions 3D-area-weighted mean unit normal (input normals)
  std::vector<double> area_3d;    //!< #regions surface area (world units²) via the face buffer
  std::vector<int> face_region;   //!< #F(M1): majority region of the face's pixel centres; for
                                  //!< faces with no pixel centre, the region of the nearest
                                  //!< face (breadth-first over M1 edge adjacency) that has one
  std::vector<int> cluster;       //!< #pixels K-means cluster in [0, K), -1 background
  std::vector<Vec3> cluster_centers;  //!< #K final K-means centres (unnormalised means)
  std::vector<int> region_cluster;    //!< #regions the cluster of the region's largest component

  int index(int x, int y) const { return y * width + x; }
  //! Region at pixel (x, y); -1 for background and for pixels outside the image.
  int at(int x, int y) const {
    return (x < 0 || y < 0 || x >= width || y >= height) ? -1 : label[index(x, y)];
  }
};

struct QuantizeReport {
  int iterations = 0;                   //!< K-means iterations run
  bool converged = false;               //!< no pixel changed cluster in the last iteration
  int num_clusters_used = 0;            //!< non-empty clusters
  int num_components_before_merge = 0;  //!< connected components (merged across seams)
  int num_regions = 0;                  //!< after merging small components
  int num_valid_pixels = 0;
  double total_area_3d = 0.0;  //!< sum of pixel areas in 3D (≈ surface area of M1)
  std::vector<std::string> warnings;
  double seconds = 0.0;
  std::string brief() const;
};

//! Quantize a normal (or other 3-channel) shape image into regions (paper §3.2).
//! Steps: Gaussian blur over valid pixels only (renormalised by the blurred validity mask, then
//! renormalised to unit length); K-means until no pixel changes (or `max_iterations`);
//! 4-connected components of equal cluster, joined across seams when the faces on both sides
//! carry the same cluster; components below `min_region_area_fraction` of the 3D area merged
//! (smallest first) into the adjacent region with the most similar mean normal, until none.
//! Region ids are numbered in the scan order of their first pixel (deterministic).
//! \param uv  #V(M1) uv coordinates (Parameterization::uv), used for the per-face 3D/uv area
//!            ratio of each pixel.
//! \pre `image` has at least one valid pixel and its face ids index `cut.mesh.faces`.
//! \throw InvalidInput on an empty image or inconsistent sizes; InvalidOptions via validate().
RegionMap quantize(const ShapeImage& image, const CutMesh& cut, const std::vector<Vec2>& uv,
                   const QuantizeOptions& options = {}, QuantizeReport* report = nullptr);

//! The 14 K-means seeds of the paper: 6 cube face centres, then 8 cube vertices, normalised.
std::vector<Vec3> cube_directions();

}  // namespace semireg::domain

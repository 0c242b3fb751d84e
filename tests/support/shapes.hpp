#pragma once
// The procedural test shapes, one of each (library semireg_test_shapes): triangle meshes with
// known exact counts and orientation, for every test that needs a mesh it can count. Each is
// built the same way every time (fixed vertex and face order), so a test may name vertices.
#include <Eigen/Core>
#include <array>
#include <set>
#include <utility>
#include <vector>

#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::test {

//! The regular icosahedron on the 12 points (0, ±1, ±t), (±1, ±t, 0), (±t, 0, ±1), t the golden
//! ratio (circumradius sqrt(1 + t^2), not normalised). Closed, genus 0: V = 12, E = 30, F = 20.
domain::TriMesh icosahedron();

//! Icosahedron subdivided `subdiv` times, every vertex on the sphere of `radius` (each level's
//! midpoints pushed to the sphere). Closed, genus 0: V = 10 * 4^s + 2, E = 30 * 4^s, F = 20 * 4^s.
domain::TriMesh icosphere(int subdiv, double radius = 1.0);

//! Octahedron on the six unit points ±x, ±y, ±z: V = 6, E = 12, F = 8.
domain::TriMesh octahedron();

//! Tetrahedron on (1,1,1), (1,-1,-1), (-1,1,-1), (-1,-1,1): V = 4, E = 6, F = 4.
domain::TriMesh tetrahedron();

//! UV sphere of `radius` around `centre`: poles 0 and V - 1, m - 1 rings of n vertices.
//! Closed, genus 0: V = n (m - 1) + 2, F = 2 n (m - 1).
domain::TriMesh uv_sphere(int n, int m, const domain::Vec3& centre = domain::Vec3::Zero(),
                          double radius = 1.0);

//! Torus with n segments around the axis (angle u, index i) and m around the tube (angle v,
//! index j); vertex (i, j) is i m + j. Closed, genus 1: V = n m, E = 3 n m, F = 2 n m.
domain::TriMesh torus(int n, int m, double major_radius = 2.0, double minor_radius = 0.5);

//! Open tube of radius 1 and height 2 around z: m + 1 rings of n vertices, vertex (i, j) is
//! j n + i. Genus 0, two boundary loops: V = n (m + 1), F = 2 n m.
domain::TriMesh cylinder(int n, int m);

//! The rectangle of a grid, [x0, x1] x [y0, y1].
struct Rect {
  double x0 = 0.0, x1 = 1.0, y0 = 0.0, y1 = 1.0;
};

//! Planar grid of nx by ny cells on `rect` at height z, each cell (i, j) split along its
//! diagonal into (v(i,j), v(i+1,j), v(i+1,j+1)) and (v(i,j), v(i+1,j+1), v(i,j+1)), vertex
//! (i, j) = j (nx + 1) + i at (x0 + (x1 - x0) i / nx, y0 + (y1 - y0) j / ny): counter-clockwise
//! seen from +z. The cells in `holes` are left out (interior, pairwise non-adjacent: no pinch).
//! Without holes one boundary loop: V = (nx+1)(ny+1), E = nx(ny+1) + ny(nx+1) + nx ny, F = 2 nx ny.
domain::TriMesh grid(int nx, int ny, const Rect& rect = {}, double z = 0.0,
                     const std::set<std::pair<int, int>>& holes = {});

//! The same mesh with z = 0.1 sin(3x) cos(2y) added to every vertex (a grid that is not planar).
domain::TriMesh bumped(domain::TriMesh mesh);

//! Axis-aligned box [0, sx] x [0, sy] x [0, sz] with every side an n x n grid: sharp edges and
//! corners. Closed, genus 0: V = 6 n^2 + 2, E = 18 n^2, F = 12 n^2. Outward orientation.
domain::TriMesh box(int n, double sx = 1.0, double sy = 1.0, double sz = 1.0);

//! Surface of a union of unit voxels (outward-oriented, welded); the voxels must not touch
//! along an edge or vertex only (keeps it manifold).
domain::TriMesh voxels(const std::vector<std::array<int, 3>>& cells);

//! A 3 x (2g+1) x 1 slab of voxels with g square holes: closed genus g.
domain::TriMesh holed_slab(int genus);

//! The vertex positions as a #V by 3 matrix.
Eigen::MatrixX3d positions(const domain::TriMesh& mesh);

}  // namespace semireg::test

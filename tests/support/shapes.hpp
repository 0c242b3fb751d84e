#pragma once
// Procedural triangle meshes with known exact counts, for tests.
#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::test {

//! Icosahedron subdivided `subdiv` times (midpoints pushed to the sphere of `radius`).
//! Closed, genus 0: V = 10 * 4^s + 2, E = 30 * 4^s, F = 20 * 4^s.
domain::TriMesh icosphere(int subdiv, double radius = 1.0);

//! Torus with n segments around the axis and m around the tube (n, m >= 3).
//! Closed, genus 1: V = n m, E = 3 n m, F = 2 n m.
domain::TriMesh torus(int n, int m, double major_radius = 2.0, double minor_radius = 0.5);

//! Planar grid patch of nx by ny squares on [0, nx] x [0, ny], z = 0, each split in two; normal +z.
//! One boundary loop, genus 0: V = (nx+1)(ny+1), E = nx(ny+1) + ny(nx+1) + nx ny, F = 2 nx ny.
domain::TriMesh grid_patch(int nx, int ny);

//! Axis-aligned box [0, sx] x [0, sy] x [0, sz] with every side an n x n grid: sharp edges and
//! corners. Closed, genus 0: V = 6 n^2 + 2, E = 18 n^2, F = 12 n^2. Outward orientation.
domain::TriMesh box(int n, double sx = 1.0, double sy = 1.0, double sz = 1.0);

}  // namespace semireg::test

// tthex -- structured hex meshes for tests and the thesis's cases (its
// chapter 6): a box grid (the plate) and an O-grid cylinder.
#pragma once

#include "core/hex_mesh.h"
#include "core/tet_mesh.h"

namespace tthex {

//! nx x ny x nz hexes filling [0,lx] x [0,ly] x [0,lz]; nodes x fastest.
//! The thesis's plate is box_mesh(6, 10, 1, 6, 10, 1): 60 hexes, 154 nodes.
HexMesh box_mesh(int nx, int ny, int nz, double lx, double ly, double lz);

//! A cylinder of radius r and height h around the z axis: a square core of
//! n x n hexes and 4 blocks of n x nr hexes around it (an O-grid), nz
//! layers, radial spacing growing by `grading` per ring towards the wall.
//! cylinder_mesh(1, 4, 8, 6, 19, 1.15) has (64 + 4*8*6) * 19 = 4864 hexes.
HexMesh cylinder_mesh(double r, double h, int n, int nr, int nz,
                      double grading = 1.0);

//! An n^3 grid of unit cubes split into 6 positively oriented Kuhn tets each
//! (conforming across cubes; 24 n^3 hexes once diced). Node coordinates
//! strictly inside (0, n) are jittered uniformly by up to `jitter` with the
//! given seed, so the boundary stays the cube's. With `two_materials`, tets
//! of cubes with i < n/2 get material 1, the others 2; else all get 0.
TetMesh kuhn_tets(int n, double jitter = 0, unsigned seed = 1,
                  bool two_materials = false);

}  // namespace tthex

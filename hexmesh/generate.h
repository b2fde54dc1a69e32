// tthex -- structured hex meshes for tests and the thesis's cases (its
// chapter 6): a box grid (the plate) and an O-grid cylinder.
#pragma once

#include "core/hex_mesh.h"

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

}  // namespace tthex

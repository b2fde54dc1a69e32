// tthex -- the reference hexahedron: 26 node slots, faces and edges.
//
// Local numbering is the thesis's (TIAMAT) order of its Table 4.1, zero-based.
//
//        7 -------- 6        z
//       /|         /|        |  y
//      / |        / |        | /
//     4 -------- 5  |        |/
//     |  3 ------|- 2        +---- x
//     | /        | /
//     |/         |/
//     0 -------- 1
//
//  corners 0-7: VTK_HEXAHEDRON order; unit cube 0=(0,0,0) 1=(1,0,0)
//               2=(1,1,0) 3=(0,1,0), 4-7 = 0-3 at z=1.
//  midedge 8-19: (0,1) (1,2) (2,3) (3,0) (4,5) (5,6) (6,7) (7,4)
//                (0,4) (1,5) (2,6) (3,7)
//  midface 20-25: x- (0,3,7,4), x+ (1,2,6,5), y- (0,1,5,4), y+ (2,3,7,6),
//                 z- (0,1,2,3), z+ (4,5,6,7)
#pragma once

#include <array>

namespace tthex::ref {

inline constexpr int kCorners = 8;
inline constexpr int kEdges = 12;
inline constexpr int kFaces = 6;
inline constexpr int kSlots = 26;
inline constexpr int kFirstMidEdge = 8;
inline constexpr int kFirstMidFace = 20;

//! Parametric corner coordinates on [-1,1]^3 (r,s,t).
inline constexpr std::array<std::array<int, 3>, 8> kCornerRst = {{{-1, -1, -1},
                                                                  {1, -1, -1},
                                                                  {1, 1, -1},
                                                                  {-1, 1, -1},
                                                                  {-1, -1, 1},
                                                                  {1, -1, 1},
                                                                  {1, 1, 1},
                                                                  {-1, 1, 1}}};

//! Edge e joins corners kEdge[e][0], kEdge[e][1]; its midedge slot is 8+e.
inline constexpr std::array<std::array<int, 2>, 12> kEdge = {{{0, 1},
                                                              {1, 2},
                                                              {2, 3},
                                                              {3, 0},
                                                              {4, 5},
                                                              {5, 6},
                                                              {6, 7},
                                                              {7, 4},
                                                              {0, 4},
                                                              {1, 5},
                                                              {2, 6},
                                                              {3, 7}}};

//! Face f in the midface slots' order above (x-, x+, y-, y+, z-, z+); its
//! midface slot is 20+f. Corners are listed so that the right-hand normal
//! points OUT of the element (the x- and z- faces of the list above reversed).
inline constexpr std::array<std::array<int, 4>, 6> kFace = {{{0, 4, 7, 3},
                                                             {1, 2, 6, 5},
                                                             {0, 1, 5, 4},
                                                             {2, 3, 7, 6},
                                                             {0, 3, 2, 1},
                                                             {4, 5, 6, 7}}};

//! Edges of face f, kFaceEdge[f][i] joins kFace[f][i] and kFace[f][(i+1)%4].
inline constexpr std::array<std::array<int, 4>, 6> kFaceEdge = {{{8, 7, 11, 3},
                                                                 {1, 10, 5, 9},
                                                                 {0, 9, 4, 8},
                                                                 {2, 11, 6, 10},
                                                                 {3, 2, 1, 0},
                                                                 {4, 5, 6, 7}}};

//! Face opposite to face f.
inline constexpr std::array<int, 6> kOppositeFace = {1, 0, 3, 2, 5, 4};

//! Parametric coordinates of every slot (corners, midedges, midfaces).
constexpr std::array<int, 3> slot_rst(int s) {
  if (s < 8) return kCornerRst[s];
  if (s < 20) {
    const auto& a = kCornerRst[kEdge[s - 8][0]];
    const auto& b = kCornerRst[kEdge[s - 8][1]];
    return {(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2};
  }
  const int f = s - 20;
  std::array<int, 3> r{0, 0, 0};
  r[f / 2] = (f % 2 == 0) ? -1 : 1;
  return r;
}

//! Local edge joining corners a and b, or -1.
constexpr int edge_of(int a, int b) {
  for (int e = 0; e < 12; ++e)
    if ((kEdge[e][0] == a && kEdge[e][1] == b) ||
        (kEdge[e][0] == b && kEdge[e][1] == a))
      return e;
  return -1;
}

}  // namespace tthex::ref

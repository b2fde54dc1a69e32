#include "core/hex_mesh.h"
#include "core/error.h"
#include "core/reference_hex.h"
#include "fixtures.h"
#include "hexmesh/generate.h"

#include <gtest/gtest.h>

using namespace tthex;

TEST(ReferenceHex, FaceEdgesJoinFaceCorners) {
  for (int f = 0; f < 6; ++f)
    for (int i = 0; i < 4; ++i) {
      const int a = ref::kFace[f][i], b = ref::kFace[f][(i + 1) % 4];
      EXPECT_EQ(ref::kFaceEdge[f][i], ref::edge_of(a, b)) << f << " " << i;
    }
}

TEST(ReferenceHex, FacesPointOutward) {
  HexPoints x;
  for (int a = 0; a < 8; ++a)
    x[a] = Point(ref::kCornerRst[a][0], ref::kCornerRst[a][1],
                 ref::kCornerRst[a][2]);
  for (int f = 0; f < 6; ++f) {
    const auto& q = ref::kFace[f];
    const Point n = (x[q[1]] - x[q[0]]).cross(x[q[3]] - x[q[0]]);
    const auto c = ref::slot_rst(20 + f);
    EXPECT_GT(n.dot(Point(c[0], c[1], c[2])), 0) << "face " << f;
  }
}

TEST(ReferenceHex, SlotCoordinates) {
  EXPECT_EQ(ref::slot_rst(8), (std::array<int, 3>{0, -1, -1}));
  EXPECT_EQ(ref::slot_rst(19), (std::array<int, 3>{-1, 1, 0}));
  EXPECT_EQ(ref::slot_rst(20), (std::array<int, 3>{-1, 0, 0}));
  EXPECT_EQ(ref::slot_rst(25), (std::array<int, 3>{0, 0, 1}));
}

TEST(HexMesh, GridAdjacency) {
  HexMesh m = box_mesh(3, 2, 2, 3, 2, 2);
  const auto r = check_topology(m);
  EXPECT_TRUE(r.ok()) << (r.problems.empty() ? "" : r.problems[0]);
  EXPECT_EQ(r.cells, 12u);
  // interior faces of a 3x2x2 grid: x: 2*2*2, y: 3*1*2, z: 3*2*1
  EXPECT_EQ(r.interior_faces, 8u + 6u + 6u);
  EXPECT_EQ(r.boundary_faces, 2u * (2 * 2 + 3 * 2 + 3 * 2));
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
    for (int lf = 0; lf < 6; ++lf) {
      const HalfFaceId h = half_face(CellId(c), lf);
      const HalfFaceId o = m.opposite(h);
      if (o.is_valid()) {
        EXPECT_EQ(m.opposite(o), h);
        EXPECT_EQ(local_face(o), ref::kOppositeFace[lf]);
        EXPECT_TRUE(m.orientation(h) & 4);
      }
    }
  EXPECT_EQ(m.cells_of(NodeId(0)).size(), 1u);
}

TEST(HexMesh, InvertedHexIsReported) {
  HexMesh m = box_mesh(1, 1, 1, 1, 1, 1);
  auto c = m.corners(CellId(0));
  std::swap(c[0], c[4]);
  std::swap(c[1], c[5]);
  std::swap(c[2], c[6]);
  std::swap(c[3], c[7]);
  m.set_corners(CellId(0), c);
  m.build_adjacency();
  const auto r = check_topology(m);
  EXPECT_EQ(r.inverted, 1u);
  EXPECT_FALSE(r.ok());
}

TEST(HexMesh, FaceSharedByThreeHexesThrows) {
  HexMesh m = box_mesh(2, 1, 1, 2, 1, 1);
  m.add_hex(m.corners(CellId(0)));  // a duplicate: face shared 3 times
  EXPECT_THROW(m.build_adjacency(), TopologyError);
}

TEST(HexMesh, UnusedNodeIsReported) {
  HexMesh m = box_mesh(1, 1, 1, 1, 1, 1);
  m.add_node(Point(5, 5, 5));
  m.build_adjacency();
  EXPECT_EQ(check_topology(m).unused_nodes, 1u);
}

TEST(HexMesh, GradedFaceIsMatched) {
  // A coarse 2x2x2 block at x in [0,2] meets four unit hexes on its x+ face.
  HexMesh m;
  auto node = [&](double x, double y, double z) {
    return m.add_node(Point(x, y, z));
  };
  std::array<NodeId, 8> c = {node(0, 0, 0), node(2, 0, 0), node(2, 2, 0),
                             node(0, 2, 0), node(0, 0, 2), node(2, 0, 2),
                             node(2, 2, 2), node(0, 2, 2)};
  const CellId coarse = m.add_hex(c);
  // lattice on x=2 and x=3
  NodeId g[2][3][3];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) {
        if (i == 0 && (j % 2 == 0) && (k % 2 == 0)) {
          g[i][j][k] = c[(j ? (k ? 6 : 2) : (k ? 5 : 1))];
        } else {
          g[i][j][k] = node(2 + i, j, k);
        }
      }
  for (int j = 0; j < 2; ++j)
    for (int k = 0; k < 2; ++k)
      m.add_hex({g[0][j][k], g[1][j][k], g[1][j + 1][k], g[0][j + 1][k],
                 g[0][j][k + 1], g[1][j][k + 1], g[1][j + 1][k + 1],
                 g[0][j + 1][k + 1]});
  // x+ face of the coarse hex: corners 1,2,6,5; edges 9 (1,2), 13 (2,6)...
  m.set_slot(coarse, 8 + 1, g[0][1][0]);   // edge (1,2): y=1,z=0
  m.set_slot(coarse, 8 + 5, g[0][1][2]);   // edge (5,6)
  m.set_slot(coarse, 8 + 9, g[0][0][1]);   // edge (1,5)
  m.set_slot(coarse, 8 + 10, g[0][2][1]);  // edge (2,6)
  m.set_slot(coarse, 21, g[0][1][1]);      // midface x+
  EXPECT_TRUE(m.is_transition(coarse));
  EXPECT_EQ(m.num_slots_used(coarse), 13);
  m.build_adjacency();
  const auto r = check_topology(m);
  EXPECT_TRUE(r.ok()) << (r.problems.empty() ? "" : r.problems[0]);
  EXPECT_EQ(r.graded_faces, 1u);
  const HalfFaceId master = half_face(coarse, 1);
  ASSERT_TRUE(m.is_master(master));
  EXPECT_EQ(m.nc_face(master)->count, 4);
  for (int i = 0; i < 4; ++i)
    EXPECT_TRUE(m.is_slave(m.nc_face(master)->slaves[i]));
  EXPECT_FALSE(m.is_boundary(master));
}

TEST(HexMesh, SlotsClearBackToPlainHex) {
  HexMesh m = box_mesh(1, 1, 1, 1, 1, 1);
  const NodeId v = m.add_node(Point(0.5, 0, 0));
  m.set_slot(CellId(0), 8, v);
  EXPECT_TRUE(m.is_transition(CellId(0)));
  EXPECT_EQ(m.slot(CellId(0), 8), v);
  m.set_slot(CellId(0), 8, NodeId());
  EXPECT_FALSE(m.is_transition(CellId(0)));
}

TEST(HexMesh, LocalIncidenceUpdates) {
  HexMesh m = box_mesh(2, 1, 1, 2, 1, 1);
  const NodeId shared = m.corners(CellId(0))[1];
  EXPECT_EQ(m.cells_of(shared).size(), 2u);
  m.remove_incident(shared, CellId(1));
  EXPECT_EQ(m.cells_of(shared).size(), 1u);
  m.add_incident(shared, CellId(1));
  m.add_incident(shared, CellId(7));  // beyond the CSR slack: overflow
  EXPECT_EQ(m.cells_of(shared).size(), 3u);
  m.replace_incident(shared, CellId(7), CellId(0));  // already there: removed
  EXPECT_EQ(m.cells_of(shared).size(), 2u);
}

TEST(HexGeometry, PolynomialJacobianEqualsShapeFunctionJacobian) {
  HexPoints x;
  for (int a = 0; a < 8; ++a)
    x[a] = Point(ref::kCornerRst[a][0], ref::kCornerRst[a][1],
                 ref::kCornerRst[a][2]) +
           Point(0.1 * a, -0.05 * a * a, 0.3 * (a % 3));
  const HexJacobian jac(x);
  for (double r : {-1.0, -0.3, 0.0, 0.7})
    for (double s : {-1.0, 0.2, 1.0})
      for (double t : {-0.5, 0.0, 1.0})
        EXPECT_LT((jac.at(r, s, t) - trilinear_jacobian(x, r, s, t)).norm(),
                  1e-14);
}

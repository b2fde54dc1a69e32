// Tet validation and repair on procedural meshes with one defect each.
#include "tetmesh/validate.h"
#include "core/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace tthex {
namespace {

// Two positive tets sharing face (1,2,3): a double pyramid.
TetMesh two_tets() {
  TetMesh m;
  m.add_node({0, 0, 0});
  m.add_node({1, 0, 0});
  m.add_node({0, 1, 0});
  m.add_node({0, 0, 1});
  m.add_node({1, 1, 1});
  m.add_tet({NodeId(0), NodeId(1), NodeId(2), NodeId(3)}, 1);
  m.add_tet({NodeId(1), NodeId(4), NodeId(2), NodeId(3)}, 2);
  return m;
}

TEST(Validate, CleanMeshIsOk) {
  const TetProblems p = check_tet_mesh(two_tets());
  EXPECT_TRUE(p.ok()) << p.describe();
  EXPECT_EQ(p.interior_faces, 1u);
  EXPECT_EQ(p.boundary_faces, 6u);
  EXPECT_EQ(p.components, 1u);
  EXPECT_EQ(p.describe(), "ok");
}

// has_flat_tets() agrees with the check's zero_volume and slivers: a clean
// mesh has none; a flattened apex, a repeated corner and a thin tet under
// the threshold are each found; the threshold is the check's.
TEST(Validate, FlatTetPrescanAgreesWithTheCheck) {
  EXPECT_FALSE(has_flat_tets(two_tets(), 1e-10));
  TetMesh flat = two_tets();
  flat.set_point(NodeId(4), {0.5, 0.5, 0});  // on the line of 1 and 2
  EXPECT_TRUE(has_flat_tets(flat, 1e-10));
  TetMesh rep = two_tets();
  rep.set_tet(TetId(1), {NodeId(1), NodeId(1), NodeId(2), NodeId(3)});
  EXPECT_TRUE(has_flat_tets(rep, 1e-10));
  TetMesh thin = two_tets();
  // just off the plane x + y + z = 1 of nodes 1, 2, 3: normalized volume
  // about 1.8e-3, a sliver at 1e-2, none at 1e-12
  thin.set_point(NodeId(4), {0.334, 0.334, 0.334});
  for (double th : {1e-2, 1e-12}) {
    TetCheckOptions o;
    o.sliver_threshold = th;
    const TetProblems p = check_tet_mesh(thin, o);
    EXPECT_EQ(has_flat_tets(thin, th),
              !p.slivers.empty() || !p.zero_volume.empty())
        << th << ": " << p.describe();
    EXPECT_EQ(has_flat_tets(thin, th), th > 1e-3);
  }
}

TEST(Validate, InvertedFlipped) {
  TetMesh m = two_tets();
  m.set_tet(TetId(1), {NodeId(4), NodeId(1), NodeId(2), NodeId(3)});
  const TetProblems p = check_tet_mesh(m);
  ASSERT_EQ(p.inverted.size(), 1u);
  EXPECT_EQ(p.inverted[0], TetId(1));
  EXPECT_FALSE(p.unrepairable());
  const double v = std::fabs(m.volume(TetId(1)));
  const TetRepairReport r = repair_tet_mesh(m);
  EXPECT_EQ(r.flipped, 1u);
  EXPECT_NEAR(m.volume(TetId(1)), v, 1e-15);
  EXPECT_TRUE(check_tet_mesh(m).ok());
  EXPECT_EQ(m.material(TetId(1)), 2);
}

TEST(Validate, DuplicateAndUnusedNodes) {
  TetMesh m = two_tets();
  m.add_node({1 + 1e-13, 0, 0});  // 5: duplicate of 1
  m.add_node({7, 7, 7});          // 6: unused
  m.set_tet(TetId(1), {NodeId(5), NodeId(4), NodeId(2), NodeId(3)});
  const TetProblems p = check_tet_mesh(m);
  ASSERT_EQ(p.duplicate_nodes.size(), 1u);
  EXPECT_EQ(p.duplicate_nodes[0].first, NodeId(5));
  EXPECT_EQ(p.duplicate_nodes[0].second, NodeId(1));
  EXPECT_EQ(p.unused_nodes.size(), 1u);  // node 6
  const TetRepairReport r = repair_tet_mesh(m);
  EXPECT_EQ(r.merged_nodes, 1u);
  EXPECT_EQ(m.num_nodes(), 5u);
  EXPECT_TRUE(check_tet_mesh(m).ok());
}

TEST(Validate, FlatTetOnBoundaryRemoved) {
  TetMesh m = two_tets();
  // a flat tet lying on face (0,1,3) (y = 0) of tet 0, with a new node in
  // that plane: its upper faces are boundary, so removing it opens no hole
  m.add_node({0.5, 0, 0.5 - 0.3});  // 5, inside triangle (0,1,3) in y = 0?
  const NodeId a(0), b(1), c(3), d(5);
  // outward side: build it with the opposite orientation of tet 0's face
  m.add_tet({a, b, c, d}, 1);
  const TetProblems p = check_tet_mesh(m);
  ASSERT_EQ(p.zero_volume.size(), 1u) << p.describe();
  const TetRepairReport r = repair_tet_mesh(m);
  EXPECT_EQ(r.removed_tets, 1u);
  EXPECT_EQ(m.num_tets(), 2u);
  EXPECT_TRUE(check_tet_mesh(m).ok());
}

TEST(Validate, RepeatedCornerCollapsed) {
  TetMesh m = two_tets();
  m.add_tet({NodeId(1), NodeId(1), NodeId(2), NodeId(3)}, 1);
  const TetProblems p = check_tet_mesh(m);
  EXPECT_EQ(p.zero_volume.size(), 1u);
  repair_tet_mesh(m);
  EXPECT_EQ(m.num_tets(), 2u);
}

TEST(Validate, InteriorFlatTetRefused) {
  // a flat tet whose both sides are interior (glued between two tets)
  TetMesh m;
  m.add_node({0, 0, 0});
  m.add_node({1, 0, 0});
  m.add_node({0, 1, 0});
  m.add_node({1, 1, 0});
  m.add_node({0.5, 0.5, 1});
  m.add_node({0.5, 0.5, -1});
  m.add_tet({NodeId(0), NodeId(1), NodeId(2), NodeId(3)}, 1);  // flat square
  // above: diagonal 1-2; below: diagonal 0-3 (the flat tet has both)
  auto add = [&](int a, int b, int c, int d) {
    TetCorners q{NodeId(a), NodeId(b), NodeId(c), NodeId(d)};
    if (tet_volume(m.point(q[0]), m.point(q[1]), m.point(q[2]), m.point(q[3])) <
        0)
      std::swap(q[1], q[2]);
    m.add_tet(q, 1);
  };
  add(0, 1, 2, 4);
  add(1, 3, 2, 4);
  add(0, 1, 3, 5);
  add(0, 3, 2, 5);
  const TetProblems p = check_tet_mesh(m);
  EXPECT_EQ(p.zero_volume.size(), 1u) << p.describe();
  const TetMesh before = m;
  try {
    repair_tet_mesh(m);
    ADD_FAILURE() << "repaired a flat interior tet";
  } catch (const TopologyError& e) {
    EXPECT_NE(std::string(e.what()).find("zero-volume"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(m.num_tets(), before.num_tets());  // unchanged
}

TEST(Validate, OversharedFaceNonManifoldDisconnectedRefused) {
  TetMesh m = two_tets();
  m.add_node({0.2, 0.2, 0.9});
  m.add_tet({NodeId(1), NodeId(2), NodeId(3), NodeId(5)}, 1);
  TetProblems p = check_tet_mesh(m);
  EXPECT_EQ(p.overshared_faces.size(), 1u) << p.describe();
  EXPECT_TRUE(p.unrepairable());
  EXPECT_THROW(repair_tet_mesh(m), TopologyError);

  // two tets sharing only a node
  TetMesh v;
  for (const Point& q :
       {Point(0, 0, 0), Point(1, 0, 0), Point(0, 1, 0), Point(0, 0, 1),
        Point(-1, 0, 0), Point(0, -1, 0), Point(0, 0, -1)})
    v.add_node(q);
  v.add_tet({NodeId(0), NodeId(1), NodeId(2), NodeId(3)});
  v.add_tet({NodeId(0), NodeId(5), NodeId(4), NodeId(6)});
  p = check_tet_mesh(v);
  ASSERT_EQ(p.nonmanifold_nodes.size(), 1u) << p.describe();
  EXPECT_EQ(p.nonmanifold_nodes[0], NodeId(0));
  EXPECT_EQ(p.components, 2u);
  EXPECT_THROW(repair_tet_mesh(v), TopologyError);

  // two tets sharing only an edge (0,1)
  TetMesh e;
  for (const Point& q : {Point(0, 0, 0), Point(1, 0, 0), Point(0, 1, 0),
                         Point(0, 0, 1), Point(0, -1, 0), Point(0, 0, -1)})
    e.add_node(q);
  e.add_tet({NodeId(0), NodeId(1), NodeId(2), NodeId(3)});
  e.add_tet({NodeId(0), NodeId(1), NodeId(4), NodeId(5)});
  p = check_tet_mesh(e);
  EXPECT_EQ(p.nonmanifold_edges.size(), 1u) << p.describe();
}

TEST(Validate, SliverAndNonFinite) {
  TetMesh m = two_tets();
  m.set_point(NodeId(4), Point(0.5, 0.5, 1e-9) + Point(0, 0, 0));
  // tet 1 = (1,4,2,3) now almost flat? node 4 near the face plane x+y=1? no:
  TetMesh s;
  s.add_node({0, 0, 0});
  s.add_node({1, 0, 0});
  s.add_node({0, 1, 0});
  s.add_node({0.3, 0.3, 1e-7});
  s.add_tet({NodeId(0), NodeId(1), NodeId(2), NodeId(3)});
  TetProblems p = check_tet_mesh(s);
  EXPECT_EQ(p.slivers.size(), 1u) << p.describe();
  EXPECT_LT(p.min_normalized_volume, 1e-4);

  TetMesh n = two_tets();
  n.set_point(NodeId(4), Point(std::numeric_limits<double>::quiet_NaN(), 0, 0));
  p = check_tet_mesh(n);
  EXPECT_EQ(p.non_finite.size(), 1u);
  EXPECT_THROW(repair_tet_mesh(n), TopologyError);
  TetMesh b = two_tets();
  b.set_tet(TetId(0), {NodeId(0), NodeId(1), NodeId(2), NodeId(99)});
  p = check_tet_mesh(b);
  EXPECT_EQ(p.bad_corner.size(), 1u);
  EXPECT_THROW(require_valid_tet_mesh(b, "b"), TopologyError);
}

}  // namespace
}  // namespace tthex

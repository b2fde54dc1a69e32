// The adjacency policy (docs/architecture.md, "Adjacency"): a function that
// takes the mesh mutable builds the adjacency when it is missing; one that
// takes it const refuses the mesh with InvalidInput and one message.
#include "core/error.h"
#include "hexmesh/coarsen/coarsen.h"
#include "hexmesh/coarsen/driver.h"
#include "hexmesh/dice.h"
#include "hexmesh/fem/solver_io.h"
#include "hexmesh/fem/verify.h"
#include "hexmesh/generate.h"
#include "hexmesh/smooth/smooth.h"
#include "surface/boundary_surface.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <functional>
#include <string>

using namespace tthex;

namespace {

// A diced, jittered cube of 2^3 Kuhn cubes: 192 hexes, no adjacency.
HexMesh bare_mesh() {
  return dice(kuhn_tets(2, 0.1, 3), {.build_adjacency = false});
}

void expect_refused(const std::function<void()>& f, const std::string& who) {
  try {
    f();
    ADD_FAILURE() << who << " accepted a mesh without adjacency";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()), who +
                                         ": the mesh has no adjacency (call "
                                         "HexMesh::build_adjacency() first)");
  }
}

bool same_points(const HexMesh& a, const HexMesh& b) {
  if (a.num_node_slots() != b.num_node_slots()) return false;
  for (std::size_t v = 0; v < a.num_node_slots(); ++v)
    if (std::memcmp(a.point(NodeId(v)).data(), b.point(NodeId(v)).data(),
                    3 * sizeof(double)))
      return false;
  return true;
}

}  // namespace

TEST(Adjacency, ConstFunctionsRefuseAMeshWithoutIt) {
  const HexMesh m = bare_mesh();
  ASSERT_FALSE(m.has_adjacency());
  const std::string out =
      (std::filesystem::path(::testing::TempDir()) / "adjacency_refused.inp")
          .string();
  std::filesystem::remove(out);
  expect_refused([&] { (void)check_topology(m); }, "check_topology");
  expect_refused([&] { BoundarySurface s(m); }, "BoundarySurface");
  expect_refused([&] { (void)check_solver_mesh(m); }, "check_solver_mesh");
  expect_refused([&] { require_solver_mesh(m, "export"); },
                 "require_solver_mesh");
  expect_refused([&] { (void)boundary_nodes(m); }, "boundary_nodes");
  expect_refused(
      [&] { (void)make_solver_mesh(m, TransitionExport::Constraints); },
      "make_solver_mesh");
  expect_refused([&] { write_solver_mesh(m, out); }, "write_solver_mesh");
  EXPECT_FALSE(std::filesystem::exists(out));
  expect_refused([&] { (void)verify_patch(m); }, "verify_patch");
  EXPECT_FALSE(m.has_adjacency());  // none of them built it behind our back
  // with the adjacency built, every one of them works
  HexMesh w = m;
  w.build_adjacency();
  EXPECT_TRUE(check_topology(w).ok());
  EXPECT_GT(BoundarySurface(w).num_faces(), 0u);
  EXPECT_TRUE(check_solver_mesh(w).ok());
  EXPECT_FALSE(boundary_nodes(w).empty());
  EXPECT_EQ(make_solver_mesh(w, TransitionExport::Constraints).hexes.size(),
            w.num_cells());
  EXPECT_LE(verify_patch(w).worst(), 1e-9);
}

TEST(Adjacency, MutableFunctionsBuildItAsTheCallerWould) {
  HexMesh built = bare_mesh();
  built.build_adjacency();
  const SmoothReport want = smooth(built, {.iterations = 2});
  HexMesh m = bare_mesh();
  const SmoothReport got = smooth(m, {.iterations = 2});
  EXPECT_TRUE(m.has_adjacency());
  EXPECT_TRUE(same_points(m, built));
  EXPECT_EQ(got.accepted, want.accepted);

  HexMesh c = bare_mesh();
  Coarsener co(c);
  EXPECT_TRUE(c.has_adjacency());

  HexMesh e = bare_mesh();
  HexMesh f = bare_mesh();
  f.build_adjacency();
  std::vector<NodeId> nodes;
  for (std::size_t v = 0; v < e.num_node_slots(); ++v) nodes.emplace_back(v);
  const CoarsenRun re = coarsen_nodes(e, nodes);
  const CoarsenRun rf = coarsen_nodes(f, nodes);
  EXPECT_TRUE(e.has_adjacency());
  EXPECT_TRUE(check_topology(e).ok());
  EXPECT_EQ(re.merged, rf.merged);
  EXPECT_EQ(e.num_cells(), f.num_cells());
  EXPECT_TRUE(same_points(e, f));
}

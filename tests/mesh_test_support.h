// What the mesh tests share: a fresh folder per test, the checks of a graded
// mesh read back from a file, and the coarsening tests' exact comparison
// and volume.
#pragma once

#include "core/hex_mesh.h"
#include "hexmesh/element/transition.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

namespace tthex::test {

//! A folder of its own for each test (removed after it): path(name) in it,
//! put(name, text) writes a file there.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* t = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("tthex_" + std::string(t->test_suite_name()) + "_" +
            std::to_string(::getpid()) + "_" + t->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  [[nodiscard]] std::string path(const std::string& name) const {
    return (dir_ / name).string();
  }
  std::string put(const std::string& name, const std::string& text) const {
    const std::string p = path(name);
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  std::filesystem::path dir_;
};

//! The live transition elements of m.
inline std::size_t transitions(const HexMesh& m) {
  std::size_t n = 0;
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
    n += m.is_alive(CellId(c)) && m.is_transition(CellId(c));
  return n;
}

//! b is a re-read a: the same live nodes (ids; positions within tol, 0 =
//! exactly), cells in order with the same materials and all 26 slots.
inline void expect_same_mesh(const HexMesh& a, const HexMesh& b,
                             double tol = 0) {
  ASSERT_EQ(a.num_nodes(), b.num_nodes());
  ASSERT_EQ(a.num_cells(), b.num_cells());
  for (std::size_t v = 0; v < a.num_node_slots(); ++v) {
    if (!a.is_alive(NodeId(v))) continue;
    ASSERT_LT(v, b.num_node_slots());
    ASSERT_TRUE(b.is_alive(NodeId(v))) << v;
    if (tol == 0)
      EXPECT_EQ(a.point(NodeId(v)), b.point(NodeId(v))) << v;
    else
      EXPECT_LT((a.point(NodeId(v)) - b.point(NodeId(v))).norm(), tol) << v;
  }
  std::size_t j = 0;
  for (std::size_t i = 0; i < a.num_cell_slots(); ++i) {
    if (!a.is_alive(CellId(i))) continue;
    const CellId c(i), d(j++);
    EXPECT_EQ(a.material(c), b.material(d)) << i;
    for (int s = 0; s < 26; ++s)
      EXPECT_EQ(a.slot(c, s), b.slot(d, s)) << i << " slot " << s;
  }
}

//! Every field of two meshes alike (positions, cells, slots, links,
//! incidence): a refusal must leave the mesh exactly as it was.
inline bool same_mesh(const HexMesh& x, const HexMesh& y) {
  if (x.points() != y.points() || x.num_cells() != y.num_cells() ||
      x.num_nodes() != y.num_nodes())
    return false;
  for (std::size_t c = 0; c < x.num_cell_slots(); ++c) {
    const CellId id(c);
    if (x.is_alive(id) != y.is_alive(id)) return false;
    for (int s = 0; s < 26; ++s)
      if (x.slot(id, s) != y.slot(id, s)) return false;
    for (int lf = 0; lf < 6; ++lf)
      if (x.opposite(half_face(id, lf)) != y.opposite(half_face(id, lf)) ||
          x.is_master(half_face(id, lf)) != y.is_master(half_face(id, lf)))
        return false;
  }
  for (std::size_t v = 0; v < x.num_node_slots(); ++v) {
    if (x.is_alive(NodeId(v)) != y.is_alive(NodeId(v))) return false;
    auto a = x.cells_of(NodeId(v));
    auto b = y.cells_of(NodeId(v));
    if (!std::equal(a.begin(), a.end(), b.begin(), b.end())) return false;
  }
  return true;
}

//! The volume of m: its cells' octants (a transition element's pieces).
inline double mesh_volume(const HexMesh& m) {
  double v = 0;
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
    if (m.is_alive(CellId(c)))
      for (const auto& o : transition_octants(m, CellId(c)))
        v += trilinear_volume(o);
  return v;
}

}  // namespace tthex::test

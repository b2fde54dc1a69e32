// tthex -- the tetrahedral mesh: nodes, tets (4 corners), a material each.
#pragma once

#include "core/types.h"

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace tthex {

using TetCorners = std::array<NodeId, 4>;

//! A tet's 6 edges as pairs of local corners (i < j).
inline constexpr int kTetEdge[6][2] = {{0, 1}, {0, 2}, {0, 3},
                                       {1, 2}, {1, 3}, {2, 3}};

//! Local edge le of tet c as (smaller node, larger node), the key that
//! number_unique() (core/unique_keys.h) takes.
inline std::pair<std::uint32_t, std::uint64_t> tet_edge_key(const TetCorners& c,
                                                            int le) {
  std::uint32_t a = c[kTetEdge[le][0]].idx(), b = c[kTetEdge[le][1]].idx();
  if (a > b) std::swap(a, b);
  return {a, b};
}

//! A tet mesh. A tet (a,b,c,d) is positively oriented when
//! det[b-a, c-a, d-a] > 0 (the convention of VTK, gmsh, Abaqus and TetGen).
class TetMesh {
 public:
  NodeId add_node(const Point& p) {
    points_.push_back(p);
    return NodeId(points_.size() - 1);
  }
  TetId add_tet(const TetCorners& t, int material = 0) {
    tets_.push_back(t);
    material_.push_back(material);
    return TetId(tets_.size() - 1);
  }
  void reserve(std::size_t nodes, std::size_t tets) {
    points_.reserve(nodes);
    tets_.reserve(tets);
    material_.reserve(tets);
  }
  [[nodiscard]] std::size_t num_nodes() const { return points_.size(); }
  [[nodiscard]] std::size_t num_tets() const { return tets_.size(); }
  [[nodiscard]] const Point& point(NodeId v) const { return points_[v.idx()]; }
  void set_point(NodeId v, const Point& p) { points_[v.idx()] = p; }
  [[nodiscard]] const TetCorners& tet(TetId t) const { return tets_[t.idx()]; }
  void set_tet(TetId t, const TetCorners& c) { tets_[t.idx()] = c; }
  [[nodiscard]] int material(TetId t) const { return material_[t.idx()]; }
  [[nodiscard]] const std::vector<Point>& points() const { return points_; }
  [[nodiscard]] const std::vector<TetCorners>& tets() const { return tets_; }
  [[nodiscard]] const std::vector<int>& materials() const { return material_; }
  std::map<int, std::string>& material_names() { return material_names_; }
  [[nodiscard]] const std::map<int, std::string>& material_names() const {
    return material_names_;
  }

  //! Signed volume of tet t (floating point).
  [[nodiscard]] Scalar volume(TetId t) const;
  //! Sum of signed volumes.
  [[nodiscard]] Scalar total_volume() const;

 private:
  std::vector<Point> points_;
  std::vector<TetCorners> tets_;
  std::vector<int> material_;
  std::map<int, std::string> material_names_;
};

//! The mesh's distinct edges, each as (smaller node, larger node), sorted.
std::vector<std::array<NodeId, 2>> tet_edges(const TetMesh& m);

//! Signed volume of the tet (a,b,c,d).
inline Scalar tet_volume(const Point& a, const Point& b, const Point& c,
                         const Point& d) {
  return (b - a).cross(c - a).dot(d - a) / 6.0;
}

}  // namespace tthex

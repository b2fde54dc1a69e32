#include "core/tet_mesh.h"

#include "core/unique_keys.h"

#include <cstdint>
#include <utility>

namespace tthex {

Scalar TetMesh::volume(TetId t) const {
  const auto& c = tets_[t.idx()];
  return tet_volume(points_[c[0].idx()], points_[c[1].idx()],
                    points_[c[2].idx()], points_[c[3].idx()]);
}

Scalar TetMesh::total_volume() const {
  // Kahan-compensated sum: the dicing invariant compares to 1e-12.
  Scalar s = 0, comp = 0;
  for (std::size_t t = 0; t < tets_.size(); ++t) {
    const Scalar y = volume(TetId(t)) - comp;
    const Scalar u = s + y;
    comp = (u - s) - y;
    s = u;
  }
  return s;
}

std::vector<std::array<NodeId, 2>> tet_edges(const TetMesh& m) {
  const auto& tets = m.tets();
  auto key = [&](std::size_t i) {
    return tet_edge_key(tets[i / 6], static_cast<int>(i % 6));
  };
  std::vector<std::uint32_t> id;
  const std::uint32_t n =
      number_unique(6 * tets.size(), m.num_nodes(), key, id);
  std::vector<std::array<NodeId, 2>> edges(n);
  for (std::size_t i = 0; i < id.size(); ++i) {
    const auto [a, b] = key(i);
    edges[id[i]] = {NodeId(a), NodeId(b)};
  }
  return edges;
}

}  // namespace tthex

#include "core/tet_mesh.h"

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

}  // namespace tthex

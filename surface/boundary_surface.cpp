#include "surface/boundary_surface.h"

#include "core/error.h"

#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include <algorithm>
#include <unordered_map>

namespace tthex {

namespace {
struct Traits : OpenMesh::DefaultTraits {
  VertexAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::Status);
};
using OMesh = OpenMesh::PolyMesh_ArrayKernelT<Traits>;
}  // namespace

struct BoundarySurface::Impl {
  OMesh om;
  OpenMesh::FPropHandleT<std::uint32_t> f_hf;
  OpenMesh::VPropHandleT<std::uint32_t> v_node;
  std::unordered_map<std::uint32_t, OMesh::VertexHandle> vertex_of;
  std::unordered_map<std::uint32_t, OMesh::FaceHandle> face_of;

  Impl() {
    om.add_property(f_hf);
    om.add_property(v_node);
  }

  OMesh::VertexHandle vertex(const HexMesh& m, NodeId v) {
    auto it = vertex_of.find(v.idx());
    if (it != vertex_of.end()) return it->second;
    const Point& p = m.point(v);
    auto vh = om.add_vertex(OMesh::Point(static_cast<float>(p.x()),
                                         static_cast<float>(p.y()),
                                         static_cast<float>(p.z())));
    om.property(v_node, vh) = v.idx();
    vertex_of.emplace(v.idx(), vh);
    return vh;
  }

  static std::vector<NodeId> polygon_of(const HexMesh& m, HalfFaceId h) {
    const CellId c = cell_of(h);
    const int lf = local_face(h);
    const auto q = m.face_corners(c, lf);
    std::vector<NodeId> p;
    for (int i = 0; i < 4; ++i) {
      p.push_back(q[i]);
      const NodeId mid = m.slot(c, 8 + ref::kFaceEdge[lf][i]);
      if (mid.is_valid()) p.push_back(mid);
    }
    return p;
  }

  bool add(const HexMesh& m, HalfFaceId h) {
    std::vector<OMesh::VertexHandle> vs;
    for (NodeId v : polygon_of(m, h)) vs.push_back(vertex(m, v));
    const auto fh = om.add_face(vs);
    if (!fh.is_valid()) return false;
    om.property(f_hf, fh) = h.idx();
    face_of[h.idx()] = fh;
    return true;
  }

  void remove(HalfFaceId h) {
    auto it = face_of.find(h.idx());
    if (it == face_of.end()) return;
    om.delete_face(it->second, false);
    face_of.erase(it);
  }
};

BoundarySurface::BoundarySurface(const HexMesh& m)
    : impl_(std::make_unique<Impl>()) {
  // OpenMesh prints "complex edge" warnings to omerr on failure; we report.
  omerr().disable();
  std::size_t failed = 0;
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c) {
    if (!m.is_alive(CellId(c))) continue;
    for (int lf = 0; lf < 6; ++lf) {
      const HalfFaceId h = half_face(CellId(c), lf);
      if (m.is_boundary(h) && !impl_->add(m, h)) ++failed;
    }
  }
  if (failed)
    throw TopologyError("boundary surface of the hex mesh is not manifold (" +
                        std::to_string(failed) + " faces)");
}

BoundarySurface::~BoundarySurface() = default;
BoundarySurface::BoundarySurface(BoundarySurface&&) noexcept = default;
BoundarySurface& BoundarySurface::operator=(BoundarySurface&&) noexcept =
    default;

bool BoundarySurface::update(const HexMesh& m,
                             const std::vector<CellId>& cells) {
  std::vector<HalfFaceId> add;
  for (CellId c : cells)
    for (int lf = 0; lf < 6; ++lf) {
      const HalfFaceId h = half_face(c, lf);
      impl_->remove(h);
      if (m.is_alive(c) && m.is_boundary(h)) add.push_back(h);
    }
  bool ok = true;
  for (HalfFaceId h : add) ok = impl_->add(m, h) && ok;
  return ok;
}

bool BoundarySurface::on_surface(NodeId v) const {
  auto it = impl_->vertex_of.find(v.idx());
  if (it == impl_->vertex_of.end()) return false;
  for (auto f : impl_->om.vf_range(it->second)) {
    (void)f;
    return true;
  }
  return false;
}

std::vector<HalfFaceId> BoundarySurface::faces_at(NodeId v) const {
  std::vector<HalfFaceId> r;
  auto it = impl_->vertex_of.find(v.idx());
  if (it == impl_->vertex_of.end()) return r;
  for (auto f : impl_->om.vf_range(it->second))
    r.push_back(HalfFaceId(impl_->om.property(impl_->f_hf, f)));
  return r;
}

std::vector<HalfFaceId> BoundarySurface::neighbours(HalfFaceId h) const {
  std::vector<HalfFaceId> r;
  auto it = impl_->face_of.find(h.idx());
  if (it == impl_->face_of.end()) return r;
  for (auto f : impl_->om.ff_range(it->second)) {
    const HalfFaceId g(impl_->om.property(impl_->f_hf, f));
    if (std::find(r.begin(), r.end(), g) == r.end()) r.push_back(g);
  }
  return r;
}

std::vector<NodeId> BoundarySurface::polygon(HalfFaceId h) const {
  std::vector<NodeId> r;
  auto it = impl_->face_of.find(h.idx());
  if (it == impl_->face_of.end()) return r;
  for (auto v : impl_->om.fv_range(it->second))
    r.push_back(NodeId(impl_->om.property(impl_->v_node, v)));
  return r;
}

bool BoundarySurface::has_face(HalfFaceId h) const {
  return impl_->face_of.count(h.idx()) != 0;
}

std::size_t BoundarySurface::num_faces() const { return impl_->face_of.size(); }

double BoundarySurface::area(const HexMesh& m) const {
  double a = 0;
  for (const auto& [h, fh] : impl_->face_of) {
    (void)fh;
    const auto p = Impl::polygon_of(m, HalfFaceId(h));
    for (std::size_t i = 1; i + 1 < p.size(); ++i)
      a += 0.5 * (m.point(p[i]) - m.point(p[0]))
                     .cross(m.point(p[i + 1]) - m.point(p[0]))
                     .norm();
  }
  return a;
}

bool BoundarySurface::is_closed() const {
  for (const auto& [h, fh] : impl_->face_of) {
    (void)h;
    for (auto he : impl_->om.fh_range(fh))
      if (impl_->om.is_boundary(impl_->om.opposite_halfedge_handle(he)))
        return false;
  }
  return true;
}

Point face_normal(const HexMesh& m, HalfFaceId h) {
  const auto q = m.face_corners(h);
  const Point d13 = m.point(q[2]) - m.point(q[0]);
  const Point d24 = m.point(q[3]) - m.point(q[1]);
  const Point n = d13.cross(d24);
  const double l = n.norm();
  return l > 0 ? Point(n / l) : Point::Zero();
}

}  // namespace tthex

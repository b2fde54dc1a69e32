// tthex -- core types: scalar, point, strong index types.
#pragma once

#include <Eigen/Dense>

#include <compare>
#include <cstdint>
#include <functional>
#include <limits>

namespace tthex {

using Scalar = double;
using Point = Eigen::Matrix<Scalar, 3, 1>;
using Vec3 = Point;

//! A strong index: an explicit 32-bit id that cannot be mixed with another
//! kind of id (pmp's Handle, OVM's HandleT). Default-constructed ids are
//! invalid.
template <class Tag>
class Id {
 public:
  using value_type = std::uint32_t;
  static constexpr value_type kInvalid = std::numeric_limits<value_type>::max();

  constexpr Id() = default;
  constexpr explicit Id(value_type v) : idx_(v) {}
  template <class I>
  constexpr explicit Id(I v) : idx_(static_cast<value_type>(v)) {}

  [[nodiscard]] constexpr value_type idx() const { return idx_; }
  [[nodiscard]] constexpr bool is_valid() const { return idx_ != kInvalid; }
  constexpr auto operator<=>(const Id&) const = default;

 private:
  value_type idx_ = kInvalid;
};

struct NodeTag {};
struct CellTag {};
struct HalfFaceTag {};
struct TetTag {};

using NodeId = Id<NodeTag>;          //!< a node (vertex) of a tet or hex mesh
using CellId = Id<CellTag>;          //!< a hexahedral element
using HalfFaceId = Id<HalfFaceTag>;  //!< 6*cell + local face
using TetId = Id<TetTag>;            //!< a tetrahedron

//! Half-face of a hex: computed, never stored (OVM's half(s)).
constexpr HalfFaceId half_face(CellId c, int lf) {
  return HalfFaceId(c.idx() * 6u + static_cast<std::uint32_t>(lf));
}
constexpr CellId cell_of(HalfFaceId h) { return CellId(h.idx() / 6u); }
constexpr int local_face(HalfFaceId h) {
  return static_cast<int>(h.idx() % 6u);
}

}  // namespace tthex

template <class Tag>
struct std::hash<tthex::Id<Tag>> {
  std::size_t operator()(tthex::Id<Tag> id) const noexcept {
    return std::hash<std::uint32_t>{}(id.idx());
  }
};

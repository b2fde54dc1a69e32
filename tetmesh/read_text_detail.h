// tthex -- what the tet-mesh readers share beyond the text scanner
// (core/text_scan.h; not installed API): material names of sets and parts,
// and the builder that turns a file's node and element ids into a TetFile.
#pragma once

#include "core/error.h"
#include "core/text_scan.h"
#include "tetmesh/tet_io.h"

#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace tthex::tetio {

using text::check_count;
using text::fail_line;
using text::Lines;
using text::printable;
using text::split;
using text::to_int;
using text::to_real;
using text::Tokens;
using text::trim;
using text::upper;

//! The material a set or part name asks for: N for gmsh's "PhysicalVolumeN"
//! (name: the set's) and tthex export's "MAT<N>[_NAME]" (name: NAME);
//! false for any other name.
bool named_material(const std::string& set, int& id, std::string& name);

//! Builds a TetFile: nodes by file id, then tets naming ids.
class Builder {
 public:
  explicit Builder(const std::string& file) : file_(file) {}
  //! \throw InvalidInput on a duplicate or negative id
  void add_node(std::int64_t id, const Point& p, std::size_t line);
  //! Point index of id, or fails "element E names missing node N".
  std::uint32_t node(std::int64_t id, std::int64_t elem, std::size_t line);
  [[nodiscard]] bool has_node(std::int64_t id) const {
    return index_.count(id) != 0;
  }
  void add_tet(std::int64_t id, const std::array<std::uint32_t, 4>& q,
               int material, std::size_t line);
  void add_hex(std::int64_t id, const std::array<std::uint32_t, 8>& q,
               int material, std::size_t line);
  //! Checks the element id (negative or duplicate fails).
  void check_elem_id(std::int64_t id, std::size_t line);
  //! Notes a midside node of a quadratic tet: take() drops it unless a
  //! corner uses it.
  void add_midside(std::int64_t id) { midside_.push_back(id); }
  template <class It>
  void add_midside(It b, It e) {
    midside_.insert(midside_.end(), b, e);
  }
  TetFile& out() { return out_; }
  TetFile take(const char* format);
  void reserve_nodes(std::size_t n) { index_.reserve(n); }

 private:
  const std::string& file_;
  TetFile out_;
  std::unordered_map<std::int64_t, std::uint32_t> index_;
  std::unordered_map<std::int64_t, std::uint32_t> elem_lines_;
  std::vector<std::int64_t> midside_;
};

}  // namespace tthex::tetio

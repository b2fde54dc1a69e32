// tthex -- internals shared by the mesh readers and writers (not installed
// API): a text cursor that names file and line in its errors, count guards,
// and the per-format entry points that mesh_io.cpp dispatches to.
#pragma once

#include "core/error.h"
#include "hexmesh/io/mesh_io.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

namespace tthex::io {

//! Reads whitespace-separated tokens from a whole-file buffer. Every failure
//! throws InvalidInput "<file>: line N: <problem>"; the line is counted only
//! when an error is reported.
class TextCursor {
 public:
  TextCursor(std::string_view text, const std::string& file)
      : text_(text), file_(file) {}

  //! Line (1-based) of byte offset pos.
  [[nodiscard]] std::size_t line_of(std::size_t pos) const;
  //! Throws InvalidInput at the current position.
  [[noreturn]] void fail(const std::string& what) const { fail_at(pos_, what); }
  [[noreturn]] void fail_at(std::size_t pos, const std::string& what) const;

  //! Skips spaces, tabs, CR and LF.
  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) ++pos_;
  }
  //! Skips spaces and tabs (and CR) but not LF.
  void skip_blank() {
    while (pos_ < text_.size() &&
           (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\r'))
      ++pos_;
  }
  [[nodiscard]] bool at_end() {
    skip_space();
    return pos_ >= text_.size();
  }
  //! Next token; fails with "unexpected end of file, expected <what>".
  std::string_view token(const char* what);
  //! Next token without consuming it ("" at the end).
  std::string_view peek();
  //! Fails unless the next token is exactly tok.
  void expect(std::string_view tok);

  //! Integer token. \throw InvalidInput if not an integer.
  std::int64_t integer(const char* what) {
    skip_space();
    std::int64_t v = 0;
    const char* b = text_.data() + pos_;
    const char* e = text_.data() + text_.size();
    auto r = std::from_chars(b, e, v);
    if (r.ec != std::errc() || (r.ptr < e && !is_space(*r.ptr)))
      bad_number(what);
    pos_ += static_cast<std::size_t>(r.ptr - b);
    return v;
  }
  //! Integer in [lo, hi].
  std::int64_t integer(const char* what, std::int64_t lo, std::int64_t hi);
  //! Finite floating-point token (NaN and inf are refused).
  double real(const char* what) {
    skip_space();
    double v = 0;
    const char* b = text_.data() + pos_;
    const char* e = text_.data() + text_.size();
    if (b < e && *b == '+') ++b;  // from_chars refuses a leading '+'
    auto r = std::from_chars(b, e, v);
    if (r.ec != std::errc() || (r.ptr < e && !is_space(*r.ptr)))
      bad_number(what);
    if (!std::isfinite(v)) fail(std::string(what) + " is not finite");
    pos_ = static_cast<std::size_t>(r.ptr - text_.data());
    return v;
  }
  //! Rest of the current line (without CR/LF); moves to the next line.
  std::string_view rest_of_line();
  //! Moves past the next LF.
  void skip_line();

  //! Fails unless count items of at least min_bytes each fit in the rest of
  //! the file (guards every allocation sized by a count from the file).
  void check_count(std::int64_t count, std::size_t min_bytes,
                   const char* what) const;

  [[nodiscard]] std::size_t pos() const { return pos_; }
  void set_pos(std::size_t p) { pos_ = p; }
  [[nodiscard]] std::string_view text() const { return text_; }
  [[nodiscard]] const std::string& file() const { return file_; }

  static bool is_space(char c) {
    return c == ' ' || c == '\n' || c == '\t' || c == '\r' || c == '\f' ||
           c == '\v';
  }

 private:
  [[noreturn]] void bad_number(const char* what);
  std::string_view text_;
  const std::string& file_;
  std::size_t pos_ = 0;
};

//! Maps node tags of a file to point indices: a dense table when tags are
//! compact, otherwise a sorted list.
class TagMap {
 public:
  //! tags[i] is the tag of point i. \throw InvalidInput via cur on a
  //! duplicate or negative tag.
  void build(const std::vector<std::int64_t>& tags, const TextCursor& cur,
             std::size_t err_pos);
  //! Point index of tag, or MeshContents::kNoPoint.
  [[nodiscard]] std::uint32_t find(std::int64_t tag) const {
    if (!sorted_.empty() || dense_.empty()) return find_sorted(tag);
    if (tag < 0 || static_cast<std::uint64_t>(tag) >= dense_.size())
      return MeshContents::kNoPoint;
    return dense_[static_cast<std::size_t>(tag)];
  }

 private:
  [[nodiscard]] std::uint32_t find_sorted(std::int64_t tag) const;
  std::vector<std::uint32_t> dense_;
  std::vector<std::pair<std::int64_t, std::uint32_t>> sorted_;
};

//! Largest node id for which read_mesh keeps ids (placeholders are dead
//! nodes): 8 * nodes + 2^20.
inline std::int64_t max_kept_node_id(std::size_t nodes) {
  return 8 * static_cast<std::int64_t>(nodes) + (1 << 20);
}

// ---- transition elements in .vtu and .msh (graded_io.cpp) -----------------

//! The .vtu cell data array of the slot table.
inline constexpr const char* kVtuSlotArray = "tthex_slots";
//! The .msh physical groups of the midedge lines and the midface quads.
inline constexpr const char* kMshMidedgeGroup = "tthex:midedge";
inline constexpr const char* kMshMidfaceGroup = "tthex:midface";

//! True when a live cell of m is a transition element.
bool has_transitions(const HexMesh& m);
//! Why the optional slots e (point indices, kNoPoint = empty) of a hex with
//! corners q cannot be, or "" when they can: a slot holds a corner, or two
//! slots hold the same node.
std::string check_slot_row(const std::array<std::uint32_t, 8>& q,
                           const std::array<std::uint32_t, 18>& e);

//! A graded mesh as gmsh elements: a 3-node line (ends, midedge node) per
//! split edge, a 9-node quad (corners, midedge nodes of its edges 0-1 1-2
//! 2-3 3-0, midface node) per split face.
struct GradedElements {
  std::vector<std::array<NodeId, 3>> lines;
  std::vector<std::array<NodeId, 9>> quads;
};
//! Fills out; returns "" or why m's slots cannot be written that way (the
//! hexes on an edge or face disagree on its slot node, or a midface node
//! lacks its face's midedge nodes).
std::string graded_elements(const HexMesh& m, GradedElements& out);

//! The lines and quads as read (point indices) with the file position of
//! each, for errors.
struct GradedLine {
  std::array<std::uint32_t, 3> nodes;
  std::size_t pos;
};
struct GradedQuad {
  std::array<std::uint32_t, 9> nodes;
  std::size_t pos;
};
//! Sets c.extra from the lines and quads: a hex edge with a line gets its
//! midedge node, a hex face with a quad its midface node. Calls fail(pos,
//! what), which must throw, for a line or quad on no hex, two on one edge
//! or face, or a slot row that check_slot_row() refuses.
void slots_from_graded(MeshContents& c, const std::vector<GradedLine>& lines,
                       const std::vector<GradedQuad>& quads,
                       const std::function<void(std::size_t, const std::string&)>& fail);

// ---- solver decks read back (deck_io.cpp) ----------------------------------

//! Rebuilds in c the graded mesh that a deck of tthex export describes (f:
//! its equations and TTHEX PARENTS table; c: its points, hexes with node ids
//! = label - 1): the constraints export's hanging nodes become the slots of
//! the hexes they hang on, the exact export's 8 sub-hexes per transition
//! element become that element. Then the deck must be exactly what tthex
//! export writes for the rebuilt mesh. A deck without ties or table is left
//! alone. \throw InvalidInput naming file (and line) otherwise
void graded_from_deck(MeshContents& c, const TetFile& f, const std::string& path);
//! The HexMesh of c (mesh_io.cpp's conversion: the file's node ids kept).
HexMesh hex_mesh_of(const MeshContents& c);

// per-format entry points
MeshContents read_msh(const std::string& path, std::string_view text);
MeshContents read_vtu(const std::string& path, std::string_view text);
MeshContents read_tth(const std::string& path, std::string_view text);
void write_msh_tets(const TetMesh& m, const std::string& path);
void write_vtu_tets(const TetMesh& m, const std::string& path, bool ascii);

}  // namespace tthex::io

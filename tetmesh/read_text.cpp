// tthex -- the tet-mesh readers' builder and material names.
#include "tetmesh/read_text_detail.h"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace tthex::tetio {

void Builder::add_node(std::int64_t id, const Point& p, std::size_t line) {
  if (id < 0) fail_line(file_, line, "negative node id " + std::to_string(id));
  if (out_.points.size() >= 0xfffffff0u)
    fail_line(file_, line, "too many nodes");
  auto [it, fresh] =
      index_.emplace(id, static_cast<std::uint32_t>(out_.points.size()));
  if (!fresh)
    fail_line(file_, line,
              "duplicate node id " + std::to_string(id) + " (first on line " +
                  std::to_string(out_.node_lines[it->second]) + ")");
  out_.points.push_back(p);
  out_.node_ids.push_back(id);
  out_.node_lines.push_back(static_cast<std::uint32_t>(line));
}

std::uint32_t Builder::node(std::int64_t id, std::int64_t elem,
                            std::size_t line) {
  auto it = index_.find(id);
  if (it == index_.end())
    fail_line(file_, line,
              "element " + std::to_string(elem) + " names missing node " +
                  std::to_string(id));
  return it->second;
}

void Builder::check_elem_id(std::int64_t id, std::size_t line) {
  if (id < 0)
    fail_line(file_, line, "negative element id " + std::to_string(id));
  auto [it, fresh] = elem_lines_.emplace(id, static_cast<std::uint32_t>(line));
  if (!fresh)
    fail_line(file_, line,
              "duplicate element id " + std::to_string(id) +
                  " (first on line " + std::to_string(it->second) + ")");
}

void Builder::add_tet(std::int64_t id, const std::array<std::uint32_t, 4>& q,
                      int material, std::size_t line) {
  if (out_.tets.size() >= 0xfffffff0u) fail_line(file_, line, "too many tets");
  out_.tets.push_back(q);
  out_.tet_ids.push_back(id);
  out_.materials.push_back(material);
  out_.tet_lines.push_back(static_cast<std::uint32_t>(line));
}

void Builder::add_hex(std::int64_t id, const std::array<std::uint32_t, 8>& q,
                      int material, std::size_t line) {
  if (out_.hexes.size() >= 0xfffffff0u)
    fail_line(file_, line, "too many hexes");
  out_.hexes.push_back(q);
  out_.hex_ids.push_back(id);
  out_.hex_materials.push_back(material);
  out_.hex_lines.push_back(static_cast<std::uint32_t>(line));
  ++out_.skipped_elements;  // not a tet
}

TetFile Builder::take(const char* format) {
  out_.format = format;
  std::size_t dropped = 0;
  if (!midside_.empty()) {  // drop midside nodes that no corner uses
    const std::size_t n = out_.points.size();
    std::vector<std::uint8_t> keep(n, 1);
    for (std::int64_t id : midside_) {
      auto it = index_.find(id);
      if (it != index_.end()) keep[it->second] = 0;
    }
    for (const auto& q : out_.tets)
      for (std::uint32_t v : q) keep[v] = 1;
    for (const auto& q : out_.hexes)
      for (std::uint32_t v : q) keep[v] = 1;
    for (const auto& e : out_.equations)
      for (const auto& t : e.terms) keep[t.first] = 1;
    std::vector<std::uint32_t> to(n);
    std::size_t k = 0;
    for (std::size_t v = 0; v < n; ++v) {
      to[v] = static_cast<std::uint32_t>(k);
      if (!keep[v]) continue;
      out_.points[k] = out_.points[v];
      out_.node_ids[k] = out_.node_ids[v];
      out_.node_lines[k] = out_.node_lines[v];
      ++k;
    }
    dropped = n - k;
    out_.points.resize(k);
    out_.node_ids.resize(k);
    out_.node_lines.resize(k);
    for (auto& q : out_.tets)
      for (std::uint32_t& v : q) v = to[v];
    for (auto& q : out_.hexes)
      for (std::uint32_t& v : q) v = to[v];
    for (auto& e : out_.equations)
      for (auto& t : e.terms) t.first = to[t.first];
  }
  if (out_.quadratic_tets || out_.quadratic_hexes)
    out_.warnings.push_back(
        (out_.quadratic_tets
             ? std::to_string(out_.quadratic_tets) +
                   " quadratic (10-node) tets read as their 4 corners; "
             : std::string()) +
        (out_.quadratic_hexes
             ? std::to_string(out_.quadratic_hexes) +
                   " quadratic (20/27-node) hexes read as their 8 corners; "
             : std::string()) +
        std::to_string(dropped) + " midside nodes dropped");
  return std::move(out_);
}

bool named_material(const std::string& set, int& id, std::string& name) {
  const std::string u = upper(set);
  std::size_t p = 0;
  if (u.rfind("PHYSICALVOLUME", 0) == 0)
    p = 14;
  else if (u.rfind("MAT", 0) == 0)
    p = 3;
  else
    return false;
  std::size_t e = p;
  while (e < u.size() && e < p + 9 && u[e] >= '0' && u[e] <= '9') ++e;
  if (e == p || (e < u.size() && (p == 14 || u[e] != '_'))) return false;
  id = std::stoi(u.substr(p, e - p));
  name = p == 3 && e < u.size() ? set.substr(e + 1)
                                : (p == 14 ? set : std::string());
  return true;
}

}  // namespace tthex::tetio

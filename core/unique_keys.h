// tthex -- ids for the distinct keys of a list (counting sort by a first
// vertex), shared by the dicing's edge and face numbering and tet_edges().
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace tthex {

//! Assigns ids to the distinct keys of a list of sorted vertex tuples,
//! bucketed by their first vertex (counting sort): linear time, no hashing.
//! key(i) returns {first, rest} with rest a 64-bit packing of the others.
template <class KeyFn>
std::uint32_t number_unique(std::size_t n_items, std::size_t n_vertices,
                            KeyFn key, std::vector<std::uint32_t>& id_out) {
  std::vector<std::uint32_t> offset(n_vertices + 1, 0);
  for (std::size_t i = 0; i < n_items; ++i) ++offset[key(i).first + 1];
  for (std::size_t v = 0; v < n_vertices; ++v) offset[v + 1] += offset[v];
  struct Entry {
    std::uint64_t rest;
    std::uint32_t item;
  };
  std::vector<Entry> bucket(n_items);
  {
    std::vector<std::uint32_t> fill(offset.begin(), offset.end() - 1);
    for (std::size_t i = 0; i < n_items; ++i) {
      const auto k = key(i);
      bucket[fill[k.first]++] = {k.second, static_cast<std::uint32_t>(i)};
    }
  }
  id_out.assign(n_items, 0);
  std::uint32_t next = 0;
  for (std::size_t v = 0; v < n_vertices; ++v) {
    Entry* b = bucket.data() + offset[v];
    Entry* e = bucket.data() + offset[v + 1];
    std::sort(b, e,
              [](const Entry& x, const Entry& y) { return x.rest < y.rest; });
    for (Entry* p = b; p != e; ++p) {
      if (p == b || p->rest != (p - 1)->rest) ++next;
      id_out[p->item] = next - 1;
    }
  }
  return next;
}

}  // namespace tthex

// tthex -- per-element values that travel with a mesh to a file (.vtu cell
// data): the quality metrics, materials, flags.
#pragma once

#include <string>
#include <vector>

namespace tthex {

//! Per-element values written as cell data (.vtu) in element order.
struct CellField {
  std::string name;
  std::vector<double> values;  //!< one per live cell, in cell-id order
};

}  // namespace tthex

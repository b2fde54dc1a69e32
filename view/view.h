// tthex view -- the local web app: loads a mesh, serves the page and the
// JSON/binary API on 127.0.0.1 with a per-run token (docs/view.md).
#pragma once

#include <string>

namespace tthex::view {

struct ViewOptions {
  std::string mesh;          //!< any mesh tthex reads; tets are diced
  int port = 0;              //!< 0: a free port
  bool open_browser = true;  //!< try xdg-open on the URL
  //! Saves are confined here; empty = the current folder.
  std::string root;
};

//! Loads the mesh, prints the URL as the first line on stdout, serves until
//! SIGINT or SIGTERM. Returns the exit code.
//! \throw tthex::Error when the mesh cannot be read or the page's assets
//! are missing (before anything is served)
int run_view(const ViewOptions& opt);

}  // namespace tthex::view

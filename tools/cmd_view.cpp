// tthex view: the browser app to inspect, coarsen and save a mesh (view/).
#include "core/error.h"
#include "tools/cli.h"
#ifdef TTHEX_HAVE_VIEW
#include "view/view.h"
#endif

namespace tthex::cli {

namespace {

int run(const Args& a) {
#ifdef TTHEX_HAVE_VIEW
  view::ViewOptions o;
  o.mesh = a.positional[0];
  o.port = static_cast<int>(a.integer("port"));
  o.open_browser = !a.has("no-browser");
  if (a.has("root")) o.root = a.text("root");
  return view::run_view(o);
#else
  (void)a;
  throw Error(
      "tthex view is not built: install libcpp-httplib-dev and "
      "nlohmann-json3-dev, "
      "then reconfigure");
#endif
}

const Register reg(Command{
    .name = "view",
    .summary = "the browser app: inspect, colour by quality, clip, coarsen, "
               "undo, save "
               "(docs/view.md)",
    .args = {{"MESH", Type::Input, "the mesh to open (tets are diced on load)",
              kMeshFormats}},
    .options =
        {{.name = "port",
          .type = Type::Int,
          .meta = "N",
          .help = "the port on 127.0.0.1 (0: a free one)",
          .def = "0",
          .min = 0,
          .max = 65535},
         {.name = "no-browser",
          .type = Type::Flag,
          .help = "do not run xdg-open on the URL"},
         {.name = "root",
          .type = Type::Text,
          .meta = "DIR",
          .help =
              "the folder saves are confined to (default: the current one)"}},
    .notes = "The first line on stdout is the URL to open, with a fresh token; "
             "every request "
             "without it gets 403. Ctrl-C or SIGTERM stops the server.",
    .run = run});

}  // namespace

}  // namespace tthex::cli

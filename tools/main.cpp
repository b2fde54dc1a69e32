// tthex -- command line: parse against the command's table, run, report.
// Exit status: 0 done, 1 a runtime failure (a file or the mesh), 2 a usage
// error (the command line itself), 3 verify's patch test failed.
#include "core/error.h"
#include "tools/cli.h"

#include <cstdio>
#include <exception>
#include <new>
#include <string>

#include "tthex_version.h"  // generated from CMake's project(VERSION)

namespace {

void overview() { std::fputs(tthex::cli::overview_text().c_str(), stdout); }

}  // namespace

int main(int argc, char** argv) {
  using namespace tthex::cli;
  if (argc < 2) {
    std::fprintf(
        stderr,
        "usage: tthex COMMAND [ARGS] [options] ('tthex --help' lists the "
        "commands)\n");
    return kExitUsage;
  }
  const std::string cmd = argv[1];
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    if (argc == 3)
      for (const Command& c : registry())
        if (c.name == argv[2]) {
          std::fputs(help_text(c).c_str(), stdout);
          return kExitOk;
        }
    overview();
    return kExitOk;
  }
  if (cmd == "--version") {
    std::printf("tthex %s\n", TTHEX_VERSION);
    return kExitOk;
  }
  for (const Command& c : registry()) {
    if (cmd != c.name) continue;
    try {
      const Args a = parse(c, argc, argv, 2);
      if (a.help) {
        std::fputs(help_text(c).c_str(), stdout);
        return kExitOk;
      }
      return c.run(a);
    } catch (const UsageError& e) {
      const std::string m = e.what();
      std::fprintf(stderr, "tthex %s: error: %s%s\n",
                   std::string(c.name).c_str(), m.c_str(),
                   m.find("(usage: ") == std::string::npos
                       ? ("; see 'tthex " + cmd + " --help'").c_str()
                       : "");
      return kExitUsage;
    } catch (const std::bad_alloc&) {
      std::fprintf(stderr, "tthex %s: error: out of memory\n",
                   std::string(c.name).c_str());
      return kExitFailure;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "tthex %s: error: %s\n", std::string(c.name).c_str(),
                   e.what());
      return kExitFailure;
    }
  }
  std::fprintf(stderr,
               "tthex: unknown command '%s' (tthex --help lists them)\n",
               cmd.c_str());
  return kExitUsage;
}

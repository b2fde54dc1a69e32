// tthex -- command line: parse, call the library, report.
#include "core/error.h"
#include "tools/cli.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <sstream>

#include "core/file_io.h"
#include "tthex_version.h"  // generated from CMake's project(VERSION)

namespace tthex::cli {

std::vector<CommandInfo>& registry() {
  static std::vector<CommandInfo> r;
  return r;
}

std::string Args::get(const std::string& k, const std::string& def) const {
  auto it = options.find(k);
  return it == options.end() ? def : it->second;
}

std::vector<std::string> Args::all(const std::string& k) const {
  std::vector<std::string> v;
  auto [b, e] = options.equal_range(k);
  for (auto it = b; it != e; ++it) v.push_back(it->second);
  return v;
}

double Args::number(const std::string& k, double def) const {
  if (!has(k)) return def;
  const std::string s = get(k);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v))
    throw InvalidInput("--" + k + ": not a number: '" + s + "'");
  return v;
}

long Args::integer(const std::string& k, long def) const {
  if (!has(k)) return def;
  const std::string s = get(k);
  long v = 0;
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size())
    throw InvalidInput("--" + k + ": not an integer: '" + s + "'");
  return v;
}

Args parse(int argc, char** argv, int first,
           const std::vector<std::string>& valued,
           const std::vector<std::string>& flags) {
  Args a;
  auto contains = [](const std::vector<std::string>& v, const std::string& s) {
    for (const auto& x : v)
      if (x == s) return true;
    return false;
  };
  for (int i = first; i < argc; ++i) {
    std::string s = argv[i];
    if (s.size() > 1 && s[0] == '-' && !(s.size() > 1 && (std::isdigit(static_cast<unsigned char>(s[1])) || s[1] == '.'))) {
      std::string key = s.substr(s[1] == '-' ? 2 : 1);
      std::string val;
      bool has_val = false;
      if (auto eq = key.find('='); eq != std::string::npos) {
        val = key.substr(eq + 1);
        key = key.substr(0, eq);
        has_val = true;
      }
      if (key == "o") key = "output";
      if (contains(flags, key)) {
        if (has_val) throw InvalidInput("option --" + key + " takes no value");
        a.options.emplace(key, "1");
      } else if (contains(valued, key)) {
        if (!has_val) {
          if (i + 1 >= argc)
            throw InvalidInput("option --" + key + " needs a value");
          val = argv[++i];
        }
        a.options.emplace(key, val);
      } else {
        throw InvalidInput("unknown option '" + s + "'");
      }
    } else {
      a.positional.push_back(s);
    }
  }
  return a;
}

std::string json_quote(const std::string& s) {
  std::string r = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      r += '\\';
      r += static_cast<char>(c);
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      r += buf;
    } else {
      r += static_cast<char>(c);
    }
  }
  return r + "\"";
}

Json& Json::add(const std::string& k, const std::string& v) {
  items_.emplace_back(k, json_quote(v));
  return *this;
}
Json& Json::add(const std::string& k, double v) {
  if (!std::isfinite(v)) {
    items_.emplace_back(k, "null");
    return *this;
  }
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  items_.emplace_back(k, std::string(buf, r.ptr));
  return *this;
}
Json& Json::add(const std::string& k, long long v) {
  items_.emplace_back(k, std::to_string(v));
  return *this;
}
Json& Json::add(const std::string& k, bool v) {
  items_.emplace_back(k, v ? "true" : "false");
  return *this;
}
Json& Json::add_raw(const std::string& k, const std::string& json) {
  items_.emplace_back(k, json);
  return *this;
}
std::string Json::str(int indent) const {
  std::string pad(static_cast<std::size_t>(indent), ' ');
  std::string r = "{";
  for (std::size_t i = 0; i < items_.size(); ++i) {
    r += (i ? ",\n" : "\n") + pad + "  " + json_quote(items_[i].first) +
         ": " + items_[i].second;
  }
  return r + "\n" + pad + "}";
}

void write_text(const std::string& path, const std::string& text) {
  AtomicWriter w(path);
  w << text;
  w.commit();
}

}  // namespace tthex::cli

namespace {

void usage(std::FILE* f) {
  std::fprintf(f,
               "tthex %s -- graded all-hexahedral meshes from solids\n\n"
               "usage: tthex COMMAND [ARGS]\n\ncommands:\n",
               TTHEX_VERSION);
  for (const auto& c : tthex::cli::registry())
    std::fprintf(f, "  %s\n", c.usage);
  std::fprintf(f, "\nOutput formats follow the extension. "
                  "Run 'tthex COMMAND --help' for details.\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  const std::string cmd = argv[1];
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    usage(stdout);
    return 0;
  }
  if (cmd == "--version") {
    std::printf("tthex %s\n", TTHEX_VERSION);
    return 0;
  }
  for (const auto& c : tthex::cli::registry()) {
    if (cmd != c.name) continue;
    for (int i = 2; i < argc; ++i)
      if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
        std::printf("usage: tthex %s\n", c.usage);
        return 0;
      }
    try {
      return c.run(argc, argv);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "tthex %s: error: %s\n", c.name, e.what());
      return 1;
    }
  }
  std::fprintf(stderr, "tthex: unknown command '%s'\n", cmd.c_str());
  usage(stderr);
  return 2;
}

// tthex CLI -- the option parser, the path checks, --help, staged outputs
// and the JSON writer shared by every command (tools/cli.h).
#include "tools/cli.h"

#include "core/parse.h"

#include "core/file_io.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "hexmesh/io/mesh_io.h"
#include "tthex_version.h"  // generated from CMake's project(VERSION)

namespace tthex::cli {

namespace fs = std::filesystem;

namespace {

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> r;
  std::size_t b = 0;
  for (;;) {
    const std::size_t e = s.find(sep, b);
    r.push_back(s.substr(b, e == std::string_view::npos ? e : e - b));
    if (e == std::string_view::npos) return r;
    b = e + 1;
  }
}

bool contains(std::string_view list, std::string_view v, char sep = '|') {
  for (std::string_view x : split(list, sep))
    if (x == v) return true;
  return false;
}

// "a, b or c" for messages and help
std::string or_list(std::string_view list) {
  const auto v = split(list, '|');
  std::string r;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) r += i + 1 == v.size() ? " or " : ", ";
    r += v[i];
  }
  return r;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

std::string dashes(std::string_view name) {
  return name == "output" ? "-o" : "--" + std::string(name);
}

bool has_range(const Option& o) { return o.min != -kInf || o.max != kInf; }

// "> 0", ">= 1", "in [0, 1]", "0 or in (70.6, 180)"
std::string range_text(const Option& o) {
  std::string r;
  if (o.min != -kInf && o.max != kInf)
    r = "in " + std::string(o.min_open ? "(" : "[") + num(o.min) + ", " +
        num(o.max) + (o.max_open ? ")" : "]");
  else if (o.min != -kInf)
    r = (o.min_open ? "> " : ">= ") + num(o.min);
  else if (o.max != kInf)
    r = (o.max_open ? "< " : "<= ") + num(o.max);
  return o.zero_off ? "0 or " + r : r;
}

bool in_range(const Option& o, double v) {
  if (o.zero_off && v == 0) return true;
  if (o.min_open ? !(v > o.min) : !(v >= o.min)) return false;
  return o.max_open ? v < o.max : v <= o.max;
}

bool is_numeric(Type t) {
  return t == Type::Int || t == Type::Real || t == Type::Ints ||
         t == Type::Reals;
}

void check_number(const Option& o, double v, std::string_view raw) {
  if (!in_range(o, v))
    throw UsageError(dashes(o.name) + ": must be " + range_text(o) + ", got '" +
                     std::string(raw) + "'");
}

// The value's type and range; extensions of outputs. Paths come later.
void check_value(const Option& o, const std::string& v) {
  const std::string what = dashes(o.name);
  if (v.empty()) throw UsageError(what + ": empty value");
  switch (o.type) {
    case Type::Flag:
    case Type::Text:
    case Type::Input:
      return;
    case Type::Output:
      check_extension(v, o.values, what);
      return;
    case Type::Choice:
      if (!contains(o.values, v))
        throw UsageError(what + ": expected " + or_list(o.values) + ", got '" +
                         v + "'");
      return;
    case Type::Int:
      check_number(o, static_cast<double>(parse_integer(v, what)), v);
      return;
    case Type::Real:
      check_number(o, parse_real(v, what), v);
      return;
    case Type::Ints:
    case Type::Reals: {
      const auto parts = split(v, ',');
      if (o.count > 0 && parts.size() != static_cast<std::size_t>(o.count))
        throw UsageError(what + ": expected " + std::to_string(o.count) +
                         " comma-separated numbers (" + std::string(o.meta) +
                         "), got '" + v + "'");
      for (std::string_view p : parts) {
        const double x = o.type == Type::Ints
                             ? static_cast<double>(parse_integer(p, what))
                             : parse_real(p, what);
        check_number(o, x, p);
      }
      return;
    }
  }
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> d(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = d[0];
    d[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
      diag = up;
    }
  }
  return d[b.size()];
}

std::string unknown_option(const Command& c, const std::string& token,
                           std::string_view key) {
  std::string best;
  std::size_t bd = 3;
  for (const Option& o : c.options) {
    const std::size_t d = edit_distance(key, o.name);
    if (d < bd) {
      bd = d;
      best = dashes(o.name);
    }
  }
  return "unknown option '" + token + "'" +
         (best.empty() ? "" : " (did you mean " + best + "?)");
}

// "-x..." and "--x..." are options; "-5", "-.5" and "-" are values.
bool looks_like_option(const std::string& s) {
  return s.size() > 1 && s[0] == '-' &&
         !(std::isdigit(static_cast<unsigned char>(s[1])) || s[1] == '.');
}

std::string synopsis(const Command& c) {
  std::string s = "tthex " + std::string(c.name);
  for (const Positional& p : c.args) s += " " + std::string(p.name);
  bool optional = false;
  for (const Option& o : c.options) {
    if (o.required)
      s += " " + dashes(o.name) + " " + std::string(o.meta);
    else
      optional = true;
  }
  return optional ? s + " [options]" : s;
}

void check_paths(const Args& a) {
  const Command& c = a.command();
  std::vector<std::pair<std::string, std::string>> outs;  // path, what
  for (std::size_t i = 0; i < c.args.size(); ++i) {
    const Positional& p = c.args[i];
    const std::string& v = a.positional[i];
    if (p.type == Type::Input) check_input(v, p.name);
    if (p.type == Type::Output) {
      check_output(v, p.values, p.name);
      outs.emplace_back(v, std::string(p.name));
    }
  }
  for (const auto& [k, v] : a.options) {
    const Option* o = c.find(k);
    if (o->type == Type::Input) check_input(v, dashes(k));
    if (o->type == Type::Output) {
      check_output(v, o->values, dashes(k));
      outs.emplace_back(v, dashes(k));
    }
  }
  for (std::size_t i = 0; i < outs.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      std::error_code e1, e2;
      if (fs::weakly_canonical(outs[i].first, e1) ==
              fs::weakly_canonical(outs[j].first, e2) &&
          !e1 && !e2)
        throw UsageError(outs[i].first + ": named by both " + outs[j].second +
                         " and " + outs[i].second);
    }
}

void check_combinations(const Args& a) {
  const Command& c = a.command();
  for (const Option& o : c.options) {
    if (o.required && !a.has(o.name))
      throw UsageError(dashes(o.name) + " " + std::string(o.meta) +
                       " is required (usage: " + synopsis(c) + ")");
    if (!o.only_for.empty() && a.has(o.name) && !a.positional.empty() &&
        !contains(o.only_for, a.positional[0]))
      throw UsageError(dashes(o.name) + " does not apply to " +
                       a.positional[0] + " (only to " + or_list(o.only_for) +
                       ")");
  }
  for (const auto& group : c.exclusive) {
    std::vector<std::string> given;
    for (std::string_view n : group)
      if (a.has(n)) given.push_back(dashes(n));
    if (given.size() > 1)
      throw UsageError(given[0] + " and " + given[1] + " cannot be combined");
  }
  if (!c.one_of.empty()) {
    bool any = false;
    std::string names;
    for (std::string_view n : c.one_of) {
      any = any || a.has(n);
      names += (names.empty() ? "" : ", ") + dashes(n);
    }
    if (!any) throw UsageError("give at least one of " + names);
  }
}

}  // namespace

const Option* Command::find(std::string_view option) const {
  for (const Option& o : options)
    if (o.name == option) return &o;
  return nullptr;
}

std::vector<Command>& registry() {
  static std::vector<Command> r;
  return r;
}

// The library's parsers (core/parse.h), their refusals as usage errors.
template <class F>
auto as_usage(F&& f) {
  try {
    return f();
  } catch (const UsageError&) {
    throw;
  } catch (const InvalidInput& e) {
    throw UsageError(e.what());
  }
}

double parse_real(std::string_view s, std::string_view what) {
  return as_usage([&] { return tthex::parse_real(s, what); });
}

long long parse_integer(std::string_view s, std::string_view what) {
  return as_usage([&] { return tthex::parse_integer(s, what); });
}

std::vector<double> parse_reals(std::string_view s, std::string_view what,
                                std::size_t n) {
  return as_usage([&] { return tthex::parse_reals(s, what, n); });
}

Region parse_region(const std::string& spec) {
  return as_usage([&] { return tthex::parse_region(spec); });
}

namespace {

// " (--nodes)" after a message about an option's file; nothing for the
// positional arguments, whose meaning the message already makes plain
std::string which(std::string_view what) {
  return what.starts_with("-") ? " (" + std::string(what) + ")" : "";
}

}  // namespace

void check_input(const std::string& path, std::string_view what) {
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (ec || !fs::exists(st))
    throw IoError(path + ": no such file" + which(what));
  if (fs::is_directory(st))
    throw IoError(path + ": is a folder, not a file" + which(what));
  if (::access(path.c_str(), R_OK) != 0)
    throw IoError(path + ": cannot read: " + std::strerror(errno));
}

void check_extension(const std::string& path, std::string_view exts,
                     std::string_view what) {
  const std::string e = extension(path);
  if (exts.empty() || contains(exts, e)) return;
  const bool deck = contains(".inp|.k|.key|.exo|.e|.mesh", e);
  throw UsageError(
      path + ": " +
      (e.empty() ? "no extension" : "unknown format '" + e + "'") +
      which(what) + " (use " + or_list(exts) + ")" +
      (deck ? "; solver decks are written by 'tthex export'" : ""));
}

void check_output(const std::string& path, std::string_view exts,
                  std::string_view what) {
  check_extension(path, exts, what);
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw IoError(path + ": is a folder, not a file" + which(what));
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  if (!fs::is_directory(dir, ec))
    throw IoError(path + ": folder " + dir.string() + " does not exist" +
                  which(what));
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw IoError(path + ": folder " + dir.string() +
                  " is not writable: " + std::strerror(errno) + which(what));
}

bool Args::has(std::string_view name) const {
  return options.find(name) != options.end();
}

std::string Args::value(std::string_view name) const {
  if (auto it = options.find(name); it != options.end()) return it->second;
  const Option* o = command_->find(name);
  if (!o || o->def.empty())
    throw Error("internal: --" + std::string(name) + " has no value");
  return std::string(o->def);
}

std::string Args::text(std::string_view name) const {
  if (!has(name)) {
    const Option* o = command_->find(name);
    if (o && o->def.empty()) return "";
  }
  return value(name);
}

double Args::real(std::string_view name) const {
  return parse_real(value(name), dashes(name));
}

long long Args::integer(std::string_view name) const {
  return parse_integer(value(name), dashes(name));
}

std::vector<double> Args::reals(std::string_view name) const {
  return parse_reals(value(name), dashes(name), 0);
}

std::vector<long long> Args::ints(std::string_view name) const {
  std::vector<long long> r;
  const std::string v = value(name);  // split() returns views into it
  for (std::string_view p : split(v, ','))
    r.push_back(parse_integer(p, dashes(name)));
  return r;
}

std::vector<std::string> Args::all(std::string_view name) const {
  std::vector<std::string> v;
  auto [b, e] = options.equal_range(name);
  for (auto it = b; it != e; ++it) v.push_back(it->second);
  return v;
}

std::string Args::given(std::string_view name) const {
  return dashes(name) + " " + text(name);
}

Args parse(const Command& c, int argc, char** argv, int first) {
  Args a(c);
  bool only_positional = false;
  for (int i = first; i < argc; ++i) {
    const std::string s = argv[i];
    if (only_positional || !looks_like_option(s)) {
      a.positional.push_back(s);
      continue;
    }
    if (s == "--") {
      only_positional = true;
      continue;
    }
    if (s == "--help" || s == "-h") {
      a.help = true;
      return a;
    }
    const bool single = s[1] != '-';
    std::string key = s.substr(single ? 1 : 2), val;
    bool has_val = false;
    if (auto eq = key.find('='); eq != std::string::npos) {
      val = key.substr(eq + 1);
      key.resize(eq);
      has_val = true;
    }
    if (single && key != "o") throw UsageError(unknown_option(c, s, key));
    if (key == "o") key = "output";
    const Option* o = c.find(key);
    if (!o) throw UsageError(unknown_option(c, s, key));
    if (!o->repeat && a.has(key))
      throw UsageError(dashes(key) + " given twice");
    if (o->type == Type::Flag) {
      if (has_val) throw UsageError(dashes(key) + " takes no value");
      a.options.emplace(key, "1");
      continue;
    }
    if (!has_val) {
      if (i + 1 >= argc)
        throw UsageError(dashes(key) + " needs a value (" +
                         std::string(o->meta) + ")");
      val = argv[++i];
      // a forgotten value: the next option was taken for it (numbers are
      // let through: "-inf" is then refused as a number)
      if (looks_like_option(val) && !is_numeric(o->type))
        throw UsageError(dashes(key) + " needs a value (" +
                         std::string(o->meta) + "), got the option '" + val +
                         "'");
    }
    check_value(*o, val);
    a.options.emplace(key, val);
  }
  if (a.positional.size() != c.args.size())
    throw UsageError("expected " + std::to_string(c.args.size()) +
                     (c.args.size() == 1 ? " argument" : " arguments") +
                     ", got " + std::to_string(a.positional.size()) +
                     " (usage: " + synopsis(c) + ")");
  for (std::size_t i = 0; i < c.args.size(); ++i) {
    const Positional& p = c.args[i];
    const std::string& v = a.positional[i];
    if (p.type == Type::Choice && !contains(p.values, v))
      throw UsageError(std::string(p.name) + ": expected " + or_list(p.values) +
                       ", got '" + v + "'");
    if (p.type == Type::Output || p.type == Type::Input)
      check_extension(v, p.values, p.name);
  }
  check_combinations(a);
  check_paths(a);
  return a;
}

// ---- --help ---------------------------------------------------------------

namespace {

constexpr std::size_t kWidth = 96, kLeft = 26;

// Appends words to out, wrapped at kWidth with `indent` spaces on every
// continuation line; `col` is the current column. A tail (the bracketed
// details) is kept on one line when it fits on one.
void wrap(std::string& out, std::size_t& col, std::size_t indent,
          std::string_view text, std::string_view tail = {}) {
  auto put = [&](std::string_view w) {
    if (col > indent && col + 1 + w.size() > kWidth) {
      out += "\n" + std::string(indent, ' ');
      col = indent;
    } else if (col > indent) {
      out += ' ';
      ++col;
    }
    out += w;
    col += w.size();
  };
  for (std::string_view w : split(text, ' '))
    if (!w.empty()) put(w);
  if (tail.empty()) return;
  if (indent + tail.size() <= kWidth)
    put(tail);
  else
    for (std::string_view w : split(tail, ' '))
      if (!w.empty()) put(w);
}

// "  left  text [tail]", text hanging at `left_width`.
void entry(std::string& out, const std::string& left, std::string_view text,
           std::string_view tail = {}, std::size_t left_width = kLeft) {
  std::string line = "  " + left;
  if (line.size() + 2 > left_width) {
    out += line + "\n";
    line.clear();
  }
  line.resize(left_width, ' ');
  out += line;
  std::size_t col = left_width;
  wrap(out, col, left_width, text, tail);
  out += "\n";
}

void paragraph(std::string& out, std::string_view text) {
  std::size_t col = 0;
  wrap(out, col, 0, text);
  out += "\n";
}

std::string details(const Option& o) {
  std::vector<std::string> d;
  if (o.type == Type::Choice) d.push_back(or_list(o.values));
  if ((o.type == Type::Output || o.type == Type::Input) && !o.values.empty())
    d.push_back(or_list(o.values));
  if (is_numeric(o.type)) {
    std::string r = o.type == Type::Ints || o.type == Type::Reals
                        ? (o.count ? std::to_string(o.count) : "1 or more") +
                              std::string(" numbers")
                        : (o.type == Type::Int ? "whole number" : "");
    if (has_range(o)) {
      if (o.type == Type::Ints || o.type == Type::Reals)
        r += ", each " + range_text(o);
      else
        r = (r.empty() ? "" : r + " ") + range_text(o);
    }
    if (!r.empty()) d.push_back(r);
  }
  if (o.required) d.emplace_back("required");
  if (o.repeat) d.emplace_back("repeatable");
  if (!o.only_for.empty()) d.push_back(or_list(o.only_for) + " only");
  if (!o.def.empty()) d.push_back("default " + std::string(o.def));
  std::string r;
  for (const auto& x : d) r += (r.empty() ? "" : "; ") + x;
  return r.empty() ? "" : "[" + r + "]";
}

}  // namespace

std::string help_text(const Command& c) {
  std::string out =
      "usage: " + synopsis(c) + "\n\n" + std::string(c.summary) + "\n";
  if (!c.args.empty()) {
    out += "\narguments:\n";
    for (const Positional& p : c.args) {
      entry(out, std::string(p.name), p.help,
            p.values.empty() ? "" : "[" + or_list(p.values) + "]");
    }
  }
  if (!c.options.empty()) {
    out += "\noptions:\n";
    for (const Option& o : c.options) {
      std::string left =
          o.name == "output" ? "-o, --output" : "--" + std::string(o.name);
      if (o.type != Type::Flag) left += " " + std::string(o.meta);
      entry(out, left, o.help, details(o));
    }
  }
  if (!c.exclusive.empty() || !c.one_of.empty()) out += "\n";
  for (const auto& g : c.exclusive) {
    std::string names;
    for (std::string_view n : g)
      names += (names.empty() ? "" : " and ") + dashes(n);
    out += names + " exclude each other.\n";
  }
  if (!c.one_of.empty()) {
    std::string names;
    for (std::string_view n : c.one_of)
      names += (names.empty() ? "" : ", ") + dashes(n);
    paragraph(out, "At least one of " + names + " is needed.");
  }
  if (!c.notes.empty()) {
    out += "\n";
    paragraph(out, c.notes);
  }
  out += "\n";
  paragraph(out,
            "Exit status: 0 done, 1 failed (a file or the mesh), 2 usage error "
            "(this command line)" +
                std::string(c.name == "verify" ? ", 3 patch test failed" : "") +
                ".");
  return out;
}

std::string overview_text() {
  std::string out = "tthex " TTHEX_VERSION
                    " -- graded all-hexahedral meshes from solids\n\n"
                    "usage: tthex COMMAND [ARGS] [options]\n\ncommands:\n";
  // the pipeline's order, not the link order of the registrations
  static constexpr std::string_view kOrder[] = {
      "mesh",   "dice",   "smooth",   "quality", "coarsen",
      "export", "verify", "generate", "convert", "info"};
  std::vector<const Command*> cs;
  for (const Command& c : registry()) cs.push_back(&c);
  auto rank = [](const Command* c) {
    return std::find(std::begin(kOrder), std::end(kOrder), c->name) -
           std::begin(kOrder);
  };
  std::stable_sort(
      cs.begin(), cs.end(),
      [&](const Command* a, const Command* b) { return rank(a) < rank(b); });
  for (const Command* c : cs)
    entry(out, std::string(c->name), c->summary, {}, 12);
  out +=
      "\nOutput formats follow the extension. 'tthex COMMAND --help' lists "
      "every option\nwith its meaning and default.\n";
  return out;
}

// ---- staged outputs ----------------------------------------------------

Outputs::~Outputs() {
  for (const auto& f : files_) std::remove(f.second.c_str());
}

std::string Outputs::stage(const std::string& path) {
  const fs::path p(path);
  const std::string tmp =
      (p.parent_path() /
       (p.stem().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
        std::to_string(files_.size()) + p.extension().string()))
          .string();
  files_.emplace_back(path, tmp);
  return tmp;
}

void Outputs::write(const std::string& path,
                    const std::function<void(const std::string&)>& w) {
  const std::string tmp = stage(path);
  try {
    w(tmp);
  } catch (const std::exception& e) {
    std::string m = e.what();
    for (std::size_t at; (at = m.find(tmp)) != std::string::npos;)
      m.replace(at, tmp.size(), path);
    throw Error(m);
  }
}

void Outputs::text(const std::string& path, const std::string& text) {
  write(path, [&](const std::string& tmp) {
    AtomicWriter w(tmp);
    w << text;
    w.commit();
  });
}

void Outputs::commit() {
  // every temporary first, so that a missing one leaves every target as it
  // was
  for (const auto& [path, tmp] : files_)
    if (!fs::exists(tmp)) throw IoError(path + ": was not written");
  for (const auto& [path, tmp] : files_)
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw IoError(path + ": cannot rename " + tmp +
                    " onto it: " + std::strerror(errno));
  files_.clear();
}

// ---- JSON --------------------------------------------------------------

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
    r += (i ? ",\n" : "\n") + pad + "  " + json_quote(items_[i].first) + ": " +
         items_[i].second;
  }
  return r + "\n" + pad + "}";
}

WriteOptions write_options(const Args& a) {
  WriteOptions wo;
  wo.drop_transitions =
      a.command().find("drop-transitions") && a.has("drop-transitions");
  wo.vtu_ascii = a.command().find("ascii") && a.has("ascii");
  return wo;
}

}  // namespace tthex::cli

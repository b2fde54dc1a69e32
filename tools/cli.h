// tthex CLI -- the option table every command declares, the one parser that
// reads a command line against it (and writes `--help` from it), the checks
// on every path before any work, staged outputs, and JSON summaries.
#pragma once

#include "core/error.h"
#include "core/region.h"

#include <functional>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace tthex {
struct WriteOptions;
}

namespace tthex::cli {

//! The command line itself is wrong: an unknown option, a value that does
//! not parse or is out of range, a missing or extra argument, options that
//! exclude each other. main prints one line and exits kExitUsage. Problems
//! that only the files reveal (missing input, unwritable folder, bad
//! content) are other tthex::Error and exit kExitFailure.
class UsageError : public InvalidInput {
 public:
  using InvalidInput::InvalidInput;
};

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitVerifyFailed = 3;

enum class Type {
  Flag,    //!< takes no value
  Text,    //!< any non-empty text
  Choice,  //!< one of `values` ("opt|cond|iso")
  Int,     //!< a whole integer within the range
  Real,    //!< a finite real within the range
  Ints,    //!< comma-separated integers within the range (`count` of them)
  Reals,   //!< comma-separated finite reals within the range (`count`)
  Input,   //!< a file that is read: exists, is not a folder, is readable
  Output,  //!< a file that is written: extension in `values` (when set), its
           //!< folder exists and is writable, it is not a folder
};

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// The formats the readers take, by extension (Positional::values).
// (.inp and .k: the decks tthex export writes, read back as the graded mesh)
inline constexpr std::string_view kHexFormats = ".vtu|.msh|.tth|.inp|.k";
inline constexpr std::string_view kTetFormats =
    ".vtu|.msh|.node|.ele|.unv|.inp|.cdb|.ans|.mesh|.vtk";
inline constexpr std::string_view kMeshFormats =
    ".vtu|.msh|.tth|.node|.ele|.unv|.inp|.k|.cdb|.ans|.mesh|.vtk";
//! kMeshFormats and the surfaces (tthex info reads either).
inline constexpr std::string_view kAnyFormats =
    ".stl|.off|.vtu|.msh|.tth|.node|.ele|.unv|.inp|.k|.cdb|.ans|.mesh|.vtk";

//! One row of a command's option table. The parser, `--help` and the
//! docs/cli.md test all read this row, so they cannot disagree.
struct Option {
  std::string_view name = {};  //!< without "--"; "output" is also "-o"
  Type type = Type::Flag;
  std::string_view meta = {};  //!< the value's name in --help ("V", "FILE")
  std::string_view help = {};  //!< what it does, one sentence
  //! The value used when the option is not given, as it would be typed;
  //! empty = none (the help says what absence means).
  std::string_view def = {};
  //! Choice: "a|b|c". Input/Output: allowed extensions ".vtu|.msh".
  std::string_view values = {};
  double min = -kInf, max = kInf;  //!< Int/Real/Ints/Reals: the range
  bool min_open = false, max_open = false;
  bool zero_off = false;  //!< 0 is accepted outside the range ("0 = off")
  int count = 0;          //!< Ints/Reals: how many values; 0 = one or more
  bool repeat = false;    //!< may be given more than once
  bool required = false;
  //! Only for these values of the first positional argument ("box|cylinder");
  //! empty = always.
  std::string_view only_for = {};
};

//! --drop-transitions, one row for every command that writes a hex mesh:
//! .vtu and .msh carry transition elements (docs/formats.md); this asks for
//! the corner hexes alone (a non-conforming mesh) instead.
inline constexpr Option kDropTransitionsOption{
    .name = "drop-transitions",
    .help =
        "write a graded mesh's transition elements as their corner hexes alone "
        "(the hanging-node ties are lost: the mesh is then non-conforming)"};

//! --ascii, for every command that writes a mesh: .vtu as text.
inline constexpr Option kAsciiOption{
    .name = "ascii",
    .help =
        "write .vtu arrays as ASCII text (default: binary, appended and "
        "zlib-compressed, as ParaView writes)"};

//! --transition, for every command that writes a solver deck: how the
//! transition elements go into it (hexmesh/fem/solver_io.h).
inline constexpr Option kTransitionOption{
    .name = "transition",
    .type = Type::Choice,
    .meta = "HOW",
    .help =
        "constraints = plain 8-node hexes with the hanging nodes tied by "
        "equations; exact = each transition element as 8 sub-hexes",
    .def = "constraints",
    .values = "constraints|exact"};

struct Positional {
  std::string_view name = {};  //!< "INPUT"
  Type type = Type::Input;     //!< Input, Output, Text or Choice
  std::string_view help = {};
  std::string_view values = {};  //!< extensions (Input/Output) or choices
};

class Args;

//! A subcommand: its table and what it runs. run() returns the exit code
//! and throws tthex::Error on failure.
struct Command {
  std::string_view name = {};
  std::string_view summary = {};  //!< one line for `tthex --help`
  std::vector<Positional> args = {};
  std::vector<Option> options = {};
  //! Groups of options of which at most one may be given.
  std::vector<std::vector<std::string_view>> exclusive = {};
  //! Options of which at least one must be given (empty = no such rule).
  std::vector<std::string_view> one_of = {};
  std::string_view notes = {};  //!< printed after the options in --help
  int (*run)(const Args&) = nullptr;

  [[nodiscard]] const Option* find(std::string_view option) const;
};

//! A command line parsed and checked against its Command: every value has
//! the type and range of its row, every input exists, every output can be
//! written. The accessors return the given value or the row's default.
class Args {
 public:
  explicit Args(const Command& c) : command_(&c) {}
  [[nodiscard]] const Command& command() const { return *command_; }
  std::vector<std::string> positional;
  bool help = false;  //!< --help or -h was given

  [[nodiscard]] bool has(std::string_view name) const;
  [[nodiscard]] std::string text(std::string_view name) const;
  [[nodiscard]] double real(std::string_view name) const;
  [[nodiscard]] long long integer(std::string_view name) const;
  [[nodiscard]] std::vector<double> reals(std::string_view name) const;
  [[nodiscard]] std::vector<long long> ints(std::string_view name) const;
  //! Every value of a repeatable option, in order.
  [[nodiscard]] std::vector<std::string> all(std::string_view name) const;
  //! "--name" as the user typed it, with the value: for messages.
  [[nodiscard]] std::string given(std::string_view name) const;

  std::multimap<std::string, std::string, std::less<>> options;

 private:
  [[nodiscard]] std::string value(std::string_view name) const;
  const Command* command_;
};

//! Parses argv[first..] against c: unknown options, missing values, values
//! out of type or range, wrong argument counts, exclusive options, and
//! --help are found here; then every input and output path is checked
//! (check_input / check_output), before the command reads anything.
//! \throw UsageError, or IoError for a path
Args parse(const Command& c, int argc, char** argv, int first);

//! A whole, finite number (std::from_chars: no trailing text, no "nan" or
//! "inf"); what names the option in the message. \throw UsageError
double parse_real(std::string_view s, std::string_view what);
long long parse_integer(std::string_view s, std::string_view what);
//! "1,2,3": n numbers (n = 0: any count >= 1). \throw UsageError
std::vector<double> parse_reals(std::string_view s, std::string_view what,
                                std::size_t n);
//! A --region spec (core/region.h). \throw UsageError
Region parse_region(const std::string& spec);

//! The input exists, is a file and can be read. \throw IoError
void check_input(const std::string& path, std::string_view what);
//! The extension is one of `exts` (".vtu|.msh", empty = any). \throw
//! UsageError, pointing to `tthex export` for solver decks
void check_extension(const std::string& path, std::string_view exts,
                     std::string_view what);
//! The output's extension is one of `exts` (".vtu|.msh", empty = any;
//! UsageError otherwise, pointing to `tthex export` for solver decks), it is
//! not a folder, and its folder exists and is writable (IoError).
void check_output(const std::string& path, std::string_view exts,
                  std::string_view what);

//! `tthex NAME --help`, generated from the table.
std::string help_text(const Command& c);
//! `tthex --help`.
std::string overview_text();

//! Every file a command writes, all or none: each is written under a
//! temporary name next to its target (same extension, so the writers pick
//! the same format) and renamed onto it by commit(), after everything has
//! succeeded. Without commit() the destructor removes the temporaries, so a
//! failure at any point leaves no file behind and overwrites none.
class Args;
//! The mesh writers' options from --drop-transitions and --ascii (either
//! may be absent from a command's table).
WriteOptions write_options(const Args& a);

class Outputs {
 public:
  Outputs() = default;
  Outputs(const Outputs&) = delete;
  Outputs& operator=(const Outputs&) = delete;
  ~Outputs();
  //! Calls write(temporary) for path; its errors name path, not the
  //! temporary.
  void write(const std::string& path,
             const std::function<void(const std::string&)>& write);
  void text(const std::string& path, const std::string& text);
  //! The temporary that stands for path until commit().
  [[nodiscard]] std::string stage(const std::string& path);
  //! Renames every temporary onto its target. \throw IoError
  void commit();

 private:
  std::vector<std::pair<std::string, std::string>> files_;  // target, temp
};

//! Registered by each tools/cmd_*.cpp through a static Register object.
std::vector<Command>& registry();
struct Register {
  explicit Register(Command c) { registry().push_back(std::move(c)); }
};

//! Minimal JSON object writer for --json summaries.
class Json {
 public:
  Json& add(const std::string& key, const std::string& v);
  Json& add(const std::string& key, const char* v) {
    return add(key, std::string(v));
  }
  Json& add(const std::string& key, double v);
  Json& add(const std::string& key, long long v);
  Json& add(const std::string& key, std::size_t v) {
    return add(key, static_cast<long long>(v));
  }
  Json& add(const std::string& key, int v) {
    return add(key, static_cast<long long>(v));
  }
  Json& add(const std::string& key, bool v);
  Json& add_raw(const std::string& key, const std::string& json);
  [[nodiscard]] std::string str(int indent = 0) const;

 private:
  std::vector<std::pair<std::string, std::string>> items_;
};
std::string json_quote(const std::string& s);

}  // namespace tthex::cli

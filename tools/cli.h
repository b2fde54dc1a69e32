// tthex CLI -- shared argument parsing and summary output for subcommands.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace tthex::cli {

//! Parsed command line: positional arguments and --options. A flag listed in
//! `flags` takes no value; every other --name takes the next argument (or
//! --name=value). Unknown options are an error.
struct Args {
  std::vector<std::string> positional;
  std::multimap<std::string, std::string> options;
  [[nodiscard]] bool has(const std::string& k) const {
    return options.count(k) != 0;
  }
  [[nodiscard]] std::string get(const std::string& k,
                                const std::string& def = "") const;
  [[nodiscard]] std::vector<std::string> all(const std::string& k) const;
  [[nodiscard]] double number(const std::string& k, double def) const;
  [[nodiscard]] long integer(const std::string& k, long def) const;
};

//! \throw tthex::InvalidInput for an unknown option or a missing value
Args parse(int argc, char** argv, int first,
           const std::vector<std::string>& valued,
           const std::vector<std::string>& flags);

//! A subcommand: returns the process exit code; throws tthex::Error on
//! failure (main prints one line and exits 1).
using Command = int (*)(int argc, char** argv);

struct CommandInfo {
  const char* name;
  Command run;
  const char* usage;
};

//! Registered by each tools/cmd_*.cpp through a static Register object.
std::vector<CommandInfo>& registry();
struct Register {
  Register(const char* name, Command run, const char* usage) {
    registry().push_back({name, run, usage});
  }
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

//! Writes text to path atomically.
void write_text(const std::string& path, const std::string& text);

}  // namespace tthex::cli

#pragma once
// Declared parameters and their resolved values.
//
// Every parameter of the project is declared exactly once, in a ParamTable, with its name, default,
// unit, meaning and valid range. core::read_config() reads the tables from the PETSc options database
// (YAML scene files given with -options_file_yaml, then the command line), checks every value against
// its declaration and returns a Config; -help lists every declared option with default, unit and range.
// A bad value is a core::Error naming the option and what was expected; core::reject_unknown_options()
// makes any option that no table declared (and no PETSc object used) an error too. Both run before any
// output is created, so a rejected configuration writes nothing.
#include <mpi.h>

#include <cstdint>
#include <limits>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace core {

enum class ParamKind { Real, Integer, Boolean, Text, Choice };

// Valid range of a Real or Integer parameter: [lo, hi] with either end optionally open.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  static Range any() { return {}; }
  static Range closed(double a, double b) { return {a, b, false, false}; }
  static Range left_open(double a, double b) { return {a, b, true, false}; }   // (a, b]
  static Range right_open(double a, double b) { return {a, b, false, true}; }  // [a, b)
  static Range positive(double hi = std::numeric_limits<double>::infinity()) { return {0.0, hi, true, false}; }
  static Range nonnegative(double hi = std::numeric_limits<double>::infinity()) { return {0.0, hi, false, false}; }
  bool contains(double v) const;
  std::string describe() const;  // "(0, 1]" etc.
};

struct ParamSpec {
  std::string name;  // full option name without the leading dash, e.g. "gamma" or "sh_eps"
  ParamKind kind = ParamKind::Real;
  std::string default_value;         // textual default ("" = empty text)
  std::string unit;                  // "1" for dimensionless, "sigma", "sqrt(sigma/g)", "cycles", ...
  std::string help;                  // meaning, one line
  Range range;                       // Real and Integer
  std::vector<std::string> choices;  // Choice
  bool restart_may_change = false;   // e.g. run length: may differ between a checkpoint and its restart
};

// One group of parameters with a common option prefix ("" for the scene, "sh_", "md_", "cont_", ...).
class ParamTable {
 public:
  ParamTable(std::string title, std::string prefix) : m_title(std::move(title)), m_prefix(std::move(prefix)) {}

  // Each returns *this so a table reads as one declaration list. `name` is given without the prefix.
  ParamTable& real(std::string_view name, double def, std::string_view unit, std::string_view help,
                   Range range = Range::any());
  ParamTable& integer(std::string_view name, long long def, std::string_view unit, std::string_view help,
                      Range range = Range::any());
  ParamTable& boolean(std::string_view name, bool def, std::string_view help);
  ParamTable& text(std::string_view name, std::string_view def, std::string_view help);
  ParamTable& choice(std::string_view name, std::string_view def, std::vector<std::string> choices,
                     std::string_view help);
  // Marks the last declared parameter as one a restart may change (run length, output cadence).
  ParamTable& restartable();

  const std::string& title() const { return m_title; }
  const std::string& prefix() const { return m_prefix; }
  const std::vector<ParamSpec>& specs() const { return m_specs; }

 private:
  ParamSpec& add(std::string_view name, ParamKind kind, std::string def, std::string_view unit, std::string_view help);
  std::string m_title;
  std::string m_prefix;
  std::vector<ParamSpec> m_specs;
};

// Resolved values, in declaration order. Values are kept as validated text plus a parsed number, so the
// configuration written to a file is exactly what the run used.
class Config {
 public:
  struct Entry {
    ParamSpec spec;
    std::string value;  // canonical text
    double number = 0;  // Real/Integer/Boolean value
    bool set = false;   // given explicitly (scene file or command line)
  };

  double real(std::string_view name) const;
  long long integer(std::string_view name) const;
  bool boolean(std::string_view name) const;
  const std::string& text(std::string_view name) const;  // Text and Choice
  bool was_set(std::string_view name) const;
  bool has(std::string_view name) const;

  // Programmatic override (tests, sweeps, restarts), validated like an option; throws core::Error.
  void set(std::string_view name, std::string_view value);

  const std::vector<Entry>& entries() const { return m_entries; }
  // The whole resolved configuration as YAML, one "name: value  # [unit] meaning" line per parameter,
  // loadable again with -options_file_yaml (flat keys).
  std::string to_yaml() const;
  // Parameters that differ between two configurations and may not differ on restart.
  std::vector<std::string> restart_conflicts(const Config& other) const;

  void add(Entry e);  // used by read_config and by tests

 private:
  const Entry& find(std::string_view name) const;
  Entry& find_mut(std::string_view name);
  std::vector<Entry> m_entries;
  std::map<std::string, std::size_t, std::less<>> m_index;
};

// Parses `text` as a value of `spec` and checks its range/choices; throws core::Error naming the option.
Config::Entry parse_value(const ParamSpec& spec, std::string_view text, bool set);

// Reads all tables from the PETSc options database (call on every rank of `comm`; every rank sees the
// same database, so every rank throws the same error). With -help, prints every option and returns
// with help_requested() true.
Config read_config(MPI_Comm comm, std::span<const ParamTable* const> tables);
bool help_requested();

// Throws core::Error listing every option in the database that nothing used. Options that start with
// one of `foreign_prefixes` (the sections of the other models in a shared scene file, e.g. "md_") are
// skipped and reported by the returned list instead. Call after every PETSc object was set from options.
std::vector<std::string> reject_unknown_options(std::span<const std::string> foreign_prefixes);

// Prefixes of all model sections a scene file may hold (md_, cont_, sh_, fit_).
std::span<const std::string> model_prefixes();

}  // namespace core

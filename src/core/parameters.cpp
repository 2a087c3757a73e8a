#include "core/parameters.hpp"

#include <petscsys.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <sstream>

#include "core/error.hpp"

namespace core {

// ---------------------------------------------------------------------------------------------------
// Range

bool Range::contains(double v) const {
  if (std::isnan(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

static std::string number_text(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  if (v == std::trunc(v) && std::fabs(v) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%.17g", v);
  // Shortest text that round-trips.
  for (int prec = 1; prec <= 17; ++prec) {
    char b2[64];
    std::snprintf(b2, sizeof b2, "%.*g", prec, v);
    if (std::strtod(b2, nullptr) == v) return b2;
  }
  return buf;
}

std::string Range::describe() const {
  return std::string(lo_open ? "(" : "[") + number_text(lo) + ", " + number_text(hi) + (hi_open ? ")" : "]");
}

// ---------------------------------------------------------------------------------------------------
// ParamTable

ParamSpec& ParamTable::add(std::string_view name, ParamKind kind, std::string def, std::string_view unit,
                           std::string_view help) {
  ParamSpec s;
  s.name = m_prefix + std::string(name);
  for (const auto& o : m_specs)
    if (o.name == s.name) throw Error("parameter -" + s.name + " declared twice in table '" + m_title + "'");
  s.kind = kind;
  s.default_value = std::move(def);
  s.unit = unit;
  s.help = help;
  m_specs.push_back(std::move(s));
  return m_specs.back();
}

ParamTable& ParamTable::real(std::string_view name, double def, std::string_view unit, std::string_view help,
                             Range range) {
  add(name, ParamKind::Real, number_text(def), unit, help).range = range;
  if (!range.contains(def)) throw Error("default of -" + m_prefix + std::string(name) + " outside its range");
  return *this;
}

ParamTable& ParamTable::integer(std::string_view name, long long def, std::string_view unit, std::string_view help,
                                Range range) {
  add(name, ParamKind::Integer, std::to_string(def), unit, help).range = range;
  if (!range.contains(static_cast<double>(def)))
    throw Error("default of -" + m_prefix + std::string(name) + " outside its range");
  return *this;
}

ParamTable& ParamTable::boolean(std::string_view name, bool def, std::string_view help) {
  add(name, ParamKind::Boolean, def ? "true" : "false", "1", help);
  return *this;
}

ParamTable& ParamTable::text(std::string_view name, std::string_view def, std::string_view help) {
  add(name, ParamKind::Text, std::string(def), "-", help);
  return *this;
}

ParamTable& ParamTable::choice(std::string_view name, std::string_view def, std::vector<std::string> choices,
                               std::string_view help) {
  if (std::find(choices.begin(), choices.end(), def) == choices.end())
    throw Error("default of -" + m_prefix + std::string(name) + " is not one of its choices");
  add(name, ParamKind::Choice, std::string(def), "-", help).choices = std::move(choices);
  return *this;
}

ParamTable& ParamTable::restartable() {
  if (m_specs.empty()) throw Error("restartable() before any parameter");
  m_specs.back().restart_may_change = true;
  return *this;
}

// ---------------------------------------------------------------------------------------------------
// Parsing

static std::string kind_name(ParamKind k) {
  switch (k) {
    case ParamKind::Real:
      return "a real number";
    case ParamKind::Integer:
      return "an integer";
    case ParamKind::Boolean:
      return "true or false";
    case ParamKind::Text:
      return "text";
    case ParamKind::Choice:
      return "one of the choices";
  }
  return "?";
}

static std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

static std::string trim(std::string_view t) {
  std::size_t a = 0, b = t.size();
  while (a < b && std::isspace(static_cast<unsigned char>(t[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(t[b - 1]))) --b;
  return std::string(t.substr(a, b - a));
}

Config::Entry parse_value(const ParamSpec& spec, std::string_view raw, bool set) {
  Config::Entry e{spec, trim(raw), 0.0, set};
  const std::string& t = e.value;
  auto bad = [&](const std::string& why) {
    return Error("option -" + spec.name + " = '" + t + "': " + why + " (" + spec.help + ", unit " + spec.unit + ")");
  };
  switch (spec.kind) {
    case ParamKind::Real: {
      // Accept the usual spellings, plus "pi" multiples often needed for box sizes: "4*pi", "pi".
      double v = 0;
      std::string s = t;
      double factor = 1;
      if (auto p = s.find("pi"); p != std::string::npos && p + 2 == s.size()) {
        factor = std::numbers::pi;
        s = s.substr(0, p);
        if (!s.empty() && s.back() == '*') s.pop_back();
        if (s.empty()) s = "1";
      }
      auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
      if (ec != std::errc() || ptr != s.data() + s.size() || s.empty()) throw bad("expected " + kind_name(spec.kind));
      v *= factor;
      if (!spec.range.contains(v)) throw bad("outside the valid range " + spec.range.describe());
      e.number = v;
      e.value = number_text(v);
      break;
    }
    case ParamKind::Integer: {
      long long v = 0;
      auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
      if (ec != std::errc() || ptr != t.data() + t.size() || t.empty()) throw bad("expected " + kind_name(spec.kind));
      if (!spec.range.contains(static_cast<double>(v))) throw bad("outside the valid range " + spec.range.describe());
      e.number = static_cast<double>(v);
      e.value = std::to_string(v);
      break;
    }
    case ParamKind::Boolean: {
      std::string l = t;
      std::transform(l.begin(), l.end(), l.begin(), [](unsigned char c) { return std::tolower(c); });
      if (l.empty() || l == "1" || l == "true" || l == "yes" || l == "on")
        e.number = 1;
      else if (l == "0" || l == "false" || l == "no" || l == "off")
        e.number = 0;
      else
        throw bad("expected " + kind_name(spec.kind));
      e.value = e.number != 0 ? "true" : "false";
      break;
    }
    case ParamKind::Text:
      break;
    case ParamKind::Choice:
      if (std::find(spec.choices.begin(), spec.choices.end(), t) == spec.choices.end())
        throw bad("expected one of {" + join(spec.choices, ", ") + "}");
      break;
  }
  return e;
}

// ---------------------------------------------------------------------------------------------------
// Config

void Config::add(Entry e) {
  if (m_index.count(e.spec.name)) throw Error("parameter -" + e.spec.name + " resolved twice");
  m_index.emplace(e.spec.name, m_entries.size());
  m_entries.push_back(std::move(e));
}

const Config::Entry& Config::find(std::string_view name) const {
  auto it = m_index.find(name);
  if (it == m_index.end()) throw Error("internal: parameter -" + std::string(name) + " is not declared", false);
  return m_entries[it->second];
}

Config::Entry& Config::find_mut(std::string_view name) {
  return const_cast<Entry&>(static_cast<const Config*>(this)->find(name));
}

bool Config::has(std::string_view name) const {
  return m_index.count(name) != 0;
}

double Config::real(std::string_view name) const {
  const auto& e = find(name);
  if (e.spec.kind != ParamKind::Real && e.spec.kind != ParamKind::Integer)
    throw Error("internal: -" + e.spec.name + " is not numeric", false);
  return e.number;
}

long long Config::integer(std::string_view name) const {
  const auto& e = find(name);
  if (e.spec.kind != ParamKind::Integer) throw Error("internal: -" + e.spec.name + " is not an integer", false);
  return static_cast<long long>(e.number);
}

bool Config::boolean(std::string_view name) const {
  const auto& e = find(name);
  if (e.spec.kind != ParamKind::Boolean) throw Error("internal: -" + e.spec.name + " is not boolean", false);
  return e.number != 0;
}

const std::string& Config::text(std::string_view name) const {
  return find(name).value;
}

bool Config::was_set(std::string_view name) const {
  return find(name).set;
}

void Config::set(std::string_view name, std::string_view value) {
  auto& e = find_mut(name);
  e = parse_value(e.spec, value, true);
}

std::string Config::to_yaml() const {
  std::ostringstream os;
  for (const auto& e : m_entries) {
    std::string v = e.value;
    if (e.spec.kind == ParamKind::Text || e.spec.kind == ParamKind::Choice) v = "\"" + v + "\"";
    os << e.spec.name << ": " << v << "  # [" << e.spec.unit << "] " << e.spec.help << (e.set ? "" : " (default)")
       << "\n";
  }
  return os.str();
}

std::vector<std::string> Config::restart_conflicts(const Config& other) const {
  std::vector<std::string> out;
  for (const auto& e : m_entries) {
    if (e.spec.restart_may_change || !other.has(e.spec.name)) continue;
    const auto& o = other.find(e.spec.name);
    if (o.value != e.value) out.push_back("-" + e.spec.name + " (" + o.value + " vs " + e.value + ")");
  }
  return out;
}

// ---------------------------------------------------------------------------------------------------
// Reading from the PETSc options database

namespace {

struct RawValue {
  std::string text;
  bool set = false;
};

PetscErrorCode query_table(MPI_Comm comm, const ParamTable& table, std::vector<RawValue>& out) {
  PetscFunctionBeginUser;
  out.assign(table.specs().size(), {});
  PetscOptionsBegin(comm, nullptr, table.title().c_str(), nullptr);
  for (std::size_t i = 0; i < table.specs().size(); ++i) {
    const ParamSpec& s = table.specs()[i];
    std::string help = s.help + " [" + s.unit + "]";
    if (s.kind == ParamKind::Real || s.kind == ParamKind::Integer) help += " in " + s.range.describe();
    if (s.kind == ParamKind::Choice) help += " {" + join(s.choices, ", ") + "}";
    if (s.restart_may_change) help += " (may change on restart)";
    char buf[PETSC_MAX_PATH_LEN];
    PetscBool set = PETSC_FALSE;
    const std::string opt = "-" + s.name;
    PetscCall(PetscOptionsString(opt.c_str(), help.c_str(), nullptr, s.default_value.c_str(), buf, sizeof buf, &set));
    out[i].set = set == PETSC_TRUE;
    out[i].text = out[i].set ? std::string(buf) : s.default_value;
  }
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

}  // namespace

static bool g_help = false;
bool help_requested() {
  return g_help;
}

Config read_config(MPI_Comm comm, std::span<const ParamTable* const> tables) {
  PetscBool help = PETSC_FALSE;
  check_petsc(PetscOptionsHasHelp(nullptr, &help), "PetscOptionsHasHelp");
  g_help = help == PETSC_TRUE;
  Config cfg;
  // Read everything first, then validate, so -help lists every table even when a value is bad.
  std::vector<std::vector<RawValue>> raw(tables.size());
  for (std::size_t t = 0; t < tables.size(); ++t) check_petsc(query_table(comm, *tables[t], raw[t]), "options");
  std::vector<std::string> errors;
  for (std::size_t t = 0; t < tables.size(); ++t)
    for (std::size_t i = 0; i < tables[t]->specs().size(); ++i) {
      try {
        cfg.add(parse_value(tables[t]->specs()[i], raw[t][i].text, raw[t][i].set));
      } catch (const Error& e) {
        errors.push_back(e.what());
      }
    }
  if (!errors.empty() && !g_help) throw Error("invalid options:\n  " + join(errors, "\n  "));
  return cfg;
}

std::span<const std::string> model_prefixes() {
  static const std::vector<std::string> p = {"md_", "cont_", "sh_", "fit_"};
  return p;
}

std::vector<std::string> reject_unknown_options(std::span<const std::string> foreign_prefixes) {
  PetscInt n = 0;
  char** names = nullptr;
  char** values = nullptr;
  check_petsc(PetscOptionsLeftGet(nullptr, &n, &names, &values), "PetscOptionsLeftGet");
  std::vector<std::string> unknown, foreign;
  for (PetscInt i = 0; i < n; ++i) {
    std::string name = names[i];  // without the dash
    // Options PETSc itself reads at PetscFinalize (not yet "used" here) are not unknown.
    static const char* finalize_opts[] = {
        "log_view",     "options_left",           "malloc_dump", "malloc_debug", "memory_view",
        "objects_dump", "check_pointer_intensity"};
    bool petsc_final = false;
    for (const char* f : finalize_opts)
      if (name.rfind(f, 0) == 0) petsc_final = true;
    if (petsc_final) continue;
    bool is_foreign = false;
    for (const auto& p : foreign_prefixes)
      if (name.rfind(p, 0) == 0) is_foreign = true;
    (is_foreign ? foreign : unknown).push_back("-" + name);
  }
  check_petsc(PetscOptionsLeftRestore(nullptr, &n, &names, &values), "PetscOptionsLeftRestore");
  if (!unknown.empty())
    throw Error("unknown option" + std::string(unknown.size() > 1 ? "s: " : ": ") + join(unknown, ", ") +
                " (run with -help for the list of options)");
  return foreign;
}

void check_petsc(int ierr, const char* what) {
  if (ierr != 0) {
    const char* text = nullptr;
    PetscErrorMessage(ierr, &text, nullptr);
    throw Error(std::string("PETSc error in ") + what + ": " + (text ? text : "?"), false);
  }
}

}  // namespace core

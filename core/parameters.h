#pragma once
/// Scene parameters: declared next to the code that uses them, read from a scene file.
///
/// Code that must stay free of deal.II headers (the SPH stage) declares its keys on a
/// ParameterSchema; read_scene() hands the schema to deal.II's ParameterHandler, which parses a
/// .prm file and checks every value against its pattern (range, selection, list shape). A .json
/// scene is read with nlohmann::json and each value set through the same ParameterHandler, so
/// both are validated alike. Errors name the file, the line or key and what was expected.

#include <limits>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace geohazard::core {

/// One declared key.
struct ParameterEntry {
  enum class Type { real, integer, boolean, selection, multiple_selection, text, tuples };
  std::string section;        ///< dotted section path, e.g. "sph.water"
  std::string key;            ///< key inside the section, snake_case
  std::string default_value;  ///< value used when the scene does not set the key
  Type type = Type::real;
  double min = -std::numeric_limits<double>::infinity();  ///< lower bound (real, integer)
  double max = std::numeric_limits<double>::infinity();   ///< upper bound (real, integer)
  std::string options;  ///< "a|b|c" for selections
  int tuple_size = 0;   ///< numbers per tuple for Type::tuples ("x0,y0,x1,y1; ...")
  std::string unit;     ///< SI unit, "-" for dimensionless, "" for non-numeric
  std::string doc;      ///< one-line meaning

  std::string path() const { return section.empty() ? key : section + "." + key; }
  /// Human-readable allowed values, e.g. "[0, 1]" or "water|soil".
  std::string allowed() const;
};

/// The set of keys a scene may contain, collected from every stage and module.
class ParameterSchema {
 public:
  void add_real(const std::string& section, const std::string& key, double default_value,
                double min, double max, const std::string& unit, const std::string& doc);
  void add_integer(const std::string& section, const std::string& key, long default_value,
                   long min, long max, const std::string& doc);
  void add_bool(const std::string& section, const std::string& key, bool default_value,
                const std::string& doc);
  void add_selection(const std::string& section, const std::string& key,
                     const std::string& default_value, const std::string& options,
                     const std::string& doc);
  void add_multiple_selection(const std::string& section, const std::string& key,
                              const std::string& default_value, const std::string& options,
                              const std::string& doc);
  void add_text(const std::string& section, const std::string& key,
                const std::string& default_value, const std::string& doc);
  /// A ';'-separated list of tuples of tuple_size numbers each, separated by ','.
  void add_tuples(const std::string& section, const std::string& key,
                  const std::string& default_value, int tuple_size, const std::string& unit,
                  const std::string& doc);

  /// A family of sections whose names the scene chooses (materials, later bodies): for every
  /// name in the comma list of the text key list_path, a section `prefix.NAME` holding a copy of
  /// the keys of `prefix` named in keys, each defaulting to the value the scene gives that key
  /// in `prefix` (so a block states only what differs). The keys must be declared first.
  void add_named_sections(const std::string& list_path, const std::string& prefix,
                          const std::vector<std::string>& keys);
  struct NamedSections {
    std::string list_path, prefix;
    std::vector<std::string> keys;
  };
  const std::vector<NamedSections>& named_sections() const { return named_; }
  /// Adds a fully formed entry (the named sections of a scene); throws on a duplicate path.
  void add_entry(ParameterEntry entry) { add(std::move(entry)); }

  const std::vector<ParameterEntry>& entries() const { return entries_; }
  const ParameterEntry* find(const std::string& path) const;

 private:
  void add(ParameterEntry entry);
  std::vector<ParameterEntry> entries_;
  std::vector<NamedSections> named_;
};

/// Resolved values of one scene, addressed by dotted path ("sph.water.density").
class Parameters {
 public:
  Parameters() = default;
  Parameters(std::string source_file, std::map<std::string, std::string> values);

  double real(const std::string& path) const;
  long integer(const std::string& path) const;
  bool boolean(const std::string& path) const;
  const std::string& text(const std::string& path) const;
  /// Items of a multiple selection or comma list, trimmed; empty list for an empty value.
  std::vector<std::string> list(const std::string& path) const;
  /// Tuples of numbers of a Type::tuples entry.
  std::vector<std::vector<double>> tuples(const std::string& path) const;
  bool has(const std::string& path) const { return values_.count(path) > 0; }
  /// Replaces a value after validation by the caller (used by verification drivers).
  void set(const std::string& path, const std::string& value) { values_[path] = value; }

  const std::string& source_file() const { return source_file_; }
  const std::map<std::string, std::string>& values() const { return values_; }
  /// The resolved values as a nested JSON object (sections as objects).
  /// The values as JSON nested by section; with keep, only the keys (dotted paths) it accepts.
  std::string to_json(const std::function<bool(const std::string&)>& keep = {}) const;

 private:
  std::string source_file_;
  std::map<std::string, std::string> values_;
};

/// Reads a .prm or .json scene and applies "--set section.key=value" overrides; throws InputError.
/// With named sections (ParameterSchema::add_named_sections) the file is read twice: a first,
/// lenient pass finds the names, the second declares their sections and reads strictly, so an
/// unknown key or section is an error with its line either way.
Parameters read_scene(const ParameterSchema& schema, const std::string& file,
                      const std::vector<std::string>& overrides);

/// Every key with default, allowed range, unit and meaning: format is "prm", "json" or "markdown".
std::string describe_parameters(const ParameterSchema& schema, const std::string& format);

/// Splits "a, b ,c" at the separator and trims each item; an empty string gives an empty list.
std::vector<std::string> split_trimmed(const std::string& text, char separator);

/// Two values of a key are the same setting: equal texts, or numbers equal to round-off
/// (relative 1e-12), so that "0.5" and "5e-1" agree.
bool same_setting(const std::string& a, const std::string& b);

}  // namespace geohazard::core

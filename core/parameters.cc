#include "core/parameters.h"

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"

namespace geohazard::core {

namespace {

std::string number_text(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s << v;
  return s.str();
}

std::unique_ptr<dealii::Patterns::PatternBase> make_pattern(const ParameterEntry& e) {
  using namespace dealii::Patterns;
  const double big = std::numeric_limits<double>::max();
  switch (e.type) {
    case ParameterEntry::Type::real:
      return std::make_unique<Double>(std::isinf(e.min) ? -big : e.min,
                                      std::isinf(e.max) ? big : e.max);
    case ParameterEntry::Type::integer:
      return std::make_unique<Integer>(static_cast<int>(e.min), static_cast<int>(e.max));
    case ParameterEntry::Type::boolean:
      return std::make_unique<Bool>();
    case ParameterEntry::Type::selection:
      return std::make_unique<Selection>(e.options);
    case ParameterEntry::Type::multiple_selection:
      return std::make_unique<List>(Selection(e.options), 0, List::max_int_value, ",");
    case ParameterEntry::Type::text:
      return std::make_unique<Anything>();
    case ParameterEntry::Type::tuples:
      // tuple_size 0: tuples of any length, checked by the reader that knows the dimension.
      return std::make_unique<List>(
          List(Double(-big, big), e.tuple_size > 0 ? e.tuple_size : 1,
               e.tuple_size > 0 ? e.tuple_size : List::max_int_value, ","),
          0, List::max_int_value, ";");
  }
  return std::make_unique<Anything>();
}

std::vector<std::string> section_path(const std::string& section) {
  return section.empty() ? std::vector<std::string>{} : split_trimmed(section, '.');
}

template <typename F>
void in_section(dealii::ParameterHandler& prm, const std::string& section, F&& f) {
  const auto parts = section_path(section);
  for (const auto& p : parts) prm.enter_subsection(p);
  f();
  for (std::size_t i = 0; i < parts.size(); ++i) prm.leave_subsection();
}

std::string deal_message(const dealii::ExceptionBase& e) {
  std::ostringstream s;
  e.print_info(s);
  std::string m = s.str();
  while (!m.empty() && (m.back() == '\n' || m.back() == ' ')) m.pop_back();
  while (!m.empty() && (m.front() == '\n' || m.front() == ' ')) m.erase(m.begin());
  // deal.II wraps long messages over several lines; one line reads better on a terminal.
  for (auto& c : m)
    if (c == '\n') c = ' ';
  std::string compact;
  for (char c : m)
    if (!(c == ' ' && !compact.empty() && compact.back() == ' ')) compact += c;
  return compact;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool declares_section(const ParameterSchema& schema, const std::string& path) {
  for (const auto& e : schema.entries())
    if (e.section == path || e.section.rfind(path + ".", 0) == 0) return true;
  return false;
}

/// Sets every value of a JSON scene object (objects are sections; strings, numbers and booleans
/// are values; {"value": ...} as deal.II writes it is accepted too). The scene is read here and
/// not by ParameterHandler::parse_input_from_json, because deal.II 9.4 "demangles" JSON keys
/// without mangling them first and so turns every key with a '_' (end_time, h_over_dp, ...)
/// into garbage; reading it here also lets every message name the dotted key.
void read_json_object(const ParameterSchema& schema, dealii::ParameterHandler& prm,
                      const nlohmann::json& node, const std::string& section,
                      const std::string& file, bool lenient) {
  for (const auto& [key, item] : node.items()) {
    const std::string path = section.empty() ? key : section + "." + key;
    const ParameterEntry* entry = schema.find(path);
    const nlohmann::json* value = &item;
    if (item.is_object() && entry != nullptr && item.contains("value")) {
      value = &item["value"];
      // The members deal.II writes beside a value (print_parameters in JSON) and nothing else.
      for (const auto& [member, unused] : item.items())
        if (member != "value" && member != "default_value" && member != "documentation" &&
            member != "pattern" && member != "pattern_description" && member != "actual_value")
          throw InputError(file, path, "unknown member '" + member + "' beside its value");
    }
    if (value->is_object() && entry == nullptr) {
      if (!declares_section(schema, path)) {
        if (lenient) continue;
        throw InputError(file, "", "no section '" + path + "' is declared (see print-parameters)");
      }
      read_json_object(schema, prm, *value, path, file, lenient);
      continue;
    }
    if (entry == nullptr) {
      if (lenient) continue;
      if (declares_section(schema, path))
        throw InputError(file, path,
                         std::string("is a section: expected an object of its keys, "
                                     "not a JSON ") +
                             value->type_name());
      throw InputError(file, path, "no such key is declared (see print-parameters)");
    }
    std::string text;
    if (value->is_string())
      text = value->get<std::string>();
    else if (value->is_number() || value->is_boolean())
      text = value->dump();
    else
      throw InputError(file, path, std::string("a JSON ") + value->type_name() +
                                       " cannot be a value; write it as a string of " +
                                       entry->allowed());
    try {
      in_section(prm, entry->section, [&] { prm.set(entry->key, text); });
    } catch (const dealii::ExceptionBase&) {
      throw InputError(file, path, "value '" + text + "' is not allowed, expected " +
                                       entry->allowed());
    }
  }
}

/// A .prm scene's `set` lines, each key once per section, and at least one of them: a key set
/// twice (the later value would win silently), a `set` without '=', a value given to a section
/// (not checked in the lenient pass, whose schema lacks the named sections) and a file that
/// sets nothing are input errors.
void check_prm_lines(const ParameterSchema& schema, const std::string& file, bool lenient) {
  std::ifstream in(file);
  std::vector<std::string> sections;
  std::map<std::string, int> first_line;
  std::string line;
  auto trim = [](const std::string& t) {
    const auto b = t.find_first_not_of(" \t\r");
    if (b == std::string::npos) return std::string();
    return t.substr(b, t.find_last_not_of(" \t\r") - b + 1);
  };
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string text = trim(line.substr(0, line.find('#')));
    const auto word = text.substr(0, text.find_first_of(" \t"));
    if (word == "subsection") {
      sections.push_back(trim(text.substr(word.size())));
    } else if (word == "end") {
      if (!sections.empty()) sections.pop_back();
    } else if (word == "set") {
      const auto eq = text.find('=');
      std::string path;
      for (const auto& section : sections) path += section + ".";
      if (eq == std::string::npos) {
        const std::string rest = trim(text.substr(word.size()));
        throw InputError(file, path + rest.substr(0, rest.find_first_of(" \t")),
                         "line " + std::to_string(number) + " '" + text +
                             "' has no '=': expected set KEY = VALUE");
      }
      path += trim(text.substr(word.size(), eq - word.size()));
      if (!lenient && schema.find(path) == nullptr && declares_section(schema, path))
        throw InputError(file, path,
                         "line " + std::to_string(number) +
                             " gives a value to a section: "
                             "expected subsection " +
                             path.substr(path.rfind('.') + 1) + " ... end with the keys of " +
                             path);
      const auto [it, fresh] = first_line.emplace(path, number);
      if (!fresh)
        throw InputError(file, path,
                         "set twice in one section (line " + std::to_string(it->second) +
                             " and line " + std::to_string(number) + "); keep one");
    }
  }
  if (first_line.empty())
    throw InputError(file, "", "the scene file is empty: it sets no key (see print-parameters)");
}

void read_json_scene(const ParameterSchema& schema, dealii::ParameterHandler& prm,
                     const std::string& file, bool lenient) {
  std::ifstream in(file);
  nlohmann::json root;
  // Every open object's path and keys, to refuse a key given twice in one object (the parser
  // would keep the last value silently).
  struct Open {
    std::string path;
    std::vector<std::string> keys;
  };
  std::vector<Open> open;
  std::string last_key, duplicate;
  using event_t = nlohmann::json::parse_event_t;
  const nlohmann::json::parser_callback_t each = [&](int, event_t event, nlohmann::json& parsed) {
    if (event == event_t::object_start)
      open.push_back({open.empty()               ? std::string()
                      : open.back().path.empty() ? last_key
                                                 : open.back().path + "." + last_key,
                      {}});
    if (event == event_t::object_end && !open.empty()) open.pop_back();
    if (event == event_t::key && !open.empty()) {
      last_key = parsed.get<std::string>();
      auto& seen = open.back().keys;
      if (duplicate.empty() && std::find(seen.begin(), seen.end(), last_key) != seen.end())
        duplicate = open.back().path.empty() ? last_key : open.back().path + "." + last_key;
      seen.push_back(last_key);
    }
    return true;
  };
  try {
    root = nlohmann::json::parse(in, each);
    if (!duplicate.empty())
      throw InputError(file, duplicate, "given twice in one object; keep one");
  } catch (const nlohmann::json::out_of_range& e) {
    // A number the parser cannot hold (1e999): name the key it was the value of.
    const std::string key =
        open.empty() || open.back().path.empty() ? last_key : open.back().path + "." + last_key;
    std::string m = e.what();
    const auto bracket = m.find("] ");
    if (bracket != std::string::npos) m = m.substr(bracket + 2);
    throw InputError(file, key, "its value is out of range: " + m);
  } catch (const nlohmann::json::parse_error& e) {
    // what() reads "[json.exception.parse_error.101] parse error at line 3, column 5: ...".
    std::string m = e.what();
    const auto bracket = m.find("] ");
    if (bracket != std::string::npos) m = m.substr(bracket + 2);
    throw InputError(file, "", "not a valid JSON file: " + m);
  }
  if (!root.is_object())
    throw InputError(file, "", std::string("a JSON scene must be an object of sections, not a ") +
                                   "JSON " + root.type_name());
  if (root.empty())
    throw InputError(file, "", "the scene file is empty: it sets no key (see print-parameters)");
  read_json_object(schema, prm, root, "", file, lenient);
}

}  // namespace

bool same_setting(const std::string& a, const std::string& b) {
  if (a == b) return true;
  char* end_a = nullptr;
  char* end_b = nullptr;
  const double x = std::strtod(a.c_str(), &end_a), y = std::strtod(b.c_str(), &end_b);
  if (end_a == a.c_str() || *end_a != '\0' || end_b == b.c_str() || *end_b != '\0') return false;
  return std::abs(x - y) <= 1e-12 * std::max(std::abs(x), std::abs(y));
}

std::vector<std::string> split_trimmed(const std::string& text, char separator) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(text);
  auto trim = [](std::string s) {
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) return std::string();
    const auto e = s.find_last_not_of(" \t\r\n");
    return s.substr(b, e - b + 1);
  };
  if (trim(text).empty()) return out;
  while (std::getline(in, item, separator)) out.push_back(trim(item));
  if (!text.empty() && text.back() == separator) out.push_back("");
  return out;
}

std::string ParameterEntry::allowed() const {
  switch (type) {
    case Type::real:
    case Type::integer:
      return "[" + number_text(min) + ", " + number_text(max) + "]";
    case Type::boolean:
      return "true|false";
    case Type::selection:
      return options;
    case Type::multiple_selection:
      return "comma list of " + options;
    case Type::text:
      return "text";
    case Type::tuples:
      return tuple_size > 0 ? "';'-separated tuples of " + std::to_string(tuple_size) + " numbers"
                            : "';'-separated tuples of ','-separated numbers";
  }
  return "";
}

void ParameterSchema::add(ParameterEntry entry) {
  if (find(entry.path()) != nullptr)
    throw std::logic_error("parameter declared twice: " + entry.path());
  entries_.push_back(std::move(entry));
}

void ParameterSchema::add_real(const std::string& section, const std::string& key,
                               double default_value, double min, double max,
                               const std::string& unit, const std::string& doc) {
  ParameterEntry e;
  e.section = section;
  e.key = key;
  // The shortest text that reads back to the same double (1.414, not 1.4139999999999999).
  std::string text;
  for (int digits = 6; digits <= 17; ++digits) {
    std::ostringstream s;
    s.precision(digits);
    s << default_value;
    text = s.str();
    if (std::stod(text) == default_value) break;
  }
  e.default_value = text;
  e.type = ParameterEntry::Type::real;
  e.min = min;
  e.max = max;
  e.unit = unit;
  e.doc = doc;
  add(std::move(e));
}

void ParameterSchema::add_integer(const std::string& section, const std::string& key,
                                  long default_value, long min, long max, const std::string& doc) {
  ParameterEntry e;
  e.section = section;
  e.key = key;
  e.default_value = std::to_string(default_value);
  e.type = ParameterEntry::Type::integer;
  e.min = static_cast<double>(min);
  e.max = static_cast<double>(max);
  e.unit = "-";
  e.doc = doc;
  add(std::move(e));
}

void ParameterSchema::add_bool(const std::string& section, const std::string& key,
                               bool default_value, const std::string& doc) {
  ParameterEntry e;
  e.section = section;
  e.key = key;
  e.default_value = default_value ? "true" : "false";
  e.type = ParameterEntry::Type::boolean;
  e.doc = doc;
  add(std::move(e));
}

void ParameterSchema::add_selection(const std::string& section, const std::string& key,
                                    const std::string& default_value, const std::string& options,
                                    const std::string& doc) {
  ParameterEntry e;
  e.section = section;
  e.key = key;
  e.default_value = default_value;
  e.type = ParameterEntry::Type::selection;
  e.options = options;
  e.doc = doc;
  add(std::move(e));
}

void ParameterSchema::add_multiple_selection(const std::string& section, const std::string& key,
                                             const std::string& default_value,
                                             const std::string& options, const std::string& doc) {
  ParameterEntry e;
  e.section = section;
  e.key = key;
  e.default_value = default_value;
  e.type = ParameterEntry::Type::multiple_selection;
  e.options = options;
  e.doc = doc;
  add(std::move(e));
}

void ParameterSchema::add_text(const std::string& section, const std::string& key,
                               const std::string& default_value, const std::string& doc) {
  ParameterEntry e;
  e.section = section;
  e.key = key;
  e.default_value = default_value;
  e.type = ParameterEntry::Type::text;
  e.doc = doc;
  add(std::move(e));
}

void ParameterSchema::add_tuples(const std::string& section, const std::string& key,
                                 const std::string& default_value, int tuple_size,
                                 const std::string& unit, const std::string& doc) {
  ParameterEntry e;
  e.section = section;
  e.key = key;
  e.default_value = default_value;
  e.type = ParameterEntry::Type::tuples;
  e.tuple_size = tuple_size;
  e.unit = unit;
  e.doc = doc;
  add(std::move(e));
}

void ParameterSchema::add_named_sections(const std::string& list_path, const std::string& prefix,
                                         const std::vector<std::string>& keys) {
  const ParameterEntry* list = find(list_path);
  if (list == nullptr || list->type != ParameterEntry::Type::text)
    throw std::logic_error("named sections need a declared text key: " + list_path);
  for (const auto& key : keys)
    if (find(prefix + "." + key) == nullptr)
      throw std::logic_error("named sections copy an undeclared key: " + prefix + "." + key);
  named_.push_back({list_path, prefix, keys});
}

const ParameterEntry* ParameterSchema::find(const std::string& path) const {
  for (const auto& e : entries_)
    if (e.path() == path) return &e;
  return nullptr;
}

Parameters::Parameters(std::string source_file, std::map<std::string, std::string> values)
    : source_file_(std::move(source_file)), values_(std::move(values)) {}

const std::string& Parameters::text(const std::string& path) const {
  const auto it = values_.find(path);
  if (it == values_.end()) throw std::logic_error("parameter not declared: " + path);
  return it->second;
}

double Parameters::real(const std::string& path) const { return std::stod(text(path)); }
long Parameters::integer(const std::string& path) const { return std::stol(text(path)); }
bool Parameters::boolean(const std::string& path) const {
  const auto& v = text(path);
  return v == "true" || v == "yes";
}

std::vector<std::string> Parameters::list(const std::string& path) const {
  return split_trimmed(text(path), ',');
}

std::vector<std::vector<double>> Parameters::tuples(const std::string& path) const {
  std::vector<std::vector<double>> out;
  for (const auto& t : split_trimmed(text(path), ';')) {
    std::vector<double> numbers;
    for (const auto& n : split_trimmed(t, ',')) numbers.push_back(std::stod(n));
    out.push_back(std::move(numbers));
  }
  return out;
}

std::string Parameters::to_json(const std::function<bool(const std::string&)>& keep) const {
  nlohmann::ordered_json root = nlohmann::ordered_json::object();
  for (const auto& [path, value] : values_) {
    if (keep && !keep(path)) continue;
    auto parts = split_trimmed(path, '.');
    nlohmann::ordered_json* node = &root;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) node = &(*node)[parts[i]];
    (*node)[parts.back()] = value;
  }
  return root.dump(2);
}

namespace {
/// One reading of the scene against schema; lenient skips keys and sections it does not declare
/// (the first pass of a schema with named sections, which only looks for their names).
Parameters read_pass(const ParameterSchema& schema, const std::string& file,
                     const std::vector<std::string>& overrides, bool lenient) {
  {
    std::ifstream probe(file);
    if (!probe) throw InputError(file, "", "cannot open the scene file (missing or unreadable)");
  }
  if (!ends_with(file, ".prm") && !ends_with(file, ".json"))
    throw InputError(file, "", "unknown scene file type: expected a .prm or .json file");

  dealii::ParameterHandler prm;
  for (const auto& e : schema.entries()) {
    const std::string doc = e.doc + (e.unit.empty() || e.unit == "-" ? "" : " [" + e.unit + "]");
    in_section(prm, e.section, [&] { prm.declare_entry(e.key, e.default_value, *make_pattern(e), doc); });
  }

  try {
    if (ends_with(file, ".json"))
      read_json_scene(schema, prm, file, lenient);
    else {
      check_prm_lines(schema, file, lenient);
      prm.parse_input(file, "", lenient, false);
    }
  } catch (const InputError&) {
    throw;
  } catch (const dealii::ExceptionBase& e) {
    std::string m = deal_message(e);
    if (m.find(file) == std::string::npos) m = file + ": " + m;
    throw InputError(m);
  } catch (const std::exception& e) {
    throw InputError(file, "", std::string("cannot parse the scene: ") + e.what());
  }

  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos)
      throw InputError("--set " + o + ": expected section.key=value");
    auto trim = [](const std::string& s) {
      const auto parts = split_trimmed(s, '\n');
      return parts.empty() ? std::string() : parts.front();
    };
    const std::string path = trim(o.substr(0, eq));
    const std::string value = trim(o.substr(eq + 1));
    const ParameterEntry* entry = schema.find(path);
    if (entry == nullptr && lenient) continue;
    if (entry == nullptr)
      throw InputError("--set " + o + ": no key '" + path + "' is declared (see print-parameters)");
    try {
      in_section(prm, entry->section, [&] { prm.set(entry->key, value); });
    } catch (const dealii::ExceptionBase&) {
      throw InputError("--set " + o + ": value '" + value + "' is not allowed for '" + path +
                       "', expected " + entry->allowed());
    }
  }

  std::map<std::string, std::string> values;
  for (const auto& e : schema.entries())
    in_section(prm, e.section, [&] { values[e.path()] = prm.get(e.key); });
  return Parameters(file, std::move(values));
}

/// The schema with one section per name the first pass found, each key defaulting to the
/// scene's value of the key it copies.
ParameterSchema expand_named_sections(const ParameterSchema& schema, const Parameters& first) {
  ParameterSchema full = schema;
  for (const auto& family : schema.named_sections()) {
    const auto names = first.list(family.list_path);
    for (std::size_t k = 0; k < names.size(); ++k) {
      const std::string& name = names[k];
      bool word = !name.empty() && std::islower(static_cast<unsigned char>(name[0]));
      for (char c : name)
        word = word && (std::islower(static_cast<unsigned char>(c)) ||
                        std::isdigit(static_cast<unsigned char>(c)) || c == '_');
      if (!word)
        throw InputError(first.source_file(), family.list_path,
                         "name '" + name + "' must start with a lower-case letter and hold only "
                         "lower-case letters, digits and '_' (it names the section " +
                         family.prefix + "." + name + ")");
      for (std::size_t q = 0; q < k; ++q)
        if (names[q] == name)
          throw InputError(first.source_file(), family.list_path,
                           "name '" + name + "' is listed twice");
      const std::string section = family.prefix + "." + name;
      if (schema.find(section) != nullptr || declares_section(schema, section))
        throw InputError(first.source_file(), family.list_path,
                         "name '" + name + "' is already a key or section of " + family.prefix);
      for (const auto& key : family.keys) {
        ParameterEntry e = *schema.find(family.prefix + "." + key);
        e.section = section;
        e.default_value = first.text(family.prefix + "." + key);
        e.doc += " (default: the value of " + family.prefix + "." + key + ")";
        full.add_entry(std::move(e));
      }
    }
  }
  return full;
}
}  // namespace

Parameters read_scene(const ParameterSchema& schema, const std::string& file,
                      const std::vector<std::string>& overrides) {
  if (schema.named_sections().empty()) return read_pass(schema, file, overrides, false);
  const Parameters first = read_pass(schema, file, overrides, true);
  return read_pass(expand_named_sections(schema, first), file, overrides, false);
}

std::string describe_parameters(const ParameterSchema& schema, const std::string& format) {
  std::ostringstream out;
  if (format == "json") {
    nlohmann::ordered_json root = nlohmann::ordered_json::array();
    for (const auto& e : schema.entries())
      root.push_back({{"key", e.path()},
                      {"default", e.default_value},
                      {"allowed", e.allowed()},
                      {"unit", e.unit},
                      {"meaning", e.doc}});
    out << root.dump(2) << '\n';
  } else if (format == "markdown") {
    out << "# Scene reference\n\n"
        << "Generated by `geohazard print-parameters --format markdown`; do not edit by hand.\n"
        << "Scene files are deal.II parameter files (`.prm`: `subsection NAME` ... `set key = "
           "value` ... `end`) or the same structure in `.json`. Every key may also be set on the "
           "command line with `--set section.key=value`.\n";
    auto cell = [](std::string text) {  // a '|' inside a table cell must be escaped
      for (std::size_t k = text.find('|'); k != std::string::npos; k = text.find('|', k + 2))
        text.replace(k, 1, "\\|");
      return text;
    };
    std::string current = "\x01";
    for (const auto& e : schema.entries()) {
      if (e.section != current) {
        current = e.section;
        out << "\n## " << (current.empty() ? "(top level)" : "`" + current + "`") << "\n\n"
            << "| key | default | allowed | unit | meaning |\n|---|---|---|---|---|\n";
      }
      out << "| `" << e.key << "` | `" << e.default_value << "` | " << cell(e.allowed()) << " | "
          << (e.unit.empty() ? "" : e.unit) << " | " << cell(e.doc) << " |\n";
    }
    for (const auto& family : schema.named_sections()) {
      out << "\n## `" << family.prefix << ".NAME`: one section per name in `" << family.list_path
          << "`\n\nEach key defaults to the scene's value of the key of the same name in `"
          << family.prefix << "`.\n\n| key | allowed | unit | meaning |\n|---|---|---|---|\n";
      for (const auto& key : family.keys) {
        const ParameterEntry& e = *schema.find(family.prefix + "." + key);
        out << "| `" << e.key << "` | " << cell(e.allowed()) << " | " << e.unit << " | "
            << cell(e.doc) << " |\n";
      }
    }
  } else {
    std::vector<std::string> open;
    auto close_to = [&](const std::vector<std::string>& target) {
      std::size_t common = 0;
      while (common < open.size() && common < target.size() && open[common] == target[common])
        ++common;
      while (open.size() > common) {
        open.pop_back();
        out << std::string(2 * open.size(), ' ') << "end\n";
      }
      while (open.size() < target.size()) {
        out << std::string(2 * open.size(), ' ') << "subsection " << target[open.size()] << '\n';
        open.push_back(target[open.size()]);
      }
    };
    for (const auto& e : schema.entries()) {
      close_to(section_path(e.section));
      const std::string indent(2 * open.size(), ' ');
      out << indent << "# " << e.doc << " (" << e.allowed()
          << (e.unit.empty() ? "" : ", unit " + e.unit) << ")\n"
          << indent << "set " << e.key << " = " << e.default_value << "\n";
    }
    close_to({});
  }
  return out.str();
}

}  // namespace geohazard::core

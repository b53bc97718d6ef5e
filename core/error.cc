#include "core/error.h"

#include <algorithm>

namespace geohazard::core {

namespace {
std::string compose(const std::string& file, const std::string& key, const std::string& message) {
  std::string out;
  if (!file.empty()) out += file + ": ";
  if (!key.empty()) out += "key '" + key + "': ";
  return out + message;
}
}  // namespace

InputError::InputError(const std::string& file, const std::string& key, const std::string& message)
    : std::runtime_error(compose(file, key, message)) {}

namespace {
/// Line breaks and runs of blanks folded into single spaces, ends trimmed.
std::string fold(const std::string& text) {
  std::string out;
  bool blank = false;
  for (char c : text) {
    const bool space = c == ' ' || c == '\n' || c == '\t' || c == '\r';
    if (space) {
      blank = !out.empty();
      continue;
    }
    if (blank) out += ' ';
    blank = false;
    out += c;
  }
  return out;
}
}  // namespace

std::string one_line_message(const std::string& what) {
  if (what.find("An error occurred in line <") == std::string::npos) return fold(what);
  // deal.II's layout: "... The violated condition was: COND\nAdditional information: INFO\n---".
  const std::string info_tag = "Additional information:", cond_tag = "The violated condition was:";
  const std::string rule = "-----";
  auto block = [&](const std::string& tag) -> std::string {
    const auto at = what.find(tag);
    if (at == std::string::npos) return "";
    const auto begin = at + tag.size();
    auto end = std::string::npos;
    for (const std::string& stop : {rule, info_tag, std::string("Stacktrace:")})
      end = std::min(end, what.find(stop, begin));
    return fold(what.substr(begin, end == std::string::npos ? std::string::npos : end - begin));
  };
  std::string text = block(info_tag);
  if (text.empty()) text = block(cond_tag);
  if (text.empty()) text = "an internal check of the library failed";
  return "deal.II: " + text;
}

}  // namespace geohazard::core

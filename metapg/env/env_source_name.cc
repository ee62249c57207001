#include "metapg/env/env_source_name.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "metapg/core/error.h"

namespace metapg {
namespace {

constexpr std::string_view kPlugin = "plugin:";
constexpr std::string_view kPython = "python:";

std::vector<std::string> Split(std::string_view text, char separator) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t end = text.find(separator, start);
    parts.emplace_back(text.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) return parts;
    start = end + 1;
  }
}

// strtod over the whole text, finite only.
bool ParseNumber(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  value = std::strtod(text.c_str(), &end);
  return errno == 0 && end == text.c_str() + text.size() && std::isfinite(value);
}

bool LooksInteger(const std::string& text) {
  return text.find_first_of(".eEnN") == std::string::npos;
}

EnvKeyword ParseKeyword(const std::string& key, const std::string& text, const std::string& where) {
  EnvKeyword keyword;
  keyword.key = key;
  keyword.text = text;
  const std::vector<std::string> items = Split(text, ',');
  int marked = -1;
  bool all_numbers = true;
  keyword.is_integer = true;
  for (size_t i = 0; i < items.size(); ++i) {
    std::string item = items[i];
    if (!item.empty() && item[0] == '*') {
      if (marked >= 0) throw InputError(where + ": mark one training value with '*', not two");
      marked = static_cast<int>(i);
      item = item.substr(1);
    }
    double value = 0.0;
    if (!ParseNumber(item, value)) {
      all_numbers = false;
      break;
    }
    keyword.values.push_back(value);
    keyword.is_integer = keyword.is_integer && LooksInteger(item);
  }
  if (!all_numbers) {
    if (items.size() > 1 || marked >= 0) {
      throw InputError(where + ": a sweep lists numbers, e.g. " + key + "=0.5,*1,2");
    }
    // a string keyword
    keyword.values.clear();
    keyword.is_integer = false;
    return keyword;
  }
  keyword.is_number = true;
  if (items.size() > 1 && marked < 0) {
    throw InputError(where + ": mark the training value with '*', e.g. " + key + "=0.5,*1,2");
  }
  keyword.train_index = marked < 0 ? 0 : marked;
  return keyword;
}

}  // namespace

bool IsSourceName(std::string_view name) {
  return name.starts_with(kPlugin) || name.starts_with(kPython);
}

EnvSourceName ParseEnvSourceName(std::string_view name) {
  EnvSourceName parsed;
  if (!IsSourceName(name)) return parsed;
  const bool plugin = name.starts_with(kPlugin);
  parsed.kind = plugin ? EnvSourceName::Kind::kPlugin : EnvSourceName::Kind::kPython;
  const std::string quoted = "env '" + std::string(name) + "'";
  std::istringstream tokens{std::string(name.substr(plugin ? kPlugin.size() : kPython.size()))};
  std::string head;
  tokens >> head;
  if (plugin) {
    // PATH[:NAME]: a NAME follows the last ':' after the library's file name.
    const size_t so = head.rfind(".so");
    const size_t colon = head.rfind(':');
    if (colon != std::string::npos && so != std::string::npos && colon > so) {
      parsed.location = head.substr(0, colon);
      parsed.entry = head.substr(colon + 1);
    } else {
      parsed.location = head;
    }
    if (parsed.location.empty()) {
      throw InputError(quoted + ": expected plugin:PATH.so[:NAME]");
    }
  } else {
    const size_t colon = head.rfind(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == head.size()) {
      throw InputError(quoted + ": expected python:MODULE:FACTORY");
    }
    parsed.location = head.substr(0, colon);
    parsed.entry = head.substr(colon + 1);
  }
  std::string token;
  while (tokens >> token) {
    const std::string where = quoted + ": '" + token + "'";
    const size_t eq = token.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == token.size()) {
      throw InputError(where + ": expected KEY=VALUE");
    }
    const std::string key = token.substr(0, eq), value = token.substr(eq + 1);
    for (const EnvKeyword& k : parsed.keywords) {
      if (k.key == key) throw InputError(where + ": '" + key + "' is given twice");
    }
    if (key == "return_bounds") {
      const std::vector<std::string> items = Split(value, ',');
      double lo = 0.0, hi = 0.0;
      if (items.size() != 2 || !ParseNumber(items[0], lo) || !ParseNumber(items[1], hi) ||
          !(lo < hi)) {
        throw InputError(where + ": expected return_bounds=LO,HI with LO < HI");
      }
      parsed.return_bounds = ReturnBounds{.min = lo, .max = hi};
    } else if (key == "episode_length" && !plugin) {
      double steps = 0.0;
      if (!ParseNumber(value, steps) || steps < 1 || steps != std::floor(steps) || steps > 1e9) {
        throw InputError(where + ": expected a whole number of steps >= 1");
      }
      parsed.episode_length = static_cast<int>(steps);
    } else if (key == "terminates" && !plugin) {
      if (value != "0" && value != "1") throw InputError(where + ": expected terminates=0 or 1");
      parsed.can_terminate = value == "1";
    } else if (key == "sys_path" && !plugin) {
      parsed.sys_path = Split(value, ',');
    } else {
      EnvKeyword keyword = ParseKeyword(key, value, where);
      if (plugin && !keyword.is_number) {
        throw InputError(where + ": a plugin's parameters are numbers");
      }
      parsed.keywords.push_back(std::move(keyword));
    }
  }
  return parsed;
}

}  // namespace metapg

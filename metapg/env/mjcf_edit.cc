#include "metapg/env/mjcf_edit.h"

#include <cctype>
#include <cstdio>

#include "metapg/core/error.h"

namespace metapg {

void SetMjcfAttribute(std::string& xml, std::string_view element, std::string_view attribute,
                      std::string_view value, std::string_view child_tag) {
  size_t start = xml.find(element);
  if (start == std::string::npos) {
    throw InternalError("MJCF edit: no element " + std::string(element));
  }
  if (!child_tag.empty()) {
    std::string open_tag = "<";
    open_tag += child_tag;
    start = xml.find(open_tag, start + element.size());
    if (start == std::string::npos) {
      throw InternalError("MJCF edit: no <" + std::string(child_tag) + "> after " +
                          std::string(element));
    }
  }
  const size_t end = xml.find('>', start);
  const std::string key = std::string(attribute) + "=\"";
  size_t at = xml.find(key, start);
  // a match must start a whole attribute name, not end a longer one.
  while (at != std::string::npos && at < end &&
         !std::isspace(static_cast<unsigned char>(xml[at - 1]))) {
    at = xml.find(key, at + 1);
  }
  if (at == std::string::npos || at > end) {
    throw InternalError("MJCF edit: element " + std::string(element) + " has no attribute " +
                        std::string(attribute));
  }
  const size_t value_start = at + key.size();
  const size_t value_end = xml.find('"', value_start);
  xml.replace(value_start, value_end - value_start, value);
}

std::string FormatExact(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.17g", value);
  return buffer;
}

}  // namespace metapg

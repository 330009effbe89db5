#include "hqp_dds/topics.hpp"

#include <cctype>

namespace hqp::dds {

bool valid_namespace(std::string_view ns, std::string* why) {
  auto fail = [why](const char* reason) {
    if (why != nullptr) *why = reason;
    return false;
  };
  if (ns.empty()) return true;
  if (ns.front() == '/' || ns.back() == '/') return fail("leading or trailing '/'");
  char prev = '\0';
  for (char c : ns) {
    if (c == '/' && prev == '/') return fail("empty segment ('//')");
    if (c != '/' && c != '_' && std::isalnum(static_cast<unsigned char>(c)) == 0) {
      return fail("characters other than [A-Za-z0-9_/]");
    }
    prev = c;
  }
  return true;
}

std::string topic_name(std::string_view ns, std::string_view base) {
  std::string name = "rt/";
  if (!ns.empty()) {
    name += ns;
    name += '/';
  }
  name += base;
  return name;
}

}  // namespace hqp::dds

#include "hqp_dds/options.hpp"

#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "hqp_dds/topics.hpp"

#ifndef HQP_DEFAULT_PROFILES_FILE
#error "HQP_DEFAULT_PROFILES_FILE must be defined by the build"
#endif

namespace hqp::dds {
namespace {

int parse_domain(const std::string& s) {
  char* end = nullptr;
  long v = std::strtol(s.c_str(), &end, 10);
  // Fast DDS's UDP port mapping allows domain ids 0..232.
  if (s.empty() || *end != '\0' || v < 0 || v > 232) {
    throw std::invalid_argument("bad DDS domain id '" + s + "' (expected 0..232)");
  }
  return static_cast<int>(v);
}

std::string checked_namespace(const std::string& s) {
  std::string why;
  if (!valid_namespace(s, &why)) throw std::invalid_argument("bad namespace '" + s + "': " + why);
  return s;
}

const char* env(const char* name) {
  const char* v = std::getenv(name);
  return (v != nullptr && v[0] != '\0') ? v : nullptr;
}

}  // namespace

std::string default_profiles_file() { return HQP_DEFAULT_PROFILES_FILE; }

DdsOptions options_from_env() {
  DdsOptions o;
  o.profiles_file = default_profiles_file();
  if (const char* v = env("HQP_DOMAIN_ID")) o.domain_id = parse_domain(v);
  if (const char* v = env("HQP_NAMESPACE")) o.ns = checked_namespace(v);
  if (const char* v = env("HQP_DDS_PROFILES_FILE")) o.profiles_file = v;
  if (const char* v = env("HQP_DDS_PROFILE")) o.participant_profile = v;
  return o;
}

bool parse_dds_flag(int argc, char** argv, int& i, DdsOptions& opts) {
  static const char* const flags[] = {"--domain", "--namespace", "--ns", "--dds-profiles",
                                      "--dds-profile"};
  const std::string arg = argv[i];
  for (const char* flag : flags) {
    const size_t n = std::strlen(flag);
    std::string value;
    if (arg == flag) {
      if (i + 1 >= argc) throw std::invalid_argument(std::string(flag) + " needs a value");
      value = argv[++i];
    } else if (arg.compare(0, n, flag) == 0 && arg.size() > n && arg[n] == '=') {
      value = arg.substr(n + 1);
    } else {
      continue;
    }
    const std::string f = flag;
    if (f == "--domain") opts.domain_id = parse_domain(value);
    else if (f == "--namespace" || f == "--ns") opts.ns = checked_namespace(value);
    else if (f == "--dds-profiles") opts.profiles_file = value;
    else opts.participant_profile = value;
    ++i;
    return true;
  }
  return false;
}

std::vector<std::string> parse_dds_flags(int argc, char** argv, DdsOptions& opts) {
  opts = options_from_env();
  std::vector<std::string> rest;
  int i = 1;
  while (i < argc) {
    if (!parse_dds_flag(argc, argv, i, opts)) rest.emplace_back(argv[i++]);
  }
  return rest;
}

const char* dds_flags_help() {
  return "DDS options (flag > environment > default):\n"
         "  --domain N           DDS domain id 0..232            (HQP_DOMAIN_ID, default 0)\n"
         "  --namespace NS       topic namespace: rt/NS/<topic>  (HQP_NAMESPACE, default none)\n"
         "  --ns NS              same as --namespace\n"
         "  --dds-profiles FILE  Fast DDS XML profile file       (HQP_DDS_PROFILES_FILE,\n"
         "                       default components/config/dds_profiles.xml)\n"
         "  --dds-profile NAME   participant profile in FILE     (HQP_DDS_PROFILE, default\n"
         "                       hqp_local: UDP on 127.0.0.1 (one transport per sample);\n"
         "                       hqp_udp_loopback: the same, named for tshark; hqp_shm_only)\n";
}

}  // namespace hqp::dds

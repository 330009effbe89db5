// DDS settings shared by every hqp-dds process: domain id, topic namespace, profile file.
// Precedence: command-line flag > environment variable > default.
#pragma once

#include <string>
#include <vector>

namespace hqp::dds {

struct DdsOptions {
  int domain_id = 0;                          // --domain N        | HQP_DOMAIN_ID
  std::string ns;                             // --namespace NS    | HQP_NAMESPACE ("" = none)
  std::string profiles_file;                  // --dds-profiles F  | HQP_DDS_PROFILES_FILE
  std::string participant_profile = "hqp_local";  // --dds-profile P | HQP_DDS_PROFILE
};

// components/config/dds_profiles.xml of the source tree this library was built from.
std::string default_profiles_file();

// Defaults overridden by the environment variables above. Throws std::invalid_argument on a bad
// value (non-numeric domain, invalid namespace).
DdsOptions options_from_env();

// If argv[i] is a DDS flag ("--domain 3" or "--domain=3"), stores it in opts, advances i past its
// value and returns true. Throws std::invalid_argument on a missing or bad value.
bool parse_dds_flag(int argc, char** argv, int& i, DdsOptions& opts);

// options_from_env(), then every DDS flag of argv; returns the other arguments (argv[0] excluded).
std::vector<std::string> parse_dds_flags(int argc, char** argv, DdsOptions& opts);

// Help text of the DDS flags, for --help.
const char* dds_flags_help();

}  // namespace hqp::dds

// libFuzzer target: bytes -> parseStackConfig (hqp_solver's stack file). The parser may refuse
// anything, but only with a ConfigError naming the file; any other exception (a JSON library
// error escaping, as "solver": 5 once did) ends the process and is a finding.
#include <cstdint>
#include <string>

#include "hqp_controller/stack_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    hqp::controller::parseStackConfig(text, "fuzz_stack.json");
  } catch (const hqp::controller::ConfigError&) {
  }
  return 0;
}

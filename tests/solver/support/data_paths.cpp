#include "data_paths.hpp"

#include <vector>

#include "hqp/hlsp_json.hpp"

#ifndef HQP_TEST_DATA_DIR_SUPPORT
#define HQP_TEST_DATA_DIR_SUPPORT HQP_TEST_DATA_DIR
#endif
namespace hqp::test {
std::string dataPath(const std::string& relative) { return std::string(HQP_TEST_DATA_DIR_SUPPORT) + "/" + relative; }

bool readOneProblem(const std::string& relative, Problem& problem, std::string& why) {
  std::vector<ProblemEntry> entries;
  if (!readProblemFile(dataPath(relative), entries, why)) return false;
  if (entries.size() != 1) {
    why = relative + ": " + std::to_string(entries.size()) + " problems, expected 1";
    return false;
  }
  if (!entries[0].ok()) {
    why = relative + ": " + entries[0].error->message;
    return false;
  }
  problem = std::move(entries[0].problem);
  return true;
}
}  // namespace hqp::test

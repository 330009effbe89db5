#include "data_paths.hpp"
#ifndef HQP_TEST_DATA_DIR_SUPPORT
#define HQP_TEST_DATA_DIR_SUPPORT HQP_TEST_DATA_DIR
#endif
namespace hqp::test {
std::string dataPath(const std::string& relative) { return std::string(HQP_TEST_DATA_DIR_SUPPORT) + "/" + relative; }
}

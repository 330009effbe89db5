#pragma once
#include <string>
namespace hqp::test {
/// Absolute path of a file under tests/data/ (the repository's own copy of the test data).
std::string dataPath(const std::string& relative);
}

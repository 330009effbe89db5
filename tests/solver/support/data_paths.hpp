#pragma once
#include <string>

#include "hqp/problem.hpp"

namespace hqp::test {
/// Absolute path of a file under tests/data/ (the repository's own copy of the test data).
std::string dataPath(const std::string& relative);
/// Reads the file under tests/data/ that holds exactly one valid problem;
/// false, with the reason in `why`, otherwise.
bool readOneProblem(const std::string& relative, Problem& problem, std::string& why);
}  // namespace hqp::test

// Compares a ConstraintBlock of one-sided rows (J u >= lb, ub = +inf) with the
// rows expected by name: shapes, one row per name, lb and J within tol.
// Expected: a map from row name to a value with members lb and J[c].
#pragma once

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <set>
#include <string>

template <typename Map, typename Block>
void expectBlockRows(const Block& b, const Map& expected, int nv, double tol) {
  ASSERT_EQ(b.rows(), expected.size());
  ASSERT_EQ(b.cols(), static_cast<uint32_t>(nv));
  ASSERT_EQ(b.J().size(), static_cast<size_t>(b.rows()) * b.cols());
  ASSERT_EQ(b.lb().size(), b.rows());
  ASSERT_EQ(b.ub().size(), b.rows());
  ASSERT_EQ(b.row_names().size(), b.rows());
  std::set<std::string> names;
  for (uint32_t r = 0; r < b.rows(); ++r) {
    const std::string& name = b.row_names()[r];
    EXPECT_TRUE(names.insert(name).second) << "duplicate row name " << name;
    const auto it = expected.find(name);
    ASSERT_NE(it, expected.end()) << "unexpected row " << name;
    EXPECT_NEAR(b.lb()[r], it->second.lb, tol) << name;
    EXPECT_EQ(b.ub()[r], std::numeric_limits<double>::infinity()) << name;
    for (uint32_t c = 0; c < b.cols(); ++c)
      EXPECT_NEAR(b.J()[r * b.cols() + c], it->second.J[c], tol) << name << " col " << c;
  }
}

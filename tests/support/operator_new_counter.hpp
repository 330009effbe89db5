// Counts the calls of the global operator new of the test binary that links
// operator_new_counter.cpp (it replaces operator new / delete). For the
// "no allocation once sized" tests of geometry/ and components/ (the solver's
// test counts malloc too: tests/solver/test_no_allocation.cpp).
#pragma once

namespace hqp::test {

/// Calls of operator new since the start of the process (all threads).
long operatorNewCount();

}  // namespace hqp::test

// Heap allocations of the process, counted by hqp-bench's own malloc family
// (alloc_counter.cpp interposes malloc, calloc, realloc, memalign,
// aligned_alloc and posix_memalign and forwards them to glibc's __libc_*
// functions; operator new and Eigen both end in malloc). Read the counter
// before and after a solve to see whether the solve allocated (issue 2 item 9:
// none in a warm-started solve once the problem is sized).
#pragma once

namespace hqp::bench {

/// Allocations since the start of the process (all threads; hqp-bench has one).
long allocationCount();

}  // namespace hqp::bench

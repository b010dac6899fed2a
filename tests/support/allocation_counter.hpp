#pragma once
/// @file
/// Counts heap allocations made while a scope is open, to prove that firmware entry points do
/// not allocate. In normal builds malloc/calloc/realloc/free are replaced (forwarding to glibc's
/// __libc_* functions; libstdc++'s operator new calls malloc, so it is counted too). Under
/// AddressSanitizer, which owns malloc, the sanitizer's allocation hooks are used instead.

#include <cstddef>

namespace airtube::testing {

/// Number of allocations counted so far while counting was on.
std::size_t allocationCount();

/// Counts allocations from construction to destruction (not re-entrant, single thread).
class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  /// Allocations since construction.
  std::size_t count() const;

 private:
  std::size_t start_;
};

}  // namespace airtube::testing

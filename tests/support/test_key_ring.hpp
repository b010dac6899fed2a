#pragma once
// The key ring of the in-process LCM tests: every key derived from the test's master key.
#include "airtube/hil/key_ring.hpp"
#include "test_key.hpp"

namespace airtube::test {

inline const hil::KeyRing& testRing() {
  static const hil::KeyRing ring = hil::KeyRing::fromMaster(testKey());
  return ring;
}

}  // namespace airtube::test

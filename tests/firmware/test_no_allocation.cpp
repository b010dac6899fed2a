// Proves that the firmware's entry points do not touch the heap.
#include <catch2/catch.hpp>

#include "airtube/firmware/model/linear_model.hpp"
#include "airtube/firmware/model/mixer.hpp"
#include "allocation_counter.hpp"

using namespace airtube::model;

TEST_CASE("the allocation counter sees allocations", "[alloc]") {
  airtube::testing::AllocationCounter counter;
  auto* volatile p = new int(3);
  delete p;
  void* volatile q = std::malloc(64);
  std::free(q);
  CHECK(counter.count() == 2);
}

TEMPLATE_TEST_CASE("vehicle model entry points do not allocate", "[alloc][model]", float, double) {
  using S = TestType;
  airtube::testing::AllocationCounter counter;
  const auto params = VehicleParams<S>::withInertia(InertiaSet::kMotorPointMasses);
  const Vector4<S> hover = hoverForces(params);
  const Vector4<S> wrench = forcesToWrench(params, hover);
  const Vector4<S> back = wrenchToForces(params, wrench);
  const auto cont = continuousLinearModel(params);
  const auto euler = discretize(cont, S(0.1), Discretization::kForwardEuler);
  const auto zoh = discretize(cont, S(0.1), Discretization::kZeroOrderHold);
  const std::size_t allocations = counter.count();
  CHECK(allocations == 0);
  CHECK(back.sum() > 0);  // use the results so nothing is optimised away
  CHECK(euler.a.sum() + zoh.b.sum() != 0);
}

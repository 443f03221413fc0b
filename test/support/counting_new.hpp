#pragma once
// A counting replacement of the global operator new, linked into the test executables that prove
// a code path allocates nothing: read the count before and after the path, it must not move.
// (Eigen's own allocations are caught separately with EIGEN_RUNTIME_NO_MALLOC.)

namespace dss::test {

// Calls of the global operator new (plain, array, over-aligned; nothrow forms forward to them)
// since the program started.
long operator_new_calls();

}  // namespace dss::test

#pragma once
// Checked inverse of a symmetric positive semi-definite 3x3 (the normal matrix S^T S), by the
// adjugate: exact to rounding, and with a true 1-norm condition number as a by-product.
#include "core/status.hpp"
#include "core/types.hpp"

namespace dss {

// On success writes inverse and condition (= |A|_1 |A^-1|_1); on failure leaves both untouched.
// Fails (kIllConditioned) when the condition exceeds max_condition or A is numerically of rank <= 1.
Status checked_inverse_3x3(const Mat3& a, double max_condition, Mat3& inverse, double& condition);

}  // namespace dss

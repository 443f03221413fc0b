#pragma once
// Errors are values. "No data yet" is kept apart from failures so that a polled caller can
// tell "try again later" from "something is wrong".
#include <cstdint>

namespace dss {

enum class Status : std::uint8_t {
  kOk = 0,
  kNoData,            // nothing to do yet (not a failure)
  kInvalidInput,      // NaN, Inf, zero or non-unit vectors, out-of-range angles
  kTooFewStars,       // fewer than 3 stars in the batch
  kTooManyStars,      // more than kMaxStars (or frames more than kMaxFrames)
  kIllConditioned,    // coplanar / degenerate star geometry: condition beyond the limit
  kNoConvergence,     // an iterative step did not converge (never expected; reported, not hidden)
};

constexpr const char* to_string(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kNoData: return "no data";
    case Status::kInvalidInput: return "invalid input";
    case Status::kTooFewStars: return "fewer than 3 stars";
    case Status::kTooManyStars: return "too many stars or frames";
    case Status::kIllConditioned: return "ill-conditioned star geometry";
    case Status::kNoConvergence: return "no convergence";
  }
  return "unknown";
}

}  // namespace dss

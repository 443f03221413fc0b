#pragma once
// Time scales for the astronomy: UTC (POSIX microseconds, with an explicit flag for the
// inserted leap second 23:59:60), TAI from a leap-second table, TT = TAI + 32.184 s and
// UT1 = UTC + dut1. Julian dates are kept in two parts so that no precision is lost
// (jd1 carries the whole days, jd2 the fraction: ~20 ps resolution instead of ~40 us).
#include <cstdint>
#include <span>

#include "core/status.hpp"

namespace dss::astro {

inline constexpr double kJulianDateJ2000 = 2451545.0;    // 2000-01-01T12:00:00 TT
inline constexpr double kJulianDateUnixEpoch = 2440587.5;  // 1970-01-01T00:00:00
inline constexpr double kSecondsPerDay = 86400.0;
inline constexpr double kDaysPerJulianYear = 365.25;
inline constexpr double kDaysPerJulianCentury = 36525.0;
inline constexpr double kTtMinusTaiS = 32.184;

// Two-part Julian date: the date is jd1 + jd2 (days). Functions here keep jd1 at a whole or
// half day and |jd2| < 1.5, which is also what ERFA calls expect.
struct JulianDate {
  double jd1 = kJulianDateJ2000;
  double jd2 = 0.0;
  // Days since J2000.0 (on the same time scale), with full precision.
  double days_since_j2000() const { return (jd1 - kJulianDateJ2000) + jd2; }
  double centuries_since_j2000() const { return days_since_j2000() / kDaysPerJulianCentury; }
  // A copy moved by dt seconds (stays normalised).
  JulianDate plus_seconds(double dt_s) const;
};

// A UTC instant. t_utc_us is POSIX (microseconds since 1970-01-01T00:00:00Z, every day 86400 s),
// so a leap second repeats the second before it; leap_second = true marks the instant as
// inside 23:59:60 (t_utc_us then holds the value of 23:59:59.xxx of that day).
struct UtcTime {
  std::int64_t t_utc_us = 0;
  bool leap_second = false;
};

// One step of the leap-second table: from POSIX second `utc_s` (a UTC midnight) on,
// TAI - UTC = tai_minus_utc_s.
struct LeapSecondEntry {
  std::int64_t utc_s = 0;
  std::int32_t tai_minus_utc_s = 0;
};

// A fixed-capacity leap-second table (no heap). The built-in one runs from 1972-01-01
// (10 s) to the latest step announced by the IERS (2017-01-01, 37 s).
class LeapSecondTable {
 public:
  static constexpr int kCapacity = 64;

  constexpr LeapSecondTable() = default;
  // Unchecked: for compile-time tables (assign() checks).
  constexpr LeapSecondTable(std::span<const LeapSecondEntry> entries, std::int64_t expires_utc_s)
      : size_(static_cast<int>(entries.size())), expires_utc_s_(expires_utc_s) {
    for (std::size_t i = 0; i < entries.size() && i < static_cast<std::size_t>(kCapacity); ++i) {
      entries_[i] = entries[i];
    }
  }

  // The table compiled into the library.
  static const LeapSecondTable& builtin();

  // Replaces the content. Entries must be strictly increasing in time, each step +-1 s from
  // 1972 on; on failure the table is left untouched.
  Status assign(std::span<const LeapSecondEntry> entries, std::int64_t expires_utc_s);

  // TAI - UTC (s) in effect at POSIX second t_utc_s. kInvalidInput before 1972-01-01.
  Status tai_minus_utc_s(std::int64_t t_utc_s, std::int32_t& out) const;

  // True when a leap second is inserted at the end of the UTC day that contains t_utc_s.
  bool leap_second_at_end_of_day(std::int64_t t_utc_s) const;

  int size() const { return size_; }
  const LeapSecondEntry& entry(int i) const { return entries_[i]; }
  // POSIX second after which the table is no longer known to be complete (0 = unknown).
  std::int64_t expires_utc_s() const { return expires_utc_s_; }

 private:
  LeapSecondEntry entries_[kCapacity] = {};
  int size_ = 0;
  std::int64_t expires_utc_s_ = 0;
};

// UTC -> TAI / TT / UT1 as two-part Julian dates. A UtcTime flagged leap_second must fall in
// a day that ends with a leap second (else kInvalidInput). Outputs untouched on failure.
Status utc_to_tai(const UtcTime& utc, JulianDate& tai,
                  const LeapSecondTable& table = LeapSecondTable::builtin());
Status utc_to_tt(const UtcTime& utc, JulianDate& tt,
                 const LeapSecondTable& table = LeapSecondTable::builtin());
// UT1 = UTC + dut1, continuous across a leap second (dut1 is the value for the UTC day).
Status utc_to_ut1(const UtcTime& utc, double dut1_s, JulianDate& ut1,
                  const LeapSecondTable& table = LeapSecondTable::builtin());

// Convenience forms for plain POSIX microseconds (never inside a leap second).
Status utc_us_to_tai(std::int64_t t_utc_us, JulianDate& tai);
Status utc_us_to_tt(std::int64_t t_utc_us, JulianDate& tt);
Status utc_us_to_ut1(std::int64_t t_utc_us, double dut1_s, JulianDate& ut1);

// TAI -> UTC (the inverse of utc_to_tai, including instants inside a leap second).
Status tai_to_utc(const JulianDate& tai, UtcTime& utc,
                  const LeapSecondTable& table = LeapSecondTable::builtin());

inline JulianDate tai_to_tt(const JulianDate& tai) { return tai.plus_seconds(kTtMinusTaiS); }
inline JulianDate tt_to_tai(const JulianDate& tt) { return tt.plus_seconds(-kTtMinusTaiS); }

// TDB - TT (s), the largest periodic term (1.657 ms annual) plus the next four: good to
// ~10 us, far below what any quantity here needs (TDB enters only through slow ephemerides).
double tdb_minus_tt_s(const JulianDate& tt);

// Seconds of SI time elapsed from utc_a to utc_b (leap seconds counted).
Status utc_elapsed_s(const UtcTime& utc_a, const UtcTime& utc_b, double& dt_s,
                     const LeapSecondTable& table = LeapSecondTable::builtin());

// The instant dt_s seconds of SI time after utc (may land inside a leap second).
Status utc_plus_seconds(const UtcTime& utc, double dt_s, UtcTime& out,
                        const LeapSecondTable& table = LeapSecondTable::builtin());

}  // namespace dss::astro

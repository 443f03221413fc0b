#include "astro/time_scales.hpp"

#include <cmath>

namespace dss::astro {

namespace {

constexpr std::int64_t kUsPerS = 1000000;
constexpr std::int64_t kUsPerDay = 86400LL * kUsPerS;

// Days from 1970-01-01 to a proleptic Gregorian date (Howard Hinnant's algorithm).
constexpr std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

constexpr std::int64_t midnight_s(int y, unsigned m) { return days_from_civil(y, m, 1) * 86400; }

// IERS Bulletin C: every step of TAI - UTC since the start of the integer-second era.
constexpr LeapSecondEntry kBuiltin[] = {
    {midnight_s(1972, 1), 10}, {midnight_s(1972, 7), 11}, {midnight_s(1973, 1), 12},
    {midnight_s(1974, 1), 13}, {midnight_s(1975, 1), 14}, {midnight_s(1976, 1), 15},
    {midnight_s(1977, 1), 16}, {midnight_s(1978, 1), 17}, {midnight_s(1979, 1), 18},
    {midnight_s(1980, 1), 19}, {midnight_s(1981, 7), 20}, {midnight_s(1982, 7), 21},
    {midnight_s(1983, 7), 22}, {midnight_s(1985, 7), 23}, {midnight_s(1988, 1), 24},
    {midnight_s(1990, 1), 25}, {midnight_s(1991, 1), 26}, {midnight_s(1992, 7), 27},
    {midnight_s(1993, 7), 28}, {midnight_s(1994, 7), 29}, {midnight_s(1996, 1), 30},
    {midnight_s(1997, 7), 31}, {midnight_s(1999, 1), 32}, {midnight_s(2006, 1), 33},
    {midnight_s(2009, 1), 34}, {midnight_s(2012, 7), 35}, {midnight_s(2015, 7), 36},
    {midnight_s(2017, 1), 37},
};
// Bulletin C 69 (tzdata 2025b): no leap second before 2026-06-28.
constexpr std::int64_t kBuiltinExpiresUtcS = 3991593600LL - 2208988800LL;

std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  std::int64_t q = a / b;
  if ((a % b != 0) && ((a < 0) != (b < 0))) --q;
  return q;
}

// Julian date of a count of microseconds on a uniform scale whose zero is 1970-01-01T00:00:00.
JulianDate jd_from_us(std::int64_t us) {
  const std::int64_t days = floor_div(us, kUsPerDay);
  const std::int64_t rem = us - days * kUsPerDay;
  JulianDate jd;
  jd.jd1 = kJulianDateUnixEpoch + static_cast<double>(days);
  jd.jd2 = static_cast<double>(rem) / static_cast<double>(kUsPerDay);
  return jd;
}

// The inverse, rounded to the microsecond.
std::int64_t us_from_jd(const JulianDate& jd) {
  const double d1 = jd.jd1 - kJulianDateUnixEpoch;
  const double whole1 = std::floor(d1);
  const double frac = (d1 - whole1) + jd.jd2;
  const double whole2 = std::floor(frac);
  const std::int64_t days = static_cast<std::int64_t>(whole1) + static_cast<std::int64_t>(whole2);
  const double f = frac - whole2;
  return days * kUsPerDay + static_cast<std::int64_t>(std::llround(f * static_cast<double>(kUsPerDay)));
}

}  // namespace

JulianDate JulianDate::plus_seconds(double dt_s) const {
  JulianDate out = *this;
  out.jd2 += dt_s / kSecondsPerDay;
  const double whole = std::floor(out.jd2);
  out.jd1 += whole;
  out.jd2 -= whole;
  return out;
}

namespace {
constexpr LeapSecondTable kBuiltinTable(kBuiltin, kBuiltinExpiresUtcS);
}  // namespace

const LeapSecondTable& LeapSecondTable::builtin() { return kBuiltinTable; }

Status LeapSecondTable::assign(std::span<const LeapSecondEntry> entries,
                               std::int64_t expires_utc_s) {
  if (entries.empty() || entries.size() > static_cast<std::size_t>(kCapacity)) {
    return Status::kInvalidInput;
  }
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (entries[i].utc_s % 86400 != 0) return Status::kInvalidInput;
    if (i > 0) {
      if (entries[i].utc_s <= entries[i - 1].utc_s) return Status::kInvalidInput;
      const std::int32_t step = entries[i].tai_minus_utc_s - entries[i - 1].tai_minus_utc_s;
      if (step != 1 && step != -1) return Status::kInvalidInput;
    }
  }
  for (std::size_t i = 0; i < entries.size(); ++i) entries_[i] = entries[i];
  size_ = static_cast<int>(entries.size());
  expires_utc_s_ = expires_utc_s;
  return Status::kOk;
}

Status LeapSecondTable::tai_minus_utc_s(std::int64_t t_utc_s, std::int32_t& out) const {
  if (size_ == 0 || t_utc_s < entries_[0].utc_s) return Status::kInvalidInput;
  int k = size_ - 1;
  while (entries_[k].utc_s > t_utc_s) --k;
  out = entries_[k].tai_minus_utc_s;
  return Status::kOk;
}

bool LeapSecondTable::leap_second_at_end_of_day(std::int64_t t_utc_s) const {
  const std::int64_t next_midnight = (floor_div(t_utc_s, 86400) + 1) * 86400;
  for (int k = 1; k < size_; ++k) {
    if (entries_[k].utc_s == next_midnight) {
      return entries_[k].tai_minus_utc_s > entries_[k - 1].tai_minus_utc_s;
    }
  }
  return false;
}

namespace {

// TAI as microseconds on the POSIX-aligned uniform scale, and TAI - UTC of the UTC day.
Status tai_us_from_utc(const UtcTime& utc, const LeapSecondTable& table, std::int64_t& tai_us,
                       std::int32_t& dat_day) {
  const std::int64_t t_s = floor_div(utc.t_utc_us, kUsPerS);
  std::int32_t dat = 0;
  const Status st = table.tai_minus_utc_s(t_s, dat);
  if (st != Status::kOk) return st;
  std::int64_t extra = 0;
  if (utc.leap_second) {
    // Only the last second of a day that ends with an inserted leap second.
    if (floor_div(t_s + 1, 86400) * 86400 != t_s + 1 || !table.leap_second_at_end_of_day(t_s)) {
      return Status::kInvalidInput;
    }
    extra = kUsPerS;
  }
  tai_us = utc.t_utc_us + static_cast<std::int64_t>(dat) * kUsPerS + extra;
  dat_day = dat;
  return Status::kOk;
}

}  // namespace

Status utc_to_tai(const UtcTime& utc, JulianDate& tai, const LeapSecondTable& table) {
  std::int64_t tai_us = 0;
  std::int32_t dat = 0;
  const Status st = tai_us_from_utc(utc, table, tai_us, dat);
  if (st != Status::kOk) return st;
  tai = jd_from_us(tai_us);
  return Status::kOk;
}

Status utc_to_tt(const UtcTime& utc, JulianDate& tt, const LeapSecondTable& table) {
  JulianDate tai;
  const Status st = utc_to_tai(utc, tai, table);
  if (st != Status::kOk) return st;
  tt = tai_to_tt(tai);
  return Status::kOk;
}

Status utc_to_ut1(const UtcTime& utc, double dut1_s, JulianDate& ut1,
                  const LeapSecondTable& table) {
  if (!std::isfinite(dut1_s) || std::fabs(dut1_s) > 1.0) return Status::kInvalidInput;
  std::int64_t tai_us = 0;
  std::int32_t dat = 0;
  const Status st = tai_us_from_utc(utc, table, tai_us, dat);
  if (st != Status::kOk) return st;
  // UT1 = TAI - (TAI - UTC of the day) + dut1: inside 23:59:60 UT1 runs on (as ERFA utcut1).
  ut1 = jd_from_us(tai_us - static_cast<std::int64_t>(dat) * kUsPerS).plus_seconds(dut1_s);
  return Status::kOk;
}

Status utc_us_to_tai(std::int64_t t_utc_us, JulianDate& tai) {
  return utc_to_tai(UtcTime{t_utc_us, false}, tai);
}
Status utc_us_to_tt(std::int64_t t_utc_us, JulianDate& tt) {
  return utc_to_tt(UtcTime{t_utc_us, false}, tt);
}
Status utc_us_to_ut1(std::int64_t t_utc_us, double dut1_s, JulianDate& ut1) {
  return utc_to_ut1(UtcTime{t_utc_us, false}, dut1_s, ut1);
}

Status tai_to_utc(const JulianDate& tai, UtcTime& utc, const LeapSecondTable& table) {
  if (!std::isfinite(tai.jd1) || !std::isfinite(tai.jd2)) return Status::kInvalidInput;
  const std::int64_t tai_us = us_from_jd(tai);
  const int n = table.size();
  if (n == 0) return Status::kInvalidInput;
  auto start_us = [&](int k) {  // TAI at which step k takes effect
    const LeapSecondEntry& e = table.entry(k);
    return (e.utc_s + e.tai_minus_utc_s) * kUsPerS;
  };
  if (tai_us < start_us(0)) return Status::kInvalidInput;
  int k = n - 1;
  while (start_us(k) > tai_us) --k;
  const std::int32_t dat = table.entry(k).tai_minus_utc_s;
  if (k + 1 < n) {
    const LeapSecondEntry& next = table.entry(k + 1);
    // Inside the inserted second 23:59:60 just before step k+1.
    if (next.tai_minus_utc_s > dat && tai_us >= (next.utc_s + dat) * kUsPerS) {
      utc.t_utc_us = tai_us - static_cast<std::int64_t>(dat) * kUsPerS - kUsPerS;
      utc.leap_second = true;
      return Status::kOk;
    }
  }
  utc.t_utc_us = tai_us - static_cast<std::int64_t>(dat) * kUsPerS;
  utc.leap_second = false;
  return Status::kOk;
}

double tdb_minus_tt_s(const JulianDate& tt) {
  const double t = tt.centuries_since_j2000();
  return 0.001657 * std::sin(628.3076 * t + 6.2401) + 0.000022 * std::sin(575.3385 * t + 4.2970) +
         0.000014 * std::sin(1256.6152 * t + 6.1969) + 0.000005 * std::sin(606.9777 * t + 4.0212) +
         0.000005 * std::sin(52.9691 * t + 0.4444) + 0.000002 * std::sin(21.3299 * t + 5.5431) +
         0.000010 * t * std::sin(628.3076 * t + 4.2490);
}

Status utc_elapsed_s(const UtcTime& a, const UtcTime& b, double& dt_s,
                     const LeapSecondTable& table) {
  std::int64_t ta = 0, tb = 0;
  std::int32_t da = 0, db = 0;
  Status st = tai_us_from_utc(a, table, ta, da);
  if (st != Status::kOk) return st;
  st = tai_us_from_utc(b, table, tb, db);
  if (st != Status::kOk) return st;
  dt_s = static_cast<double>(tb - ta) * 1e-6;
  return Status::kOk;
}

Status utc_plus_seconds(const UtcTime& utc, double dt_s, UtcTime& out,
                        const LeapSecondTable& table) {
  if (!std::isfinite(dt_s)) return Status::kInvalidInput;
  std::int64_t tai_us = 0;
  std::int32_t dat = 0;
  const Status st = tai_us_from_utc(utc, table, tai_us, dat);
  if (st != Status::kOk) return st;
  const std::int64_t moved = tai_us + static_cast<std::int64_t>(std::llround(dt_s * 1e6));
  return tai_to_utc(jd_from_us(moved), out, table);
}

}  // namespace dss::astro

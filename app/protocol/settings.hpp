#pragma once
// Everything the host can set on the firmware and the firmware keeps across power cycles
// (time excepted). One field list with its valid range drives three things: the byte layout of
// the commands that carry a group, the SETTINGS read-back message, and the stored record; so a
// range is written once and every path that accepts a value checks it.
#include <cmath>
#include <cstdint>

#include "core/defaults.hpp"
#include "protocol/byte_io.hpp"

namespace dss::protocol {

// docs/file-formats.md "calibration": Table 1's 14 parameters and the reference temperature.
struct CalibrationSettings {
  double r_x_rad[3] = {0, 0, 0};
  double r_y_rad[3] = {0, 0, 0};
  double dt_s = 0.0;
  double dphi_rad = 0.0;
  double scale[2] = {1.0, 1.0};
  double k_scale_per_c[2] = {0.0, 0.0};
  double k_zero_rad_per_c[2] = {0.0, 0.0};
  double t_cal_c = 20.0;
};

struct EopSettings {
  double dut1_s = 0.0;
  double xp_arcsec = 0.0;
  double yp_arcsec = 0.0;
  double dx_mas = 0.0;
  double dy_mas = 0.0;
};

enum class RefractionModel : std::uint8_t { kRefco = 0, kBennett = 1 };

struct AtmosphereSettings {
  double pressure_hpa = 0.0;  // 0: no atmosphere, no refraction
  double temp_c = 10.0;
  double rh = 0.0;
  double wavelength_um = 0.55;
  std::uint8_t refraction_model = 0;  // RefractionModel
};

struct NoiseSettings {
  double sigma_star_arcsec = defaults::kSigmaStarArcsec;
  double sigma_incl_arcsec = defaults::kSigmaInclArcsec;
};

struct MountSettings {
  double c_sa[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major, maps F_A vectors into F_S
};

struct DeflectionSettings {
  double xi_arcsec = 0.0;
  double eta_arcsec = 0.0;
};

enum class Pooling : std::uint8_t { kBlock = 0, kSliding = 1 };
enum class SolverKind : std::uint8_t { kLinear = 0, kUnitNorm = 1 };
enum class MotionPolicy : std::uint8_t { kFlag = 0, kHold = 1 };

// The most frames one fix may pool: the fix engine's pool (kMaxFrames, lib/core/types.hpp, checked
// against this in fix_engine.hpp).
inline constexpr std::uint8_t kMaxFramesPerFix = 16;

struct BatchSettings {
  std::uint8_t frames_per_fix = 1;  // N frames pooled into one fix (1: every frame its own fix)
  std::uint8_t pooling = 0;         // Pooling: disjoint blocks of N, or a sliding window of N
  std::uint8_t solver = 0;          // SolverKind
  std::uint8_t motion_policy = 0;   // MotionPolicy: flag (bit 5) or hold fixes while moving
};

struct LimitSettings {
  std::uint32_t max_pair_gap_us = 250000;   // tracker/inclinometer gap beyond which: stale
  // Retired: the chi-square test and exclusion of IntegritySettings replaced the k-sigma star
  // rejection. The field keeps its place, range and SET_LIMITS index so that stored records and
  // older hosts read and write as before; nothing in the fix path reads it.
  double retired_outlier_k_sigma = 4.0;
  double motion_incl_sigma_arcsec = 30.0;   // inclinometer std over the window: moving above
  double motion_rate_deg_s = 0.05;          // tracker attitude rate: moving above
  std::uint32_t settle_ms = 2000;           // quiet time after motion before fixes count again
};

// NMEA 0183 output on its own UART (docs/nmea.md).
struct NmeaSettings {
  std::uint8_t enabled = 0;                  // 1: sentences follow every `every_nth` FIX
  std::uint8_t talker[2] = {'G', 'P'};       // talker id, two letters A-Z
  std::uint8_t sentences = 0x0F;             // bit 0 GGA, 1 GST, 2 RMC, 3 ZDA
  std::uint8_t every_nth = 1;                // sentences for every n-th FIX frame
};

// docs/integrity.md: the chi-square test, exclusion, protection level, the systematic floor and
// the inclinometer checks.
struct IntegritySettings {
  double p_false_alarm = 1e-3;
  double integrity_risk = 1e-7;
  double p_fault_per_star = 1e-3;
  std::uint8_t max_excluded = 2;
  double sigma_floor_arcsec = 0.0;     // common to every frame of one orientation
  double incl_temp_min_c = -40.0;      // the calibrated temperature range
  double incl_temp_max_c = 85.0;
  std::uint8_t incl_frozen_frames = 0; // identical readings in a row that mean frozen (0: off)
};

// docs/bodies.md: the body the sextant stands on and the observer's height above its reference
// surface (diurnal aberration everywhere, and the planetocentric latitude on Mars).
enum class BodyCode : std::uint8_t { kEarth = 0, kMars = 1, kMoon = 2 };  // = astro::BodyId
inline constexpr std::uint8_t kBodyCodeMax = 2;
// The heights a site can have: the Hellas floor (-8.2 km) to the Olympus Mons summit (21.9 km)
// with margin; on the Earth and the Moon the same range holds every surface site.
inline constexpr double kMinBodyHeightM = -12000.0;
inline constexpr double kMaxBodyHeightM = 30000.0;

struct BodySettings {
  std::uint8_t body = 0;  // BodyCode
  double height_m = 0.0;
};

// The calibration's covariance P_c (docs/calibration.md, "Calibration uncertainty in fixes") as
// its lower-triangular factor L, P_c = L L^T, in the 14 parameters' order of CalibrationSettings:
// whatever the rounding to float, L L^T is positive semi-definite, so the firmware checks ranges
// only. Packed row by row: entry (i, j), j <= i, at i (i + 1) / 2 + j. Not part of the SETTINGS
// record: its own record and messages (PROTOCOL.md, 0x1D and 0x08).
inline constexpr int kCovParams = 14;
inline constexpr int kCovFactorEntries = kCovParams * (kCovParams + 1) / 2;  // 105
constexpr int cov_factor_index(int row, int col) { return row * (row + 1) / 2 + col; }

struct CalibrationCovSettings {
  std::uint8_t present = 0;  // 0: fixes count sensor noise only (then every entry is 0)
  float factor[kCovFactorEntries] = {};
};

struct Settings {
  CalibrationSettings calibration;
  std::uint8_t calibration_set = 0;  // 0 until a calibration is accepted (FIX flag bit 2)
  EopSettings eop;
  AtmosphereSettings atmosphere;
  NoiseSettings noise;
  MountSettings mount;
  DeflectionSettings deflection;
  BatchSettings batch;
  LimitSettings limits;
  NmeaSettings nmea;  // layout 2
  IntegritySettings integrity;  // layout 3
  BodySettings body;  // layout 4
  // Not in visit_fields(Settings): stored and sent beside the record (settings_store.hpp).
  CalibrationCovSettings calibration_cov;
};

// Field lists. V provides f64(double&, lo, hi), u8(std::uint8_t&, lo, hi) and
// u32(std::uint32_t&, lo, hi) (and f32(float&, lo, hi) for the covariance factor); the ranges
// are inclusive.
template <class V>
constexpr void visit_fields(CalibrationSettings& c, V& v) {
  for (double& r : c.r_x_rad) v.f64(r, -0.2, 0.2);
  for (double& r : c.r_y_rad) v.f64(r, -0.2, 0.2);
  v.f64(c.dt_s, -60.0, 60.0);
  v.f64(c.dphi_rad, -0.01, 0.01);
  for (double& s : c.scale) v.f64(s, 0.5, 1.5);
  for (double& k : c.k_scale_per_c) v.f64(k, -0.01, 0.01);
  for (double& k : c.k_zero_rad_per_c) v.f64(k, -1e-3, 1e-3);
  v.f64(c.t_cal_c, -60.0, 85.0);
}
template <class V>
constexpr void visit_fields(EopSettings& e, V& v) {
  v.f64(e.dut1_s, -0.9, 0.9);  // IERS keeps |UT1 - UTC| < 0.9 s
  v.f64(e.xp_arcsec, -1.0, 1.0);
  v.f64(e.yp_arcsec, -1.0, 1.0);
  v.f64(e.dx_mas, -10.0, 10.0);
  v.f64(e.dy_mas, -10.0, 10.0);
}
template <class V>
constexpr void visit_fields(AtmosphereSettings& a, V& v) {
  v.f64(a.pressure_hpa, 0.0, 1200.0);
  v.f64(a.temp_c, -100.0, 60.0);
  v.f64(a.rh, 0.0, 1.0);
  v.f64(a.wavelength_um, 0.3, 2.0);
  v.u8(a.refraction_model, 0, 1);
}
template <class V>
constexpr void visit_fields(NoiseSettings& n, V& v) {
  v.f64(n.sigma_star_arcsec, 0.01, 600.0);
  v.f64(n.sigma_incl_arcsec, 0.01, 600.0);
}
template <class V>
constexpr void visit_fields(MountSettings& m, V& v) {
  for (double& c : m.c_sa) v.f64(c, -1.0, 1.0);
}
template <class V>
constexpr void visit_fields(DeflectionSettings& d, V& v) {
  // 1 deg: Mars's gravity field leans up to about 1100" from the ellipsoid normal on the
  // Olympus Mons flank (docs/gravity.md); the Earth's stays within 120".
  v.f64(d.xi_arcsec, -3600.0, 3600.0);
  v.f64(d.eta_arcsec, -3600.0, 3600.0);
}
template <class V>
constexpr void visit_fields(BatchSettings& b, V& v) {
  v.u8(b.frames_per_fix, 1, kMaxFramesPerFix);
  v.u8(b.pooling, 0, 1);
  v.u8(b.solver, 0, 1);
  v.u8(b.motion_policy, 0, 1);
}
template <class V>
constexpr void visit_fields(LimitSettings& l, V& v) {
  v.u32(l.max_pair_gap_us, 1000, 2000000);
  v.f64(l.retired_outlier_k_sigma, 2.0, 20.0);
  v.f64(l.motion_incl_sigma_arcsec, 0.1, 3600.0);
  v.f64(l.motion_rate_deg_s, 0.001, 90.0);
  v.u32(l.settle_ms, 0, 60000);
}
template <class V>
constexpr void visit_fields(NmeaSettings& n, V& v) {
  v.u8(n.enabled, 0, 1);
  for (std::uint8_t& c : n.talker) v.u8(c, 'A', 'Z');
  v.u8(n.sentences, 0, 0x0F);
  v.u8(n.every_nth, 1, 255);
}
template <class V>
constexpr void visit_fields(IntegritySettings& i, V& v) {
  v.f64(i.p_false_alarm, 1e-9, 0.5);
  v.f64(i.integrity_risk, 1e-12, 0.5);
  v.f64(i.p_fault_per_star, 1e-9, 0.5);
  v.u8(i.max_excluded, 0, 4);
  v.f64(i.sigma_floor_arcsec, 0.0, 600.0);
  v.f64(i.incl_temp_min_c, -150.0, 150.0);
  v.f64(i.incl_temp_max_c, -150.0, 150.0);
  v.u8(i.incl_frozen_frames, 0, 255);
}
template <class V>
constexpr void visit_fields(BodySettings& b, V& v) {
  v.u8(b.body, 0, kBodyCodeMax);
  v.f64(b.height_m, kMinBodyHeightM, kMaxBodyHeightM);
}
// Half the range of each of the 14 calibration parameters (the first 14 fields above): the
// bound of every entry of the covariance factor's row for that parameter (sqrt of its largest
// variance).
struct CalibrationHalfRanges {
  double half[kCovParams] = {};
  int n = 0;
  constexpr void f64(double&, double lo, double hi) {
    if (n < kCovParams) half[n] = 0.5 * (hi - lo);
    ++n;
  }
  constexpr void u8(std::uint8_t&, std::uint8_t, std::uint8_t) {}
  constexpr void u32(std::uint32_t&, std::uint32_t, std::uint32_t) {}
};
constexpr CalibrationHalfRanges calibration_half_ranges() {
  CalibrationSettings c{};
  CalibrationHalfRanges h{};
  visit_fields(c, h);
  return h;
}
inline constexpr CalibrationHalfRanges kCalibrationHalfRanges = calibration_half_ranges();

template <class V>
constexpr void visit_fields(CalibrationCovSettings& c, V& v) {
  v.u8(c.present, 0, 1);
  for (int i = 0; i < kCovParams; ++i) {
    const double h = kCalibrationHalfRanges.half[i];
    for (int j = 0; j <= i; ++j) v.f32(c.factor[cov_factor_index(i, j)], j == i ? 0.0 : -h, h);
  }
}

template <class V>
constexpr void visit_fields(Settings& s, V& v) {
  visit_fields(s.calibration, v);
  v.u8(s.calibration_set, 0, 1);
  visit_fields(s.eop, v);
  visit_fields(s.atmosphere, v);
  visit_fields(s.noise, v);
  visit_fields(s.mount, v);
  visit_fields(s.deflection, v);
  visit_fields(s.batch, v);
  visit_fields(s.limits, v);
  visit_fields(s.nmea, v);
  visit_fields(s.integrity, v);
  visit_fields(s.body, v);
}

// Serialises fields in list order (little-endian, f64 as IEEE 754 binary64).
class FieldWriter {
 public:
  explicit FieldWriter(ByteWriter& w) : w_(w) {}
  void f64(double& x, double, double) { w_.f64(x); }
  void u8(std::uint8_t& x, std::uint8_t, std::uint8_t) { w_.u8(x); }
  void u32(std::uint32_t& x, std::uint32_t, std::uint32_t) { w_.u32(x); }
  void f32(float& x, double, double) { w_.f32(x); }

 private:
  ByteWriter& w_;
};

// Reads fields in list order and range-checks each; remembers the first failing field (its
// 0-based index in the list) and whether it was non-finite or out of range.
class FieldReader {
 public:
  explicit FieldReader(ByteReader& r) : r_(r) {}
  void f64(double& x, double lo, double hi) {
    const double v = r_.f64();
    if (!std::isfinite(v)) note(kNotFinite);
    else if (v < lo || v > hi) note(kOutOfRange);
    x = v;
    ++index_;
  }
  void u8(std::uint8_t& x, std::uint8_t lo, std::uint8_t hi) {
    const std::uint8_t v = r_.u8();
    if (v < lo || v > hi) note(kOutOfRange);
    x = v;
    ++index_;
  }
  void u32(std::uint32_t& x, std::uint32_t lo, std::uint32_t hi) {
    const std::uint32_t v = r_.u32();
    if (v < lo || v > hi) note(kOutOfRange);
    x = v;
    ++index_;
  }
  void f32(float& x, double lo, double hi) {
    const float v = r_.f32();
    if (!std::isfinite(v)) note(kNotFinite);
    else if (static_cast<double>(v) < lo || static_cast<double>(v) > hi) note(kOutOfRange);
    x = v;
    ++index_;
  }

  enum Problem : std::uint8_t { kFine = 0, kOutOfRange, kNotFinite };
  Problem problem() const { return problem_; }
  int bad_field() const { return bad_field_; }  // -1 when every field was fine

 private:
  void note(Problem p) {
    if (problem_ == kFine && r_.ok()) {
      problem_ = p;
      bad_field_ = index_;
    }
  }
  ByteReader& r_;
  int index_ = 0;
  int bad_field_ = -1;
  Problem problem_ = kFine;
};

// Counts the fields and bytes of a group (for documentation, tests and buffer sizes).
class FieldCounter {
 public:
  constexpr void f64(double&, double, double) { ++fields, bytes += 8; }
  constexpr void u8(std::uint8_t&, std::uint8_t, std::uint8_t) { ++fields, bytes += 1; }
  constexpr void u32(std::uint32_t&, std::uint32_t, std::uint32_t) { ++fields, bytes += 4; }
  constexpr void f32(float&, double, double) { ++fields, bytes += 4; }
  int fields = 0;
  int bytes = 0;
};

template <class Group>
constexpr int encoded_size() {
  Group g{};
  FieldCounter c;
  visit_fields(g, c);
  return c.bytes;
}

// C_SA must be a proper rotation: C C^T = I to 1e-6 and det C > 0.
bool is_rotation(const MountSettings& m);

// Fields in range but not together: C_SA not a rotation, the temperature range empty, an
// atmosphere on the airless Moon (docs/bodies.md: a nonzero pressure there is an error), NMEA
// output off the Earth (docs/nmea.md: a terrestrial format).
bool settings_consistent(const Settings& s);

// Every field in range and C_SA a rotation (settings from storage are checked like commands),
// the covariance factor included.
bool settings_valid(const Settings& s);

// The covariance group: present 0 comes with every entry 0 (one encoding of "none").
bool calibration_cov_consistent(const CalibrationCovSettings& c);
// Its bytes (421) and their checked parse; `out` untouched unless valid and consistent.
std::size_t write_calibration_cov(const CalibrationCovSettings& c, std::uint8_t* out, std::size_t capacity);
bool read_calibration_cov(const std::uint8_t* data, std::size_t n, CalibrationCovSettings& out);

// STATUS's and ACK's settings_crc: CRC-32C of the record's bytes (write_settings) followed by the
// covariance group's (write_calibration_cov), which is what SETTINGS and the two CALIBRATION_COV
// parts of a read-back carry.
std::uint32_t settings_crc(const Settings& s);

// Serialises every setting but the covariance (the SETTINGS message payload and the stored
// record's body). Returns the byte count, 0 when `capacity` is too small.
std::size_t write_settings(const Settings& s, std::uint8_t* out, std::size_t capacity);
// Parses and checks; `out` untouched unless the bytes are exactly a valid settings record (its
// covariance is then absent: read_calibration_cov fills it from its own bytes).
bool read_settings(const std::uint8_t* data, std::size_t n, Settings& out);

// Layouts of the settings record. A new layout only appends groups at the end of Settings (and
// of visit_fields), so the bytes of layout k are a prefix of those of layout k + 1. To add a
// group: append it, bump kSettingsLayout, append its byte count to kLayoutBytes.
//   1: calibration ... limits (334 bytes)   2: + nmea (5 bytes)   3: + integrity (50 bytes)
//   4: + body (9 bytes; an older record reads as on the Earth at height 0)
inline constexpr std::uint16_t kSettingsLayout = 4;
inline constexpr int kLayoutBytes[kSettingsLayout + 1] = {0, 334, 339, 389, 398};
static_assert(kLayoutBytes[kSettingsLayout] == encoded_size<Settings>(),
              "a group was added to Settings: bump kSettingsLayout and extend kLayoutBytes");

// Reads a record written with layout `layout` (1 ... kSettingsLayout): the groups that layout
// lacks take their defaults, then the whole is checked like read_settings. False for an unknown
// (newer) layout or a byte count that is not the layout's.
bool read_settings_layout(std::uint16_t layout, const std::uint8_t* data, std::size_t n,
                          Settings& out);

}  // namespace dss::protocol

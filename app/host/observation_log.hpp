#pragma once
// The observation log of docs/file-formats.md: JSON Lines, one star-tracker frame per line. The
// line parser works on text; ObservationLogReader reads a stream and counts what it drops.
#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "astro/time_scales.hpp"
#include "core/types.hpp"

namespace dss::host {

struct StarRecord {
  std::optional<std::uint32_t> id;
  Vec3 v_s = Vec3::UnitZ();  // measured apparent unit vector in F_S (normalised on reading)
  // Catalog data carried by the record (degrees, mas/yr, mas). When ra/dec are present they
  // take precedence over the catalog and missing pmra/pmdec/plx count as 0.
  std::optional<double> ra_deg, dec_deg, pmra_mas_per_yr, pmdec_mas_per_yr, plx_mas;
  std::optional<double> mag;
};

// Inclinometer temperatures a log may carry: colder than a Martian night or hotter than any
// electronics is a corrupted value (the temperature terms K_S, K_Z would turn it into a wrong
// gravity vector). Writers (dss simulate) keep inside it too.
inline constexpr double kMinInclTempC = -150.0, kMaxInclTempC = 150.0;

struct InclRecord {
  double x_deg = 0.0;
  double y_deg = 0.0;
  std::optional<double> temp_c;  // absent: no temperature correction (T = T_cal)
};

struct ObservationFrame {
  int line = 0;             // 1-based line number in the log
  std::string t;            // as written (ISO 8601, Z)
  astro::UtcTime utc;
  std::vector<StarRecord> stars;
  std::optional<InclRecord> incl;
  std::optional<Quat> q_si;  // C_SI, scalar first in the file, normalised on reading
  std::optional<std::int32_t> orientation;
};

// Parses "YYYY-MM-DDThh:mm:ss[.ffffff]Z" (second 60 allowed on a leap-second day; up to 6
// fraction digits, more are rounded). Returns false on anything else, with the reason in `why`
// when given ("is not ISO 8601 UTC ...", "... 2021-06-01 does not end with a leap second").
bool parse_iso8601_utc(std::string_view text, astro::UtcTime& out,
                       const astro::LeapSecondTable& table = astro::LeapSecondTable::builtin(),
                       std::string* why = nullptr);
// Empty when `t` lies where `table` knows TAI - UTC (1972-01-01 to the table's expiry), else
// the reason ("is before 1972-01-01, ...").
std::string time_span_error(const astro::UtcTime& t, const astro::LeapSecondTable& table);

// Longest log line read (a frame of 1000 stars takes about 150 kB); longer lines are malformed.
inline constexpr std::size_t kMaxLogLineBytes = 1u << 20;
// Formats with millisecond precision when exact, else microseconds.
std::string format_iso8601_utc(const astro::UtcTime& t);

struct LogLineResult {
  std::optional<ObservationFrame> frame;  // set when the line is a valid frame
  std::string error;                      // set when it is not: "line N: <what>"
  std::optional<std::string> t;           // the line's "t" if it could be read
  std::vector<std::string> warnings;      // unknown top-level keys (allowed, ignored)
};

// One line. Blank lines are the caller's to skip. `table` decides which days may have a
// second 60.
LogLineResult parse_observation_line(
    std::string_view line, int line_number,
    const astro::LeapSecondTable& table = astro::LeapSecondTable::builtin());

// Reads a log stream line by line (blank lines skipped).
class ObservationLogReader {
 public:
  explicit ObservationLogReader(std::istream& in,
                                const astro::LeapSecondTable& table = astro::LeapSecondTable::builtin())
      : in_(in), table_(table) {}
  // False at the end of the stream. Otherwise `out` holds the next non-blank line's result.
  bool next(LogLineResult& out);
  int lines_read() const { return line_; }
  int malformed() const { return malformed_; }

 private:
  std::istream& in_;
  const astro::LeapSecondTable& table_;
  int line_ = 0;
  int malformed_ = 0;
};

}  // namespace dss::host

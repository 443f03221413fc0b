#include "tools/shared_options.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "host/observation_log.hpp"
#include "protocol/settings.hpp"

namespace dss::tools {

namespace {

bool parse_number(const std::string& part, double& value) {
  char* end = nullptr;
  value = std::strtod(part.c_str(), &end);
  return !part.empty() && end != part.c_str() && *end == '\0' && std::isfinite(value);
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string range_text(double lo, double hi) { return "[" + num(lo) + ", " + num(hi) + "]"; }

// Checks the parsed fields of --site and names the first one out of range.
bool site_in_range(const double* v, int n, std::string& error) {
  if (std::fabs(v[0]) > kMaxAbsSiteLatDeg) {
    error = "--site: latitude " + num(v[0]) + " deg is outside " +
            range_text(-kMaxAbsSiteLatDeg, kMaxAbsSiteLatDeg);
    return false;
  }
  if (std::fabs(v[1]) > kMaxAbsSiteLonDeg) {
    error = "--site: longitude " + num(v[1]) + " deg is outside " +
            range_text(-kMaxAbsSiteLonDeg, kMaxAbsSiteLonDeg);
    return false;
  }
  if (n == 3 && (v[2] < kMinSiteHeightM || v[2] > kMaxSiteHeightM)) {
    error = "--site: height " + num(v[2]) + " m is outside " +
            range_text(kMinSiteHeightM, kMaxSiteHeightM);
    return false;
  }
  return true;
}

const char* site_form(SiteHeight height) {
  switch (height) {
    case SiteHeight::kNone: return "LAT_DEG,LON_DEG (2 fields; this command takes no height)";
    case SiteHeight::kOptional: return "LAT_DEG,LON_DEG[,H_M] (2 or 3 fields)";
    case SiteHeight::kRequired: return "LAT_DEG,LON_DEG,H_M (3 fields; this command needs the height)";
  }
  return "";
}

// The range the protocol's table gives one field of NoiseSettings.
struct FieldRange {
  const double* field;
  double lo = 0.0, hi = 0.0;
  void f64(double& x, double l, double h) {
    if (&x == field) lo = l, hi = h;
  }
  void u8(std::uint8_t&, std::uint8_t, std::uint8_t) {}
  void u32(std::uint32_t&, std::uint32_t, std::uint32_t) {}
};

}  // namespace

bool parse_site_text(std::string_view text, SiteHeight height, Site& site, std::string& error) {
  const int max_fields = height == SiteHeight::kNone ? 2 : 3;
  const int min_fields = height == SiteHeight::kRequired ? 3 : 2;
  double v[3] = {0, 0, 0};
  std::stringstream ss{std::string(text)};
  std::string part;
  int n = 0;
  while (std::getline(ss, part, ',')) {
    if (n == max_fields) {
      error = std::string("--site wants ") + site_form(height) + ", got more";
      return false;
    }
    if (!parse_number(part, v[n])) {
      error = "--site: '" + part + "' is not a number";
      return false;
    }
    ++n;
  }
  if (n < min_fields || (!text.empty() && text.back() == ',')) {
    error = std::string("--site wants ") + site_form(height);
    return false;
  }
  if (!site_in_range(v, n, error)) return false;
  site.lat_deg = v[0];
  site.lon_deg = v[1];
  if (n == 3) site.h_m = v[2];
  return true;
}

SiteOptions::SiteOptions(CLI::App& app, SiteHeight height, SiteNeed need)
    : height_(height), need_(need) {
  lat_ = app.add_option("--lat-deg", site.lat_deg, "site geodetic latitude (WGS 84)")
             ->check(CLI::Range(-kMaxAbsSiteLatDeg, kMaxAbsSiteLatDeg));
  lon_ = app.add_option("--lon-deg", site.lon_deg, "site east longitude")
             ->check(CLI::Range(-kMaxAbsSiteLonDeg, kMaxAbsSiteLonDeg));
  if (height != SiteHeight::kNone) h_ = add_height_option(app, site.h_m);
  // A required site has no default to show.
  for (CLI::Option* o : {lat_, lon_, h_}) {
    if (o && need == SiteNeed::kDefaulted) o->capture_default_str();
    if (o && need != SiteNeed::kDefaulted) o->default_str("");
  }
  text_opt_ = app.add_option("--site", text_,
                             "the site in one value, LAT_DEG,LON_DEG[,H_M] (instead of --lat-deg, "
                             "--lon-deg and the height, where the command takes one)")
                  ->excludes(lat_)
                  ->excludes(lon_);
  if (h_) text_opt_->excludes(h_);
}

bool SiteOptions::resolve(std::string& error) {
  if (text_opt_->count() > 0) return parse_site_text(text_, height_, site, error);
  if (need_ == SiteNeed::kDefaulted) return true;
  if (need_ == SiteNeed::kOptional && !given()) return true;
  const bool height_missing = height_ == SiteHeight::kRequired && h_->count() == 0;
  if (lat_->count() == 0 || lon_->count() == 0 || height_missing) {
    error = std::string("the site is required: --site ") + site_form(height_) +
            ", or --lat-deg and --lon-deg" + (height_ == SiteHeight::kRequired ? " and --h-m" : "");
    return false;
  }
  return true;
}

bool SiteOptions::given() const {
  return text_opt_->count() > 0 || lat_->count() > 0 || lon_->count() > 0;
}

CLI::Option* add_height_option(CLI::App& app, double& h_m) {
  return app.add_option("--h-m,--height-m", h_m, "site height above the ellipsoid")
      ->check(CLI::Range(kMinSiteHeightM, kMaxSiteHeightM))
      ->capture_default_str();
}

NoiseRangeArcsec noise_range_arcsec() {
  protocol::NoiseSettings n;
  FieldRange star{&n.sigma_star_arcsec}, incl{&n.sigma_incl_arcsec};
  protocol::visit_fields(n, star);
  protocol::visit_fields(n, incl);
  NoiseRangeArcsec r;
  r.max = std::min(star.hi, incl.hi);
  r.firmware_min = std::max(star.lo, incl.lo);
  return r;
}

void add_noise_options(CLI::App& app, Noise& noise) {
  const NoiseRangeArcsec r = noise_range_arcsec();
  noise.star = app.add_option("--sigma-star-arcsec", noise.sigma_star_arcsec,
                              "star direction noise per axis, 1 sigma (0: noise-free)")
                   ->check(CLI::Range(r.min, r.max))
                   ->capture_default_str();
  noise.incl = app.add_option("--sigma-incl-arcsec", noise.sigma_incl_arcsec,
                              "inclinometer noise per axis, 1 sigma (0: noise-free)")
                   ->check(CLI::Range(r.min, r.max))
                   ->capture_default_str();
}

CLI::Option* add_seed_option(CLI::App& app, std::uint64_t& seed) {
  return app.add_option("--seed", seed, "random seed (the same seed gives the same output)")
      ->capture_default_str();
}

CLI::Option* add_body_option(CLI::App& app, std::string& body, std::span<const std::string_view> known) {
  std::string names;
  for (const std::string_view b : known) names += (names.empty() ? "" : ", ") + std::string(b);
  body = std::string(known.front());
  const std::vector<std::string_view> bodies(known.begin(), known.end());
  const CLI::Validator is_known(
      [names, bodies](std::string& value) -> std::string {
        for (const std::string_view b : bodies) {
          if (value == b) return "";
        }
        return "unknown body '" + value + "' (known: " + names + ")";
      },
      "BODY", "known body");
  return app.add_option("--body", body, "the body the site is on (an unknown one is refused, naming the known)")
      ->check(is_known)
      ->capture_default_str();
}

void add_epoch_option(CLI::App& app, Epoch& epoch, const std::string& extra_names) {
  epoch.text = host::format_iso8601_utc(epoch.utc);
  const std::string names = "--epoch" + (extra_names.empty() ? "" : "," + extra_names);
  epoch.option =
      app.add_option_function<std::string>(
             names,
             [&epoch](const std::string& text) {
               astro::UtcTime t;
               if (!host::parse_iso8601_utc(text, t)) {
                 throw CLI::ValidationError("--epoch",
                                            "'" + text + "' is not an ISO 8601 UTC time (...Z)");
               }
               epoch.text = text;
               epoch.utc = t;
             },
             "UTC time the simulated scene starts (ISO 8601, ending in Z)")
          ->type_name("ISO8601")
          ->default_str(epoch.text);
}

}  // namespace dss::tools

#pragma once
// The options several `dss` subcommands share: site, noise, seed, body and epoch. Each is added to
// a CLI11 app here with one name, one help text, one default (core/defaults.hpp) and one range,
// so every subcommand spells, documents and checks it alike (docs/cli.md; the ctest
// `cli.shared_options_agree` compares every subcommand's --help).
#include <CLI/CLI.hpp>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "astro/time_scales.hpp"
#include "core/defaults.hpp"

namespace dss::tools {

// Latitude limit of every site option. At a pole the east direction, and with it longitude, the
// heading and the north-east covariance of a fix, is undefined; 0.1 deg (11 km) from it they are
// well defined, so tools simulate, calibrate and emulate up to there.
inline constexpr double kMaxAbsSiteLatDeg = 89.9;
inline constexpr double kMaxAbsSiteLonDeg = 180.0;
// Site height above the reference surface: below the Hellas floor on Mars (-8.2 km; the
// firmware's body setting has the same floor) up to a stratospheric balloon.
inline constexpr double kMinSiteHeightM = -12000.0;
inline constexpr double kMaxSiteHeightM = 100000.0;

// The bodies the tools know (--body); the first is the default. kBodiesWithModels: those of
// docs/bodies.md, for the subcommands that model them.
inline constexpr std::string_view kKnownBodies[] = {"earth"};
inline constexpr std::string_view kBodiesWithModels[] = {"earth", "mars", "moon"};

enum class SiteHeight : std::uint8_t { kNone, kOptional, kRequired };
// kOptional: no site at all (given() false; the height alone may be given) or a whole one.
enum class SiteNeed : std::uint8_t { kDefaulted, kRequired, kOptional };

struct Site {
  double lat_deg = defaults::kSiteLatDeg;
  double lon_deg = defaults::kSiteLonDeg;
  double h_m = defaults::kSiteHeightM;
};

// Parses "LAT_DEG,LON_DEG[,H_M]" (the height as `height` allows) into `site`, checking the
// ranges above. Returns false with `error` ("--site: ...") and `site` untouched otherwise.
bool parse_site_text(std::string_view text, SiteHeight height, Site& site, std::string& error);

// --lat-deg, --lon-deg, --h-m (alias --height-m; not with SiteHeight::kNone) and --site, which
// sets them all in one value and excludes them. After parsing, resolve() applies --site and,
// for SiteNeed::kRequired, checks that a whole site was given.
class SiteOptions {
 public:
  SiteOptions(CLI::App& app, SiteHeight height, SiteNeed need);
  bool resolve(std::string& error);
  // The height came from the command line (--height-m or a third --site field).
  bool height_given() const;
  bool given() const;  // --site, --lat-deg or --lon-deg was given
  Site site;

 private:
  SiteHeight height_;
  SiteNeed need_;
  std::string text_;
  CLI::Option* lat_ = nullptr;
  CLI::Option* lon_ = nullptr;
  CLI::Option* h_ = nullptr;
  CLI::Option* text_opt_ = nullptr;
};

// The observer height alone (a command that solves for the site but needs its height).
CLI::Option* add_height_option(CLI::App& app, double& h_m);

// The range of the noise options, from the protocol's range table (protocol/settings.hpp): the
// upper bound is the firmware's; the lower bound is 0 because a noise-free simulation is a
// valid run, and a value sent to the firmware's noise model is raised to firmware_min.
struct NoiseRangeArcsec {
  double min = 0.0;
  double max = 0.0;
  double firmware_min = 0.0;
};
NoiseRangeArcsec noise_range_arcsec();

struct Noise {
  double sigma_star_arcsec = defaults::kSigmaStarArcsec;
  double sigma_incl_arcsec = defaults::kSigmaInclArcsec;
  CLI::Option* star = nullptr;  // count() tells whether it was given
  CLI::Option* incl = nullptr;
};
void add_noise_options(CLI::App& app, Noise& noise);

CLI::Option* add_seed_option(CLI::App& app, std::uint64_t& seed);

// --body NAME: one of `known` (the first is the default); anything else is a usage error naming
// them. The help text is the same for every command (the known bodies differ by command).
CLI::Option* add_body_option(CLI::App& app, std::string& body,
                             std::span<const std::string_view> known = kKnownBodies);

// --epoch ISO8601 (UTC, ...Z), with extra names a command kept (e.g. "--start").
struct Epoch {
  std::string text;  // as given, or the default formatted
  astro::UtcTime utc{defaults::kEpochUtcUs, false};
  CLI::Option* option = nullptr;
};
void add_epoch_option(CLI::App& app, Epoch& epoch, const std::string& extra_names = "");

}  // namespace dss::tools

#pragma once
// The defaults every layer shares: the firmware's settings, the configuration file's parser, the
// emulators and every `dss` subcommand take these values when none is given (docs/cli.md). One
// constexpr header with no code and no dependencies, so the firmware path may include it.
#include <cstdint>

namespace dss::defaults {

// Sensor noise per axis, 1 sigma (configuration "noise", SET_NOISE): the ST-16RT's quoted
// cross-boresight accuracy and the inclinometer's 0.001 deg repeatability (paper §5).
inline constexpr double kSigmaStarArcsec = 7.2;
inline constexpr double kSigmaInclArcsec = 3.6;

// The site simulated when none is given: York University, Toronto (geodetic, WGS 84).
inline constexpr double kSiteLatDeg = 43.7735;
inline constexpr double kSiteLonDeg = -79.5019;
inline constexpr double kSiteHeightM = 0.0;

// The instant a simulated scene starts: 2021-06-01T04:12:00Z, microseconds since 1970 (POSIX).
inline constexpr std::int64_t kEpochUtcUs = 1'622'520'720'000'000;

// Seed of every seeded simulation.
inline constexpr std::uint64_t kSeed = 1;

}  // namespace dss::defaults

// The firmware's fix engine and `dss solve` run one pipeline: the same frames (single and pooled,
// clean and with faults, with and without a calibration covariance) through both give the same
// fixes (<= 1e-9 rad, the same validity and integrity, sigma_geo and protection level), with the 2000B nutation, the on-board catalog (stars the firmware table holds,
// looked up by id on both sides) and the fast path pinned to the firmware's.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../app_firmware/scene.hpp"
#include "fault_scene.hpp"
#include "fix/integrity.hpp"
#include "firmware/fix_engine.hpp"
#include "protocol/calibration_cov_config.hpp"

using namespace dss;

namespace {

struct Frame {
  st16rt::TrackerResult tracker;
  firmware::InclinometerSample incl;
};

std::string iso(std::int64_t t_us) {
  const std::int64_t s = t_us / 1000000, us = t_us % 1000000;
  const std::time_t tt = static_cast<std::time_t>(s);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%06lldZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<long long>(us));
  return buf;
}

// A frame as the log carries it; the firmware sample takes the printed degrees back to radians
// exactly as the host does, so that both start from the same doubles.
std::string log_line(Frame& f) {
  const double x_deg = f.incl.x_rad * kDegPerRad, y_deg = f.incl.y_rad * kDegPerRad;
  f.incl.x_rad = x_deg * kRadPerDeg;
  f.incl.y_rad = y_deg * kRadPerDeg;
  std::ostringstream line;
  line.precision(17);
  line << "{\"t\":\"" << iso(f.tracker.t_exposure_us) << "\",\"stars\":[";
  for (std::size_t i = 0; i < f.tracker.n_stars; ++i) {
    const auto& v = f.tracker.stars[i].v_s;
    if (i) line << ",";
    line << "{\"id\":" << f.tracker.stars[i].id << ",\"v\":[" << v[0] << "," << v[1] << "," << v[2] << "]}";
  }
  line << "],\"incl\":{\"x_deg\":" << x_deg << ",\"y_deg\":" << y_deg << ",\"temp_c\":" << f.incl.temp_c << "}}";
  return line.str();
}

std::vector<Frame> frames_with_faults(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  test::TestScene scene;
  std::vector<Frame> out;
  for (int k = 0; k < n; ++k) {
    Frame f;
    f.tracker = scene.tracker(scene.t0_utc_us + 500000LL * k, rng);
    f.incl = scene.inclinometer(rng);
    switch (k % 6) {
      case 1: test::misidentify(f.tracker, 2, 0.5 * kRadPerDeg, rng); break;
      case 3: test::swap_ids(f.tracker, 0, 5); break;
      case 4: test::stick(f.tracker); break;
      default: break;  // clean
    }
    out.push_back(f);
  }
  return out;
}

// A scratch file of this test alone: ctest runs the tests of this file side by side.
std::string scratch(const std::string& suffix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return ::testing::TempDir() + "one_pipeline_" + info->name() + "_" + std::to_string(::getpid()) + suffix;
}

// A calibration covariance of a short campaign's size with correlations of both signs, as the
// firmware's float factor.
protocol::CalibrationCovSettings campaign_covariance() {
  constexpr double kSigma[protocol::kCovParams] = {5e-6, 5e-6, 8e-6, 5e-6, 5e-6, 8e-6, 0.05,
                                                   2e-6, 1e-4, 1e-4, 2e-5, 2e-5, 2e-7, 2e-7};
  protocol::CalibrationCovSettings c;
  c.present = 1;
  for (int i = 0; i < protocol::kCovParams; ++i)
    for (int j = 0; j <= i; ++j)
      c.factor[protocol::cov_factor_index(i, j)] =
          static_cast<float>(4.0 * kSigma[i] * (j == i ? 0.8 : 0.3 * std::sin(1.0 + i * j)));
  return c;
}

// The same covariance as the configuration's "calibration_cov" (L L^T written out in full).
std::string config_with(const protocol::CalibrationCovSettings& c) {
  const CalibrationCovariance p = protocol::calibration_cov_of(c);
  nlohmann::json names = nlohmann::json::array(), matrix = nlohmann::json::array();
  for (int i = 0; i < kCalibrationParams; ++i) {
    names.push_back(std::string(kCalibrationParamNames[static_cast<std::size_t>(i)]));
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < kCalibrationParams; ++j) row.push_back(p.p(i, j));
    matrix.push_back(row);
  }
  const std::string path = scratch("_config.json");
  std::ofstream(path) << nlohmann::json{{"calibration_cov", {{"names", names}, {"matrix", matrix}}}}.dump();
  return path;
}

std::vector<nlohmann::json> run_dss_solve(const std::vector<std::string>& lines, int batch,
                                          const std::string& config = "") {
  const std::string log = scratch(".jsonl"), out = scratch(".out");
  {
    std::ofstream f(log);
    for (const auto& l : lines) f << l << "\n";
  }
  const std::string cmd = std::string(DSS_BINARY) + " solve --nutation 2000b --fast-path-max-s 60 --log " +
                          log + " --batch " + std::to_string(batch) + (config.empty() ? "" : " --config " + config) +
                          " > " + out + " 2>/dev/null";
  // Exit status 1 when a faulty frame gives no valid fix (docs/host-inputs.md); never worse.
  const int status = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) <= 1) << cmd;
  std::vector<nlohmann::json> fixes;
  {
    std::ifstream in(out);
    for (std::string l; std::getline(in, l);) fixes.push_back(nlohmann::json::parse(l));
  }
  std::remove(log.c_str());
  std::remove(out.c_str());
  if (!config.empty()) std::remove(config.c_str());
  return fixes;
}

// `with_cov`: both sides also carry the same calibration covariance (the firmware as its
// settings factor, dss solve as the configuration's matrix), so that sigma_geo and the
// protection level include its term.
void compare(int pool, std::uint64_t seed, bool with_cov = false) {
  std::vector<Frame> frames = frames_with_faults(4 * pool * 3, seed);
  std::vector<std::string> lines;
  for (Frame& f : frames) lines.push_back(log_line(f));
  protocol::Settings settings;
  settings.batch.frames_per_fix = static_cast<std::uint8_t>(pool);
  if (with_cov) settings.calibration_cov = campaign_covariance();
  firmware::FixEngine engine;
  engine.configure(settings);
  std::vector<protocol::FixMessage> fw;
  std::vector<protocol::IntegrityMessage> fw_integrity;
  for (const Frame& f : frames) {
    protocol::FixMessage m;
    if (engine.add_frame(f.tracker, f.incl, {}, m)) {
      fw.push_back(m);
      fw_integrity.push_back(engine.last_integrity());
    }
  }
  const std::vector<nlohmann::json> host =
      run_dss_solve(lines, pool, with_cov ? config_with(settings.calibration_cov) : "");
  ASSERT_EQ(fw.size(), host.size());
  int valid = 0, refused = 0;
  for (std::size_t i = 0; i < fw.size(); ++i) {
    const nlohmann::json& h = host[i];
    const bool fw_valid = (fw[i].flags & protocol::kFixValid) != 0;
    ASSERT_EQ(fw_valid, h["valid"].get<bool>()) << "fix " << i << ": " << h.dump();
    const auto state = static_cast<fix::Integrity>(fw_integrity[i].state);
    if (h.contains("integrity")) {
      EXPECT_EQ(h["integrity"].get<std::string>(), fix::to_string(state)) << i;
    }
    if (!fw_valid) {
      ++refused;
      continue;
    }
    ++valid;
    EXPECT_NEAR(fw[i].lat_rad, h["lat_deg"].get<double>() * kRadPerDeg, 1e-9) << "fix " << i;
    EXPECT_NEAR(fw[i].lon_rad, h["lon_deg"].get<double>() * kRadPerDeg, 1e-9) << "fix " << i;
    EXPECT_NEAR(fw[i].sigma_geo_m, h["sigma_geo_m"].get<double>(), 1e-4 * h["sigma_geo_m"].get<double>());
    EXPECT_EQ(fw_integrity[i].n_stars, h["n_stars"].get<int>()) << i;
    EXPECT_EQ(fw_integrity[i].n_excluded, h["n_excluded"].get<int>()) << i;
    EXPECT_EQ((fw[i].flags & protocol::kFixOutliersRejected) != 0, h["n_excluded"].get<int>() > 0) << i;
    if (fw_integrity[i].flags & protocol::kIntegrityPlAvailable)
      EXPECT_NEAR(fw_integrity[i].protection_level_m, h["protection_level_m"].get<double>(),
                  1e-4 * h["protection_level_m"].get<double>());
    else
      EXPECT_TRUE(h["protection_level_m"].is_null());
  }
  EXPECT_GT(valid, 0);
  if (pool == 1) {
    EXPECT_GT(refused, 0);  // the stuck lists at least
  }
}

}  // namespace

TEST(OnePipeline, SingleFramesWithAndWithoutFaultsGiveTheSameFixes) { compare(1, 11); }

TEST(OnePipeline, CalibrationCovarianceGivesTheSameSigmaOnBothSides) {
  compare(1, 13, true);
  compare(4, 14, true);
}

TEST(OnePipeline, PooledFramesWithAndWithoutFaultsGiveTheSameFixes) { compare(4, 12); }

TEST(OnePipeline, FaultsAreExcludedOrRefusedNeverValidAndWrong) {
  std::vector<Frame> frames = frames_with_faults(60, 13);
  firmware::FixEngine engine;
  engine.configure(protocol::Settings{});
  test::TestScene scene;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    protocol::FixMessage m;
    ASSERT_TRUE(engine.add_frame(frames[k].tracker, frames[k].incl, {}, m));
    const auto st = static_cast<fix::Integrity>(engine.last_integrity().state);
    if (k % 6 == 4) {  // stuck
      EXPECT_FALSE(m.flags & protocol::kFixValid);
      EXPECT_TRUE(m.flags & protocol::kFixIntegrityFailed);
      EXPECT_EQ(st, fix::Integrity::kStuckVectors);
      continue;
    }
    if (!(m.flags & protocol::kFixValid)) {
      EXPECT_TRUE(m.flags & protocol::kFixIntegrityFailed) << k;
      continue;
    }
    const double err_m = great_circle_rad(m.lat_rad, m.lon_rad, scene.lat_rad, scene.lon_rad) *
                         mean_radius_m(kWgs84, scene.lat_rad);
    EXPECT_LT(err_m, 5.0 * static_cast<double>(m.sigma_geo_m)) << "frame " << k << " " << fix::to_string(st);
    EXPECT_LT(err_m, static_cast<double>(engine.last_integrity().protection_level_m)) << "frame " << k;
    if (k % 6 == 1) {  // a 0.5 deg misidentification is excluded
      EXPECT_EQ(st, fix::Integrity::kExcluded) << k;
      EXPECT_TRUE(m.flags & protocol::kFixOutliersRejected);
      EXPECT_EQ(m.n_stars, 9);
    }
  }
}

TEST(OnePipeline, SixteenFramePoolKeepsEveryStarOfEveryFrame) {
  std::mt19937_64 rng(14);
  test::TestScene scene;
  protocol::Settings single_settings, pool_settings;
  pool_settings.batch.frames_per_fix = 16;
  firmware::FixEngine single, pooled;
  single.configure(single_settings);
  pooled.configure(pool_settings);
  protocol::FixMessage one, pool;
  bool done = false;
  for (int k = 0; k < 16; ++k) {
    const st16rt::TrackerResult r = scene.tracker(scene.t0_utc_us + 500000LL * k, rng);
    const firmware::InclinometerSample s = scene.inclinometer(rng);
    ASSERT_TRUE(single.add_frame(r, s, {}, one));
    done = pooled.add_frame(r, s, {}, pool);
    EXPECT_EQ(done, k == 15);
  }
  ASSERT_TRUE(pool.flags & protocol::kFixValid);
  EXPECT_EQ(pooled.last_integrity().n_stars, 160);  // 16 frames of 10 stars: no cap
  EXPECT_EQ(pool.n_stars, 160);
  EXPECT_EQ(pool.n_frames, 16);
  // Star noise averages down by sqrt(16); each frame's inclinometer error too (independent).
  EXPECT_NEAR(pool.sigma_geo_m, one.sigma_geo_m / 4.0f, 0.1f * one.sigma_geo_m / 4.0f);
  EXPECT_TRUE(pooled.last_integrity().flags & protocol::kIntegrityPlAvailable);
}

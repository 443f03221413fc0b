// Table 5 of the paper on simulated campaigns: an inclinometer with an unmodelled
// non-linearity of the size the paper reports (pockets of ~0.01 deg over +-10 deg, ~0.0005 deg
// of variation within +-0.02 deg of level), calibrated strapdown and articulate with and
// without the inclination-dependent parameters, judged on a second, hold-out campaign of the
// same instrument. Prints the table (markdown) beside the paper's.
//
// usage: dss_calib_table5 [--trials N] [--frames F] [--seed S] [--check]
//   --check: exit 1 unless the outcome has Table 5's shape (articulate improves when the
//   inclination-dependent parameters are omitted; strapdown does not).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

#include "calib/calibrate.hpp"
#include "synthetic_campaign.hpp"

using namespace dss;
using namespace dss::calib;

namespace {

// A fixed instrument's unmodelled error field: smooth large-scale pockets plus a fine ripple,
// each axis its own phases.
struct Nonlinearity {
  double pocket_rad = 0.01 * kRadPerDeg;
  double pocket_wavelength_rad = 8.0 * kRadPerDeg;
  double ripple_rad = 0.0005 * kRadPerDeg;
  double ripple_wavelength_rad = 0.08 * kRadPerDeg;
  double phase[2][4];

  explicit Nonlinearity(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(0.0, kTwoPi);
    for (auto& axis : phase)
      for (double& p : axis) p = u(rng);
  }
  double field(int axis, double tx, double ty) const {
    const double* p = phase[axis];
    const double k1 = kTwoPi / pocket_wavelength_rad, k2 = kTwoPi / ripple_wavelength_rad;
    return pocket_rad * std::sin(k1 * tx + p[0]) * std::cos(k1 * ty + p[1]) +
           ripple_rad * std::sin(k2 * tx + p[2]) * std::cos(k2 * ty + p[3]);
  }
  void apply(double& tx, double& ty) const {
    const double dx = field(0, tx, ty), dy = field(1, tx, ty);
    tx += dx;
    ty += dy;
  }
};

struct Row {
  const char* mechanization;
  synth::Plan plan;
  bool omit;
  const char* paper_b_km;
  const char* paper_t_km;
  double sum_b2 = 0, sum_t2 = 0, sum_b2_cal = 0, sum_pred2 = 0;
};

}  // namespace

int main(int argc, char** argv) {
  int trials = 10, frames = 20;
  std::uint64_t seed = 1;
  bool check = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--trials") && i + 1 < argc) trials = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) frames = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc) seed = std::strtoull(argv[++i], nullptr, 10);
    else if (!std::strcmp(argv[i], "--check")) check = true;
    else {
      std::fprintf(stderr, "usage: dss_calib_table5 [--trials N] [--frames F] [--seed S] [--check]\n");
      return 2;
    }
  }
  if (trials < 1 || frames < 1) return 2;
  Row rows[] = {{"Strapdown", synth::Plan::kStrapdown, false, "1.78", "1.75"},
                {"Strapdown", synth::Plan::kStrapdown, true, "-", "-"},
                {"Articulate", synth::Plan::kArticulate, false, "0.69", "1.29"},
                {"Articulate", synth::Plan::kArticulate, true, "0.30", "0.64"}};
  const ParamMask omit_mask = complement(level_unobservable_params());
  for (int t = 0; t < trials; ++t) {
    std::mt19937_64 rng(seed * 7919 + static_cast<std::uint64_t>(t));
    const Nonlinearity nl(rng);
    for (Row& row : rows) {
      synth::CampaignSpec spec;
      spec.plan = row.plan;
      spec.truth = synth::typical_errors();
      spec.frames_per_orientation = frames;
      spec.nonlinearity = [&nl](double& x, double& y) { nl.apply(x, y); };
      const Campaign cal = synth::make_campaign(spec, rng);
      // The hold-out: other headings and, strapdown, other inclinations (tilts of 8 deg along
      // the sensor axes instead of 10 deg between them), as a rover meets them.
      spec.heading_offset_deg = row.plan == synth::Plan::kStrapdown ? 45.0 : 30.0;
      spec.tilt_azimuth_deg = 0.0;
      spec.tilt_deg = 8.0;
      const Campaign hold = synth::make_campaign(spec, rng);
      CalibrationOptions o;
      if (row.omit) o.fit = omit_mask;
      CalibrationResult r;
      std::string err;
      if (!calibrate(cal, CalibrationParams{}, o, r, err)) {
        std::fprintf(stderr, "dss_calib_table5: %s\n", err.c_str());
        return 1;
      }
      const MetricsSummary m = evaluate_metrics(hold, r.fitted);
      row.sum_b2 += m.sigma_b_m * m.sigma_b_m;
      row.sum_t2 += m.sigma_t_m * m.sigma_t_m;
      row.sum_b2_cal += r.after.sigma_b_m * r.after.sigma_b_m;
      row.sum_pred2 += m.predicted_sigma_t_m * m.predicted_sigma_t_m;
    }
    std::fprintf(stderr, "dss_calib_table5: trial %d of %d done\n", t + 1, trials);
  }
  std::printf("Table 5 on simulated campaigns (%d instruments, %d frames per orientation, "
              "hold-out judged)\n\n", trials, frames);
  std::printf("| mechanization | parameters omitted | sigma_b hold-out [km] | sigma_T hold-out [km] "
              "| sigma_b on the calibration data [km] | noise alone sigma_T [km] | paper sigma_b / sigma_T [km] |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const Row& row : rows) {
    const double n = trials;
    std::printf("| %s | %s | %.2f | %.2f | %.2f | %.2f | %s / %s |\n", row.mechanization,
                row.omit ? "S, K_S, r_x2, r_y1, r_x3, r_y3" : "none",
                std::sqrt(row.sum_b2 / n) / 1e3, std::sqrt(row.sum_t2 / n) / 1e3,
                std::sqrt(row.sum_b2_cal / n) / 1e3, std::sqrt(row.sum_pred2 / n) / 1e3,
                row.paper_b_km, row.paper_t_km);
  }
  if (check) {
    const bool articulate_gains = rows[3].sum_b2 < rows[2].sum_b2;
    const bool strapdown_needs_all = rows[0].sum_b2 < rows[1].sum_b2;
    const bool articulate_beats_strapdown = rows[3].sum_b2 < rows[0].sum_b2;
    std::printf("\narticulate better without the inclination-dependent parameters: %s\n"
                "strapdown worse without them: %s\narticulate (omitted) better than strapdown: %s\n",
                articulate_gains ? "yes" : "NO", strapdown_needs_all ? "yes" : "NO",
                articulate_beats_strapdown ? "yes" : "NO");
    if (!articulate_gains || !strapdown_needs_all || !articulate_beats_strapdown) return 1;
  }
  return 0;
}

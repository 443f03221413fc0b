#include "sim/orientation_plan.hpp"

#include <cmath>

#include "sim/random.hpp"

namespace dss::sim {

bool parse_plan_kind(std::string_view name, PlanKind& out) {
  if (name == "random") out = PlanKind::kRandom;
  else if (name == "headings") out = PlanKind::kHeadings;
  else if (name == "strapdown") out = PlanKind::kStrapdown;
  else if (name == "articulate") out = PlanKind::kArticulate;
  else if (name == "spin") out = PlanKind::kSpin;
  else return false;
  return true;
}

std::vector<PlannedOrientation> make_plan(const PlanOptions& o) {
  Xoshiro256pp rng(o.seed);
  const NormalZiggurat& n01 = standard_normal();
  auto jitter = [&]() { return o.jitter_rad * (2.0 * rng.uniform() - 1.0); };
  std::vector<PlannedOrientation> plan;
  switch (o.kind) {
    case PlanKind::kRandom:
      for (int k = 0; k < o.orientations; ++k) {
        PlannedOrientation p;
        p.heading_rad = kTwoPi * rng.uniform();
        p.tilt.beta_rad = o.tilt_sigma_rad * n01(rng);
        p.tilt.gamma_rad = o.tilt_sigma_rad * n01(rng);
        plan.push_back(p);
      }
      break;
    case PlanKind::kHeadings:
      for (double h : o.headings_rad) {
        plan.push_back({h + jitter(), TiltAngles{o.tilt_rad + jitter(), jitter()}});
      }
      break;
    case PlanKind::kStrapdown:
      for (int h = 0; h < 4; ++h) {
        const double heading = 0.5 * kPi * h;
        plan.push_back({heading + jitter(), TiltAngles{jitter(), jitter()}});
        // About +y, +x, -y, -x of the unit: beta tilts about y, gamma about x (eq. 9).
        const double t = o.strapdown_tilt_rad;
        const TiltAngles tilts[4] = {{t, 0.0}, {0.0, t}, {-t, 0.0}, {0.0, -t}};
        for (const TiltAngles& tilt : tilts) {
          plan.push_back({heading + jitter(),
                          TiltAngles{tilt.beta_rad + jitter(), tilt.gamma_rad + jitter()}});
        }
      }
      break;
    case PlanKind::kArticulate:
      for (int h = 0; h < o.articulate_headings; ++h) {
        // Levelled by the mount to within the limit: a tilt uniform in the disc of that radius.
        const double r = o.articulate_max_tilt_rad * std::sqrt(rng.uniform());
        const double az = kTwoPi * rng.uniform();
        plan.push_back({kTwoPi * h / o.articulate_headings + jitter(),
                        TiltAngles{r * std::cos(az), r * std::sin(az)}});
      }
      break;
    case PlanKind::kSpin:
      for (std::size_t k = 0; k < o.spin_tilts_rad.size(); ++k) {
        // Each slope falls towards its own azimuth; the unit at heading h sees the fall line
        // at (azimuth - h) from its x axis.
        const double slope = o.spin_tilts_rad[k];
        const double fall_az = kTwoPi * rng.uniform();
        for (int h = 0; h < o.spin_headings; ++h) {
          const double heading = kTwoPi * h / o.spin_headings + jitter();
          const double rel = fall_az - heading;
          plan.push_back({heading, TiltAngles{slope * std::cos(rel), slope * std::sin(rel)}});
        }
      }
      break;
  }
  return plan;
}

}  // namespace dss::sim

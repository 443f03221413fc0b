#include "gravity/deflection_model.hpp"

#include <cmath>
#include <cstdlib>

#include "astro/earth_ephemeris.hpp"
#include "gravity/field_uncertainty.hpp"
#include "gravity/geoid_grid.hpp"

namespace dss::gravity {

namespace {

constexpr double kEarthGmM3S2 = 3.986004418e14;  // IERS 2010
// Kaula's rule for the Earth (Kaula 1966): coefficients of rms 1e-5 / n^2; EGM96 is complete to
// degree 360 (the 15' grid resolves it).
constexpr double kEarthKaula = 1e-5;
constexpr int kEarthDegree = 360;
// The degrees over which a field's own Kaula constant is measured: above the long wavelengths
// a body's history shapes, below the degrees its a priori constraint holds down.
constexpr int kKaulaFitLo = 10, kKaulaFitHi = 50;

// Passive rotations as in docs/conventions.md (R3(a) = [[c, s, 0], [-s, c, 0], [0, 0, 1]]).
Mat3 r1(double a) { Mat3 m; m << 1, 0, 0, 0, std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a); return m; }
Mat3 r2(double a) { Mat3 m; m << std::cos(a), 0, -std::sin(a), 0, 1, 0, std::sin(a), 0, std::cos(a); return m; }
Mat3 r3(double a) { Mat3 m; m << std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1; return m; }

// The lunar field's principal-axis frame from the Mean-Earth frame the IAU Moon model
// approximates (data/gravity/README.md): ME = R1(-0.2785") R2(-78.6944") R3(-67.8526") PA.
Mat3 moon_pa_from_me() {
  const Mat3 me_from_pa = r1(-0.2785 * kRadPerArcsec) * r2(-78.6944 * kRadPerArcsec) * r3(-67.8526 * kRadPerArcsec);
  return me_from_pa.transpose();
}

std::string env_or(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : std::string(fallback);
}

void finish_sigma(DeflectionEstimate& e, const Ellipsoid& surface) {
  e.sigma_arcsec = std::sqrt(e.commission_arcsec * e.commission_arcsec + e.omission_arcsec * e.omission_arcsec +
                             e.tide_unmodelled_arcsec * e.tide_unmodelled_arcsec);
  const double s = e.sigma_arcsec * kRadPerArcsec;
  e.sigma_north_m = s * meridian_radius_m(surface, e.lat_planetographic_rad);
  e.sigma_east_m = s * prime_vertical_radius_m(surface, e.lat_planetographic_rad);
}

class EarthGeoidModel final : public DeflectionModel {
 public:
  EarthGeoidModel() : DeflectionModel(astro::body(astro::BodyId::kEarth)) {}
  bool load(const std::string& path, std::string& error) { return grid_.load(path, error); }

  DeflectionEstimate at(double lat_rad, double lon_rad, double, const std::optional<astro::UtcTime>&) const override {
    const GeoidSample s = grid_.at(lat_rad, lon_rad, body().surface);
    DeflectionEstimate e;
    e.lat_planetographic_rad = lat_rad;
    e.xi_arcsec = s.xi_rad * kArcsecPerRad;
    e.eta_arcsec = s.eta_rad * kArcsecPerRad;
    e.undulation_m = s.height_m;
    e.omission_arcsec = omission_sigma_rad(kEarthKaula, kEarthDegree, body().surface.a_m) * kArcsecPerRad;
    finish_sigma(e, body().surface);
    return e;
  }
  std::string description() const override { return "EGM96 geoid, 15' grid (degree 360), slope of the geoid"; }

 private:
  GeoidGrid grid_;
};

class HarmonicBodyModel final : public DeflectionModel {
 public:
  HarmonicBodyModel(const astro::Body& b, std::shared_ptr<const ShaModel> model, int degree, const Mat3& c_model_f,
                    std::string name, bool earth_tide)
      : DeflectionModel(b),
        field_(model, degree, b.rotation_rate_rad_per_s, b.surface, c_model_f),
        name_(std::move(name)),
        earth_tide_(earth_tide) {
    const int n = field_.harmonic().degree();
    commission_arcsec_ = commission_sigma_rad(*model, n) * kArcsecPerRad;
    kaula_ = kaula_constant(*model, kKaulaFitLo, kKaulaFitHi);
    omission_arcsec_ = omission_sigma_rad(kaula_, n, model->radius_m) * kArcsecPerRad;
  }

  DeflectionEstimate at(double lat_rad, double lon_rad, double h_m,
                        const std::optional<astro::UtcTime>& utc) const override {
    DeflectionEstimate e;
    const Ellipsoid& s = body().surface;
    const double lat_g = body().planetocentric_latitude ? astro::planetographic_from_planetocentric_rad(s, lat_rad, h_m)
                                                        : lat_rad;
    e.lat_planetographic_rad = lat_g;
    const VerticalDeflection still = field_.at(lat_g, lon_rad, h_m);
    VerticalDeflection d = still;
    if (earth_tide_ && utc) {
      const Vec3 r_f = position_f_from_geodetic(s, lat_g, lon_rad, h_m);
      d = field_.at(lat_g, lon_rad, h_m, tidal_acceleration(r_f, earth_position_f(*utc), kEarthGmM3S2));
      e.tide_modelled = true;
      e.tide_xi_arcsec = (d.xi_rad - still.xi_rad) * kArcsecPerRad;
      e.tide_eta_arcsec = (d.eta_rad - still.eta_rad) * kArcsecPerRad;
    } else if (earth_tide_) {
      e.tide_unmodelled_arcsec = max_tide_arcsec();
    }
    e.xi_arcsec = d.xi_rad * kArcsecPerRad;
    e.eta_arcsec = d.eta_rad * kArcsecPerRad;
    e.undulation_m = field_.undulation_m(lat_g, lon_rad);
    e.commission_arcsec = commission_arcsec_;
    e.omission_arcsec = omission_arcsec_;
    finish_sigma(e, s);
    return e;
  }

  std::string description() const override {
    return name_ + " degree " + std::to_string(field_.harmonic().degree()) + " + centrifugal" +
           (earth_tide_ ? " + Earth's tide" : "");
  }
  const FieldDeflection* field() const override { return &field_; }

 private:
  // The Earth's centre in the body-fixed frame at a UTC instant.
  Vec3 earth_position_f(const astro::UtcTime& utc) const {
    astro::JulianDate tdb;
    astro::utc_to_tdb(utc, tdb);
    const Vec3 from_body_au = astro::earth_state(tdb).pos_bary_au - body().state(tdb).pos_bary_au;
    return astro::c_fi_from_pole(body().pole(tdb)) * from_body_au * astro::kAuM;
  }
  // The tide's largest tilt, 3/2 GM_E R / (d^3 g) at the mean Earth-Moon distance.
  double max_tide_arcsec() const {
    constexpr double kMeanDistanceM = 384400e3;
    const double r = body().surface.a_m;
    const double g = field_.harmonic().model().gm_m3_s2 / (r * r);
    return 1.5 * kEarthGmM3S2 * r / (kMeanDistanceM * kMeanDistanceM * kMeanDistanceM * g) * kArcsecPerRad;
  }

  FieldDeflection field_;
  std::string name_;
  bool earth_tide_;
  double commission_arcsec_ = 0.0, omission_arcsec_ = 0.0, kaula_ = 0.0;
};

std::unique_ptr<DeflectionModel> load_harmonic(astro::BodyId id, const std::string& file, const std::string& name,
                                               int max_degree, std::string& error) {
  auto model = std::make_shared<ShaModel>();
  if (!load_sha_file(file, *model, error)) return nullptr;
  const int degree = max_degree > 0 ? max_degree : model->degree;
  const bool moon = id == astro::BodyId::kMoon;
  return std::make_unique<HarmonicBodyModel>(astro::body(id), model, degree,
                                             moon ? moon_pa_from_me() : Mat3(Mat3::Identity()), name, moon);
}

}  // namespace

GravityPaths default_gravity_paths() {
  return GravityPaths{env_or("DSS_GRAVITY_DIR", DSS_GRAVITY_DIR), env_or("DSS_GEOID_GRID", DSS_GEOID_GRID)};
}

std::unique_ptr<DeflectionModel> load_deflection_model(astro::BodyId body, const GravityPaths& paths,
                                                       int max_degree, std::string& error) {
  switch (body) {
    case astro::BodyId::kMars:
      return load_harmonic(body, paths.fields_dir + "/jgmro_120f_sha.tab", "JGMRO_120F", max_degree, error);
    case astro::BodyId::kMoon:
      return load_harmonic(body, paths.fields_dir + "/jgl165p1.sha", "JGL165P1", max_degree, error);
    case astro::BodyId::kEarth: break;
  }
  auto earth = std::make_unique<EarthGeoidModel>();
  if (!earth->load(paths.geoid_grid, error)) return nullptr;
  return earth;
}

}  // namespace dss::gravity

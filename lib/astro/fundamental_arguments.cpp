#include "astro/fundamental_arguments.hpp"

#include <cmath>

#include "core/types.hpp"

namespace dss::astro::fa {

namespace {
constexpr double kTurnArcsec = 1296000.0;
double arcsec_poly(double a0, double a1, double a2, double a3, double a4, double t) {
  return std::fmod(a0 + t * (a1 + t * (a2 + t * (a3 + t * a4))), kTurnArcsec) * kRadPerArcsec;
}
double linear(double a0, double a1, double t) { return std::fmod(a0 + a1 * t, kTwoPi); }
}  // namespace

double mean_anomaly_moon(double t) {
  return arcsec_poly(485868.249036, 1717915923.2178, 31.8792, 0.051635, -0.00024470, t);
}
double mean_anomaly_sun(double t) {
  return arcsec_poly(1287104.793048, 129596581.0481, -0.5532, 0.000136, -0.00001149, t);
}
double mean_argument_latitude_moon(double t) {
  return arcsec_poly(335779.526232, 1739527262.8478, -12.7512, -0.001037, 0.00000417, t);
}
double mean_elongation_moon_sun(double t) {
  return arcsec_poly(1072260.703692, 1602961601.2090, -6.3706, 0.006593, -0.00003169, t);
}
double mean_longitude_node_moon(double t) {
  return arcsec_poly(450160.398036, -6962890.5431, 7.4722, 0.007702, -0.00005939, t);
}
double mean_longitude_mercury(double t) { return linear(4.402608842, 2608.7903141574, t); }
double mean_longitude_venus(double t) { return linear(3.176146697, 1021.3285546211, t); }
double mean_longitude_earth(double t) { return linear(1.753470314, 628.3075849991, t); }
double mean_longitude_mars(double t) { return linear(6.203480913, 334.0612426700, t); }
double mean_longitude_jupiter(double t) { return linear(0.599546497, 52.9690962641, t); }
double mean_longitude_saturn(double t) { return linear(0.874016757, 21.3299104960, t); }
double mean_longitude_uranus(double t) { return linear(5.481293872, 7.4781598567, t); }
double general_precession_longitude(double t) { return (0.024381750 + 0.00000538691 * t) * t; }

}  // namespace dss::astro::fa

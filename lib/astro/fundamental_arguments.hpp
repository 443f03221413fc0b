#pragma once
// Fundamental arguments of the IERS Conventions 2003/2010 (Simon et al. 1994; Souchay et al.
// 1999), t in Julian centuries of TT since J2000.0, results in radians.
namespace dss::astro::fa {

double mean_anomaly_moon(double t);         // l
double mean_anomaly_sun(double t);          // l'
double mean_argument_latitude_moon(double t);  // F
double mean_elongation_moon_sun(double t);  // D
double mean_longitude_node_moon(double t);  // Omega
double mean_longitude_mercury(double t);
double mean_longitude_venus(double t);
double mean_longitude_earth(double t);
double mean_longitude_mars(double t);
double mean_longitude_jupiter(double t);
double mean_longitude_saturn(double t);
double mean_longitude_uranus(double t);
double general_precession_longitude(double t);  // p_A

}  // namespace dss::astro::fa

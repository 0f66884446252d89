#include "model/geodesy.h"

#include <cmath>

namespace glider::model {
namespace {
constexpr double kA = 6378137.0;              // WGS-84 semi-major axis, m
constexpr double kE2 = 6.69437999014e-3;      // first eccentricity squared
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

// Meridional (north) and prime-vertical (east, times cos(lat)) radii at latitude lat (rad).
void radii(double lat, double& r_north, double& r_east) {
  const double s = std::sin(lat);
  const double w = std::sqrt(1.0 - kE2 * s * s);
  r_north = kA * (1.0 - kE2) / (w * w * w);
  r_east = kA / w * std::cos(lat);
}
}  // namespace

Eigen::Vector2d geodetic_to_local(const GeoOrigin& origin, double lat_deg, double lon_deg) {
  double rn = 0.0, re = 0.0;
  radii(origin.lat_deg * kDegToRad, rn, re);
  double dlon = lon_deg - origin.lon_deg;
  if (dlon > 180.0) dlon -= 360.0;
  if (dlon < -180.0) dlon += 360.0;
  return {(lat_deg - origin.lat_deg) * kDegToRad * rn, dlon * kDegToRad * re};
}

void local_to_geodetic(const GeoOrigin& origin, const Eigen::Vector2d& north_east, double& lat_deg,
                       double& lon_deg) {
  double rn = 0.0, re = 0.0;
  radii(origin.lat_deg * kDegToRad, rn, re);
  lat_deg = origin.lat_deg + north_east.x() / rn / kDegToRad;
  lon_deg = origin.lon_deg + north_east.y() / re / kDegToRad;
  if (lon_deg > 180.0) lon_deg -= 360.0;
  if (lon_deg < -180.0) lon_deg += 360.0;
}

}  // namespace glider::model

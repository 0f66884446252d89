#pragma once
// Geodetic latitude/longitude <-> a local tangent plane (north, east, in m) about an origin, on the
// WGS-84 ellipsoid with the radii of curvature at the origin. A glider's mission spans tens of km:
// at 20 km from the origin the flat-plane error is below 0.1 m, far under a GPS fix's.
#include <Eigen/Core>

namespace glider::model {

struct GeoOrigin {
  double lat_deg = 0.0;  // degrees north
  double lon_deg = 0.0;  // degrees east
};

// (north, east) in m of a point relative to the origin.
Eigen::Vector2d geodetic_to_local(const GeoOrigin& origin, double lat_deg, double lon_deg);
// The inverse: latitude and longitude (degrees) of (north, east) metres from the origin.
void local_to_geodetic(const GeoOrigin& origin, const Eigen::Vector2d& north_east, double& lat_deg,
                       double& lon_deg);

}  // namespace glider::model

#pragma once
// A receiver's fix (drivers/gps) as the estimator takes it: north-east metres in the mission's
// local tangent plane (model/geodesy.h). Without a mission origin the first valid fix becomes the
// origin, so that the flat-plane approximation holds around where the vehicle is.
#include "drivers/gps/gps_source.h"
#include "estimator/estimator.h"
#include "model/geodesy.h"

namespace glider::firmware {

class GpsInput {
 public:
  GpsInput() = default;
  explicit GpsInput(const model::GeoOrigin& origin) : origin_(origin), have_origin_(true) {}

  // False for a fix that is not valid (no measurement then).
  bool to_measurement(const drivers::GpsFix& fix, estimator::GpsMeasurement& out);
  bool has_origin() const { return have_origin_; }
  const model::GeoOrigin& origin() const { return origin_; }

 private:
  model::GeoOrigin origin_;
  bool have_origin_ = false;
};

}  // namespace glider::firmware

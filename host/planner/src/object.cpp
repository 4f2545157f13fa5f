#include "pushgrasp/planner/object.hpp"

#include <cmath>
#include <stdexcept>

#include "numeric.hpp"

namespace pushgrasp::planner {

using detail::fmt;

void validate(const Object& object) {
  if (!(object.mass > 0.0) || !std::isfinite(object.mass)) {
    throw std::invalid_argument("mass: must be finite and > 0 kg (got " + fmt(object.mass) + ")");
  }
  if (!(object.floor_friction > 0.0) || !std::isfinite(object.floor_friction)) {
    throw std::invalid_argument("floor_friction: must be finite and > 0 (got " +
                                fmt(object.floor_friction) + ")");
  }
  if (!(object.contact_friction >= 0.0) || !std::isfinite(object.contact_friction)) {
    throw std::invalid_argument("contact_friction: must be finite and >= 0 (got " +
                                fmt(object.contact_friction) + ")");
  }
}

Wrench LimitSurface::wrenchForTwist(const Twist2& v) const {
  const double fx = f_max * f_max * v.vx;
  const double fy = f_max * f_max * v.vy;
  const double tz = m_max * m_max * v.omega;
  const double q = v.vx * fx + v.vy * fy + v.omega * tz;
  if (!(q > 0.0)) return {};
  const double k = 1.0 / std::sqrt(q);
  return {k * fx, k * fy, k * tz};
}

double LimitSurface::normalisedLoad(const Wrench& w) const {
  return (w.fx * w.fx + w.fy * w.fy) / (f_max * f_max) + (w.tau * w.tau) / (m_max * m_max);
}

LimitSurface limitSurface(const Object& object, double gravity) {
  const double normal_force = object.floor_friction * object.mass * gravity;
  return {normal_force, normal_force * object.shape.meanDistance()};
}

}  // namespace pushgrasp::planner

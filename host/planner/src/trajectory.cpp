#include "pushgrasp/planner/trajectory.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "numeric.hpp"

namespace pushgrasp::planner {

namespace {

using detail::fmt;
using detail::gaussLegendre;

void requirePositive(double v, const char* field, const char* unit) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(std::string(field) + ": must be finite and > 0 " + unit +
                                " (got " + fmt(v) + ")");
  }
}

void requireFinite(double v, const std::string& field) {
  if (!std::isfinite(v)) throw std::invalid_argument(field + ": must be a finite number");
}

// Natural cubic spline through (t_i, y_i): y = a + b h + c h² + d h³ on [t_i, t_{i+1}].
struct Spline {
  std::vector<double> t, a, b, c, d;

  void build(const std::vector<double>& ts, const std::vector<double>& ys) {
    const std::size_t n = ts.size();
    t = ts;
    a = ys;
    b.assign(n, 0.0);
    c.assign(n, 0.0);
    d.assign(n, 0.0);
    if (n < 3) {
      b[0] = (ys[1] - ys[0]) / (ts[1] - ts[0]);
      b[1] = b[0];
      return;
    }
    std::vector<double> h(n - 1), alpha(n, 0.0), l(n, 1.0), mu(n, 0.0), z(n, 0.0);
    for (std::size_t i = 0; i + 1 < n; ++i) h[i] = ts[i + 1] - ts[i];
    for (std::size_t i = 1; i + 1 < n; ++i) {
      alpha[i] = 3.0 / h[i] * (ys[i + 1] - ys[i]) - 3.0 / h[i - 1] * (ys[i] - ys[i - 1]);
    }
    for (std::size_t i = 1; i + 1 < n; ++i) {
      l[i] = 2.0 * (ts[i + 1] - ts[i - 1]) - h[i - 1] * mu[i - 1];
      mu[i] = h[i] / l[i];
      z[i] = (alpha[i] - h[i - 1] * z[i - 1]) / l[i];
    }
    for (std::size_t j = n - 1; j-- > 0;) {
      c[j] = z[j] - mu[j] * c[j + 1];
      b[j] = (ys[j + 1] - ys[j]) / h[j] - h[j] * (c[j + 1] + 2.0 * c[j]) / 3.0;
      d[j] = (c[j + 1] - c[j]) / (3.0 * h[j]);
    }
  }
  std::size_t segment(double x) const {
    const auto it = std::upper_bound(t.begin(), t.end(), x);
    std::size_t i = it == t.begin() ? 0 : static_cast<std::size_t>(it - t.begin()) - 1;
    return std::min(i, t.size() - 2);
  }
  double value(double x) const {
    const std::size_t i = segment(x);
    const double h = x - t[i];
    return a[i] + h * (b[i] + h * (c[i] + h * d[i]));
  }
  double slope(double x) const {
    const std::size_t i = segment(x);
    const double h = x - t[i];
    return b[i] + h * (2.0 * c[i] + 3.0 * h * d[i]);
  }
};

}  // namespace

struct Trajectory::Impl {
  enum class Kind { Line, Curve, Waypoints } kind = Kind::Line;
  // Line
  Vec2 direction{1.0, 0.0};
  double speed = 0.0;
  // Curve y = f(x), x ∈ [0, x_end]
  std::vector<double> poly;  // shifted coefficients (p(0) removed), empty for a sinusoid
  double amplitude = 0.0, wavenumber = 0.0;
  double x_end = 0.0;
  static constexpr int kSegments = 512;
  std::vector<double> arc;  // arc length at x = k · x_end / kSegments
  // Waypoints
  Spline sx, sy, stheta;

  double f(double x) const {
    if (poly.empty()) return amplitude * std::sin(wavenumber * x);
    double acc = 0.0;
    for (std::size_t k = poly.size(); k-- > 0;) acc = acc * x + poly[k];
    return acc;
  }
  double df(double x) const {
    if (poly.empty()) return amplitude * wavenumber * std::cos(wavenumber * x);
    double acc = 0.0;
    for (std::size_t k = poly.size(); k-- > 1;) acc = acc * x + static_cast<double>(k) * poly[k];
    return acc;
  }
  double curveSpeed(double x) const { return std::hypot(1.0, df(x)); }  // ds/dx

  void buildArc() {
    arc.assign(kSegments + 1, 0.0);
    const double dx = x_end / kSegments;
    // Each table step integrated on 4 sub-pieces: the slope of a sinusoid of short
    // wavelength varies quickly.
    for (int k = 0; k < kSegments; ++k) {
      double acc = 0.0;
      for (int q = 0; q < 4; ++q) {
        const double x0 = (k + q / 4.0) * dx, x1 = (k + (q + 1) / 4.0) * dx;
        acc += gaussLegendre([this](double x) { return curveSpeed(x); }, x0, x1);
      }
      arc[static_cast<std::size_t>(k) + 1] = arc[static_cast<std::size_t>(k)] + acc;
    }
  }
  // x at arc length s: table segment, then Newton on ∫ √(1+f'²) dx = s.
  double xOfArc(double s) const {
    s = std::clamp(s, 0.0, arc.back());
    const auto it = std::upper_bound(arc.begin(), arc.end(), s);
    int k = static_cast<int>(it - arc.begin()) - 1;
    k = std::clamp(k, 0, kSegments - 1);
    const double dx = x_end / kSegments;
    const double x0 = k * dx;
    const double base = arc[static_cast<std::size_t>(k)];
    double x = std::clamp(x0 + (s - base) / curveSpeed(x0), x0, x0 + dx);
    for (int i = 0; i < 6; ++i) {
      const double g = base + gaussLegendre([this](double u) { return curveSpeed(u); }, x0, x) - s;
      const double step = g / curveSpeed(x);
      x = std::clamp(x - step, x0, x0 + dx);
      if (std::abs(step) < 1e-15) break;
    }
    return x;
  }
};

Trajectory::Trajectory() : Trajectory(LineSpec{}) {}

Trajectory::Trajectory(TrajectorySpec spec) : spec_(std::move(spec)) {
  auto impl = std::make_shared<Impl>();
  if (const auto* line = std::get_if<LineSpec>(&spec_)) {
    requirePositive(line->length, "length", "m");
    requirePositive(line->speed, "speed", "m/s");
    requireFinite(line->heading, "heading");
    impl->kind = Impl::Kind::Line;
    impl->direction = {std::cos(line->heading), std::sin(line->heading)};
    impl->speed = line->speed;
    path_length_ = line->length;
    duration_ = line->length / line->speed;
  } else if (const auto* poly = std::get_if<PolynomialSpec>(&spec_)) {
    if (poly->coefficients.empty()) {
      throw std::invalid_argument("coefficients: need at least one coefficient (ascending powers of x)");
    }
    for (std::size_t k = 0; k < poly->coefficients.size(); ++k) {
      requireFinite(poly->coefficients[k], "coefficients[" + std::to_string(k) + "]");
    }
    requirePositive(poly->length, "length", "m");
    requirePositive(poly->speed, "speed", "m/s");
    impl->kind = Impl::Kind::Curve;
    impl->poly = poly->coefficients;
    impl->poly[0] = 0.0;
    if (impl->poly.size() == 1) impl->poly.push_back(0.0);
    impl->x_end = poly->length;
    impl->speed = poly->speed;
    impl->buildArc();
    path_length_ = impl->arc.back();
    duration_ = path_length_ / poly->speed;
  } else if (const auto* sine = std::get_if<SinusoidSpec>(&spec_)) {
    requireFinite(sine->amplitude, "amplitude");
    requirePositive(sine->wavelength, "wavelength", "m");
    requirePositive(sine->length, "length", "m");
    requirePositive(sine->speed, "speed", "m/s");
    impl->kind = Impl::Kind::Curve;
    impl->amplitude = sine->amplitude;
    impl->wavenumber = 2.0 * kPi / sine->wavelength;
    impl->x_end = sine->length;
    impl->speed = sine->speed;
    impl->buildArc();
    path_length_ = impl->arc.back();
    duration_ = path_length_ / sine->speed;
  } else {
    const auto& wp = std::get<WaypointsSpec>(spec_).waypoints;
    if (wp.size() < 2) {
      throw std::invalid_argument("waypoints: need at least 2 timed poses (got " +
                                  std::to_string(wp.size()) + ")");
    }
    std::vector<double> ts, xs, ys, th;
    for (std::size_t i = 0; i < wp.size(); ++i) {
      const std::string f = "waypoints[" + std::to_string(i) + "]";
      requireFinite(wp[i].t, f + ".t");
      requireFinite(wp[i].pose.x, f + ".x");
      requireFinite(wp[i].pose.y, f + ".y");
      requireFinite(wp[i].pose.theta, f + ".theta");
      if (i == 0 && wp[i].t != 0.0) {
        throw std::invalid_argument(f + ".t: the first waypoint must be at t = 0 s (got " + fmt(wp[i].t) + ")");
      }
      if (i > 0 && !(wp[i].t > wp[i - 1].t)) {
        throw std::invalid_argument(f + ".t: times must increase strictly (got " + fmt(wp[i].t) +
                                    " after " + fmt(wp[i - 1].t) + ")");
      }
      ts.push_back(wp[i].t);
      xs.push_back(wp[i].pose.x);
      ys.push_back(wp[i].pose.y);
      // Unwrap θ so that the spline turns the short way between waypoints.
      th.push_back(i == 0 ? wp[i].pose.theta
                          : th.back() + wrapAngle(wp[i].pose.theta - wp[i - 1].pose.theta));
    }
    impl->kind = Impl::Kind::Waypoints;
    impl->sx.build(ts, xs);
    impl->sy.build(ts, ys);
    impl->stheta.build(ts, th);
    duration_ = ts.back();
    double len = 0.0;
    for (std::size_t i = 0; i + 1 < ts.size(); ++i) {
      for (int q = 0; q < 8; ++q) {
        const double h = (ts[i + 1] - ts[i]) / 8.0;
        const double a = ts[i] + q * h;
        len += gaussLegendre(
            [&](double t) { return std::hypot(impl->sx.slope(t), impl->sy.slope(t)); }, a, a + h);
      }
    }
    path_length_ = len;
  }
  impl_ = std::move(impl);
}

Pose2 Trajectory::pose(double t) const {
  t = std::clamp(t, 0.0, duration_);
  const Impl& m = *impl_;
  switch (m.kind) {
    case Impl::Kind::Line: {
      const double s = m.speed * t;
      return {s * m.direction.x, s * m.direction.y, 0.0};
    }
    case Impl::Kind::Curve: {
      const double x = m.xOfArc(m.speed * t);
      return {x, m.f(x), 0.0};
    }
    case Impl::Kind::Waypoints:
      return {m.sx.value(t), m.sy.value(t), m.stheta.value(t)};
  }
  return {};
}

Twist2 Trajectory::velocity(double t) const {
  t = std::clamp(t, 0.0, duration_);
  const Impl& m = *impl_;
  switch (m.kind) {
    case Impl::Kind::Line:
      return {m.speed * m.direction.x, m.speed * m.direction.y, 0.0};
    case Impl::Kind::Curve: {
      const double x = m.xOfArc(m.speed * t);
      const double slope = m.df(x);
      const double vx = m.speed / std::hypot(1.0, slope);
      return {vx, slope * vx, 0.0};
    }
    case Impl::Kind::Waypoints:
      return {m.sx.slope(t), m.sy.slope(t), m.stheta.slope(t)};
  }
  return {};
}

Twist2 Trajectory::bodyVelocity(double t) const {
  const Twist2 w = velocity(t);
  const double theta = pose(t).theta;
  const Vec2 v = rotate(Vec2{w.vx, w.vy}, -theta);
  return {v.x, v.y, w.omega};
}

std::vector<double> Trajectory::sampleTimes(std::size_t count) const {
  count = std::max<std::size_t>(count, 2);
  std::vector<double> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    out[i] = duration_ * static_cast<double>(i) / static_cast<double>(count - 1);
  }
  return out;
}

}  // namespace pushgrasp::planner

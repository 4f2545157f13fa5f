#include "pushgrasp/planner/shape.hpp"

#include <boost/math/special_functions/ellint_2.hpp>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "numeric.hpp"

namespace pushgrasp::planner {

namespace {

using detail::fmt;

double wrapArc(double s, double perimeter) {
  double r = std::fmod(s, perimeter);
  if (r < 0.0) r += perimeter;
  if (r >= perimeter) r = 0.0;
  return r;
}

// ∫_{t0}^{t1} r dt' along the line at distance h from the origin, r = √(h² + t²):
// primitive of the fan-triangle integral ∬ ‖p‖ dA = (h/6)[t√(h²+t²) + h² asinh(t/h)].
double fanPrimitive(double h, double t) {
  if (h <= 0.0) return 0.0;
  return h / 6.0 * (t * std::hypot(h, t) + h * h * std::asinh(t / h));
}

double pointSegmentDistance(Vec2 p, Vec2 a, Vec2 b, double* u_out) {
  const Vec2 d = b - a;
  const double len2 = dot(d, d);
  double u = len2 > 0.0 ? dot(p - a, d) / len2 : 0.0;
  u = std::clamp(u, 0.0, 1.0);
  if (u_out != nullptr) *u_out = u;
  return norm(p - (a + u * d));
}

bool segmentsIntersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  auto orient = [](Vec2 p, Vec2 q, Vec2 r) { return cross(q - p, r - p); };
  const double o1 = orient(a, b, c), o2 = orient(a, b, d);
  const double o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0)))
    return true;
  auto onSeg = [](Vec2 p, Vec2 q, Vec2 r) {  // r on segment pq, given collinear
    return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
           r.y <= std::max(p.y, q.y);
  };
  return (o1 == 0 && onSeg(a, b, c)) || (o2 == 0 && onSeg(a, b, d)) ||
         (o3 == 0 && onSeg(c, d, a)) || (o4 == 0 && onSeg(c, d, b));
}

}  // namespace

// Arc length of the ellipse (a cos t, b sin t) on a uniform grid of the parameter t.
struct Shape::EllipseTable {
  static constexpr int kSegments = 256;
  double a = 0.0, b = 0.0;
  double dt = 0.0;
  std::array<double, kSegments + 1> s{};  // s[k] = arc length at t = k·dt

  double speed(double t) const {
    const double st = std::sin(t), ct = std::cos(t);
    return std::sqrt(a * a * st * st + b * b * ct * ct);
  }
  double integrate(double t0, double t1) const {
    return detail::gaussLegendre([this](double t) { return speed(t); }, t0, t1);
  }
  void build(double ax, double by) {
    a = ax;
    b = by;
    dt = 2.0 * kPi / kSegments;
    s[0] = 0.0;
    for (int k = 0; k < kSegments; ++k) {
      s[static_cast<std::size_t>(k) + 1] = s[static_cast<std::size_t>(k)] + integrate(k * dt, (k + 1) * dt);
    }
  }
  double perimeter() const { return s[kSegments]; }
  // Arc length at parameter t ∈ [0, 2π).
  double arcOfParameter(double t) const {
    int k = static_cast<int>(std::floor(t / dt));
    k = std::clamp(k, 0, kSegments - 1);
    return s[static_cast<std::size_t>(k)] + integrate(k * dt, t);
  }
  // Parameter t of arc length s ∈ [0, perimeter): segment by bisection, then Newton.
  double parameterOfArc(double arc) const {
    const auto it = std::upper_bound(s.begin(), s.end(), arc);
    int k = static_cast<int>(it - s.begin()) - 1;
    k = std::clamp(k, 0, kSegments - 1);
    const double t0 = k * dt;
    const double base = s[static_cast<std::size_t>(k)];
    double t = t0 + (arc - base) / speed(t0);
    t = std::clamp(t, t0, t0 + dt);
    for (int it_n = 0; it_n < 4; ++it_n) {
      const double f = base + integrate(t0, t) - arc;
      const double v = speed(t);
      if (v <= 0.0) break;
      const double step = f / v;
      t = std::clamp(t - step, t0, t0 + dt);
      if (std::abs(step) < 1e-15) break;
    }
    return t;
  }
  // Parameter of the point closest to p: coarse grid, then Newton on the derivative of the
  // squared distance.
  double closestParameter(Vec2 p) const {
    double best_t = 0.0, best_d = std::numeric_limits<double>::infinity();
    for (int k = 0; k < kSegments; ++k) {
      const double t = k * dt;
      const double d = std::hypot(a * std::cos(t) - p.x, b * std::sin(t) - p.y);
      if (d < best_d) {
        best_d = d;
        best_t = t;
      }
    }
    double t = best_t;
    for (int it = 0; it < 20; ++it) {
      const double c = std::cos(t), sn = std::sin(t);
      const double ex = a * c - p.x, ey = b * sn - p.y;
      const double g = -ex * a * sn + ey * b * c;  // ½ d/dt ‖e‖²
      const double h = a * a * sn * sn + b * b * c * c - ex * a * c - ey * b * sn;
      if (h <= 0.0) break;
      const double step = std::clamp(g / h, -dt, dt);
      t -= step;
      if (std::abs(step) < 1e-15) break;
    }
    t = std::fmod(t, 2.0 * kPi);
    if (t < 0.0) t += 2.0 * kPi;
    return t;
  }
};

Shape::Shape() {
  kind_ = ShapeKind::Circle;
  const double r = 0.1;
  semi_axes_ = {r, r};
  area_ = kPi * r * r;
  perimeter_ = 2.0 * kPi * r;
  distance_integral_ = 2.0 * kPi * r * r * r / 3.0;
  bounding_radius_ = r;
}

Shape Shape::polygon(std::span<const Vec2> input) {
  const std::size_t n = input.size();
  if (n < 3) {
    throw std::invalid_argument("vertices: a polygon needs at least 3 vertices (got " +
                                std::to_string(n) + ")");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(input[i].x) || !std::isfinite(input[i].y)) {
      throw std::invalid_argument("vertices[" + std::to_string(i) + "]: must be finite numbers");
    }
    if (input[i] == input[(i + 1) % n]) {
      throw std::invalid_argument("vertices[" + std::to_string(i) + "]: repeats the next vertex");
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
      if (adjacent) continue;
      if (segmentsIntersect(input[i], input[(i + 1) % n], input[j], input[(j + 1) % n])) {
        throw std::invalid_argument("vertices: edges " + std::to_string(i) + " and " +
                                    std::to_string(j) +
                                    " intersect; the polygon must be simple");
      }
    }
  }
  // Signed area and centroid relative to the first vertex (better conditioned).
  const Vec2 o = input[0];
  double a2 = 0.0;
  Vec2 c{};
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p = input[i] - o, q = input[(i + 1) % n] - o;
    const double w = cross(p, q);
    a2 += w;
    c = c + w * (p + q);
  }
  if (!(std::abs(a2) > 0.0)) throw std::invalid_argument("vertices: the polygon has zero area");

  Shape sh;
  sh.kind_ = ShapeKind::Polygon;
  sh.semi_axes_ = {};
  sh.source_centroid_ = o + (1.0 / (3.0 * a2)) * c;
  sh.vertices_.resize(n);
  for (std::size_t i = 0; i < n; ++i) sh.vertices_[i] = input[i] - sh.source_centroid_;
  if (a2 < 0.0) std::reverse(sh.vertices_.begin(), sh.vertices_.end());
  const auto& v = sh.vertices_;

  sh.area_ = 0.0;
  Vec2 cc{};
  sh.vertex_s_.assign(n, 0.0);
  double s = 0.0;
  double integral = 0.0;
  sh.bounding_radius_ = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p = v[i], q = v[(i + 1) % n];
    const double w = cross(p, q);
    sh.area_ += 0.5 * w;
    cc = cc + w * (p + q);
    sh.vertex_s_[i] = s;
    const double len = norm(q - p);
    s += len;
    sh.bounding_radius_ = std::max(sh.bounding_radius_, norm(p));
    // Fan triangle (0, p, q): ∬ r dA, signed by the triangle's orientation.
    const Vec2 u = (1.0 / len) * (q - p);
    const double h = std::abs(cross(p, u));
    const double sign = w > 0.0 ? 1.0 : (w < 0.0 ? -1.0 : 0.0);
    integral += sign * (fanPrimitive(h, dot(q, u)) - fanPrimitive(h, dot(p, u)));
  }
  sh.perimeter_ = s;
  sh.centroid_ = (1.0 / (6.0 * sh.area_)) * cc;
  sh.distance_integral_ = integral;
  // Every vertex where the boundary turns is a corner.
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 e0 = v[i] - v[(i + n - 1) % n], e1 = v[(i + 1) % n] - v[i];
    const double turn = std::atan2(cross(e0, e1), dot(e0, e1));
    if (std::abs(turn) > 1e-9) sh.corner_s_.push_back(sh.vertex_s_[i]);
  }
  return sh;
}

Shape Shape::ellipse(double ax, double by) {
  if (!(ax > 0.0) || !(by > 0.0) || !std::isfinite(ax) || !std::isfinite(by)) {
    throw std::invalid_argument("semi_axes: both must be finite and > 0 m (got [" + fmt(ax) +
                                ", " + fmt(by) + "])");
  }
  Shape sh;
  sh.kind_ = ShapeKind::Ellipse;
  sh.vertices_.clear();
  sh.corner_s_.clear();
  sh.semi_axes_ = {ax, by};
  auto table = std::make_shared<EllipseTable>();
  table->build(ax, by);
  sh.table_ = table;
  sh.area_ = kPi * ax * by;
  sh.centroid_ = {};
  const double big = std::max(ax, by), small = std::min(ax, by);
  const double k = std::sqrt(1.0 - (small * small) / (big * big));
  const double e2 = boost::math::ellint_2(k);  // complete, modulus k
  sh.perimeter_ = 4.0 * big * e2;
  // ∬‖p‖dA with x = a ρ cos t, y = b ρ sin t: (ab/3)∫₀^{2π}√(a²cos²t + b²sin²t) dt
  // = (ab/3) · 4·max(a,b)·E(k).
  sh.distance_integral_ = ax * by / 3.0 * 4.0 * big * e2;
  sh.bounding_radius_ = big;
  return sh;
}

Shape Shape::circle(double r) {
  if (!(r > 0.0) || !std::isfinite(r)) {
    throw std::invalid_argument("radius: must be finite and > 0 m (got " + fmt(r) + ")");
  }
  Shape sh{};
  sh.kind_ = ShapeKind::Circle;
  sh.semi_axes_ = {r, r};
  sh.area_ = kPi * r * r;
  sh.perimeter_ = 2.0 * kPi * r;
  sh.distance_integral_ = 2.0 * kPi * r * r * r / 3.0;
  sh.bounding_radius_ = r;
  return sh;
}

Vec2 Shape::point(double s) const {
  s = wrapArc(s, perimeter_);
  switch (kind_) {
    case ShapeKind::Polygon: {
      const auto it = std::upper_bound(vertex_s_.begin(), vertex_s_.end(), s);
      const std::size_t i = static_cast<std::size_t>(it - vertex_s_.begin()) - 1;
      const Vec2 p = vertices_[i], q = vertices_[(i + 1) % vertices_.size()];
      const double len = norm(q - p);
      return p + ((s - vertex_s_[i]) / len) * (q - p);
    }
    case ShapeKind::Ellipse: {
      const double t = table_->parameterOfArc(s);
      return {semi_axes_.x * std::cos(t), semi_axes_.y * std::sin(t)};
    }
    case ShapeKind::Circle: {
      const double t = s / semi_axes_.x;
      return {semi_axes_.x * std::cos(t), semi_axes_.x * std::sin(t)};
    }
  }
  return {};
}

Vec2 Shape::inwardNormal(double s) const {
  s = wrapArc(s, perimeter_);
  switch (kind_) {
    case ShapeKind::Polygon: {
      const auto it = std::upper_bound(vertex_s_.begin(), vertex_s_.end(), s);
      const std::size_t i = static_cast<std::size_t>(it - vertex_s_.begin()) - 1;
      const Vec2 d = normalized(vertices_[(i + 1) % vertices_.size()] - vertices_[i]);
      return perp(d);  // counter-clockwise boundary: the interior is on the left
    }
    case ShapeKind::Ellipse: {
      const double t = table_->parameterOfArc(s);
      return normalized(Vec2{-std::cos(t) / semi_axes_.x, -std::sin(t) / semi_axes_.y});
    }
    case ShapeKind::Circle: {
      const double t = s / semi_axes_.x;
      return {-std::cos(t), -std::sin(t)};
    }
  }
  return {};
}

double Shape::distanceToCorner(double s) const {
  if (corner_s_.empty()) return std::numeric_limits<double>::infinity();
  s = wrapArc(s, perimeter_);
  double best = std::numeric_limits<double>::infinity();
  for (const double c : corner_s_) {
    const double d = std::abs(s - c);
    best = std::min(best, std::min(d, perimeter_ - d));
  }
  return best;
}

double Shape::closestArcLength(Vec2 p) const {
  switch (kind_) {
    case ShapeKind::Polygon: {
      double best = std::numeric_limits<double>::infinity(), best_s = 0.0;
      const std::size_t n = vertices_.size();
      for (std::size_t i = 0; i < n; ++i) {
        double u = 0.0;
        const Vec2 a = vertices_[i], b = vertices_[(i + 1) % n];
        const double d = pointSegmentDistance(p, a, b, &u);
        if (d < best) {
          best = d;
          best_s = vertex_s_[i] + u * norm(b - a);
        }
      }
      return wrapArc(best_s, perimeter_);
    }
    case ShapeKind::Ellipse:
      return wrapArc(table_->arcOfParameter(table_->closestParameter(p)), perimeter_);
    case ShapeKind::Circle: {
      double t = std::atan2(p.y, p.x);
      if (t < 0.0) t += 2.0 * kPi;
      return wrapArc(t * semi_axes_.x, perimeter_);
    }
  }
  return 0.0;
}

double Shape::signedDistance(Vec2 p) const {
  switch (kind_) {
    case ShapeKind::Polygon: {
      const std::size_t n = vertices_.size();
      double best = std::numeric_limits<double>::infinity();
      bool inside = false;
      for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
        const Vec2 a = vertices_[i], b = vertices_[j];
        best = std::min(best, pointSegmentDistance(p, a, b, nullptr));
        if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) {
          inside = !inside;
        }
      }
      return inside ? -best : best;
    }
    case ShapeKind::Ellipse: {
      const double t = table_->closestParameter(p);
      const double d = std::hypot(semi_axes_.x * std::cos(t) - p.x, semi_axes_.y * std::sin(t) - p.y);
      const double q = p.x * p.x / (semi_axes_.x * semi_axes_.x) + p.y * p.y / (semi_axes_.y * semi_axes_.y);
      return q < 1.0 ? -d : d;
    }
    case ShapeKind::Circle:
      return norm(p) - semi_axes_.x;
  }
  return 0.0;
}

std::vector<Vec2> Shape::outline(double max_edge_length) const {
  if (!(max_edge_length > 0.0)) {
    throw std::invalid_argument("outline: max_edge_length must be > 0 m (got " + fmt(max_edge_length) + ")");
  }
  std::vector<Vec2> out;
  if (kind_ == ShapeKind::Polygon) {
    const std::size_t n = vertices_.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 a = vertices_[i], b = vertices_[(i + 1) % n];
      const auto pieces = static_cast<std::size_t>(std::ceil(norm(b - a) / max_edge_length));
      for (std::size_t k = 0; k < pieces; ++k) {
        out.push_back(a + (static_cast<double>(k) / static_cast<double>(pieces)) * (b - a));
      }
    }
    return out;
  }
  // Chords of equal arc length are shorter than that arc.
  const auto pieces = std::max<std::size_t>(
      8, static_cast<std::size_t>(std::ceil(perimeter_ / max_edge_length)));
  out.reserve(pieces);
  for (std::size_t k = 0; k < pieces; ++k) {
    out.push_back(point(perimeter_ * static_cast<double>(k) / static_cast<double>(pieces)));
  }
  return out;
}

}  // namespace pushgrasp::planner

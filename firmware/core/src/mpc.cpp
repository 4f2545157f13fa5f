#include "pushgrasp/core/mpc.hpp"

#include <cstdint>

#include "pushgrasp/fx/math.hpp"

namespace pushgrasp::core {
namespace {

using fx::mul;
using fx::Q30;

constexpr std::int64_t kOneQ30 = std::int64_t{1} << 30;

// w · 2^30 / wmax for 0 <= w <= wmax, wmax > 0 (both < 2^62), in Q30.
std::int32_t normalise(std::int64_t w, std::int64_t wmax) {
  int shift = 0;
  while ((wmax >> shift) >= (std::int64_t{1} << 31)) {
    ++shift;
  }
  const std::int64_t n = fx::detail::roundDiv((w >> shift) * kOneQ30, wmax >> shift);
  return fx::detail::saturate(n);
}

}  // namespace

const char* toString(MpcConfigError error) {
  switch (error) {
    case MpcConfigError::kNone:
      return "ok";
    case MpcConfigError::kPeriod:
      return "period_us out of [1000, 100000]";
    case MpcConfigError::kHorizon:
      return "horizon out of [1, storage capacity]";
    case MpcConfigError::kIterations:
      return "iterations out of [1, 1000]";
    case MpcConfigError::kAxle:
      return "axle_length out of [0.01, 1] m";
    case MpcConfigError::kSpeed:
      return "max_wheel_speed out of (0, 2] m/s";
    case MpcConfigError::kWeights:
      return "weights: q_position, q_heading, terminal_scale >= 0 with a positive state weight, r_wheel > 0";
  }
  return "?";
}

Mpc::Mpc(std::span<MpcStage> storage) : stages_(storage) {}

MpcConfigError Mpc::configure(const MpcConfig& c) {
  if (c.period_us < 1000 || c.period_us > 100000) {
    return MpcConfigError::kPeriod;
  }
  if (c.horizon == 0 || c.horizon > stages_.size()) {
    return MpcConfigError::kHorizon;
  }
  if (c.iterations == 0 || c.iterations > 1000) {
    return MpcConfigError::kIterations;
  }
  if (c.axle_length < Real::ratio(1, 100) || Real::one() < c.axle_length) {
    return MpcConfigError::kAxle;
  }
  if (c.max_wheel_speed <= Real{} || Real::fromInt(2) < c.max_wheel_speed) {
    return MpcConfigError::kSpeed;
  }
  if (c.q_position < fx::Q16{} || c.q_heading < fx::Q16{} || c.terminal_scale < fx::Q16{} ||
      c.r_wheel <= fx::Q16{} || (c.q_position == fx::Q16{} && c.q_heading == fx::Q16{})) {
    return MpcConfigError::kWeights;
  }

  Derived d;
  // Weights in Q32 (int64): stage, terminal (scale · stage) and r; normalised by the largest.
  const std::int64_t w_pos = std::int64_t{c.q_position.raw()} << 16;
  const std::int64_t w_th = std::int64_t{c.q_heading.raw()} << 16;
  const std::int64_t w_pos_n = std::int64_t{c.q_position.raw()} * c.terminal_scale.raw();
  const std::int64_t w_th_n = std::int64_t{c.q_heading.raw()} * c.terminal_scale.raw();
  const std::int64_t w_r = std::int64_t{c.r_wheel.raw()} << 16;
  std::int64_t wmax = w_pos;
  for (const std::int64_t w : {w_th, w_pos_n, w_th_n, w_r}) {
    wmax = w > wmax ? w : wmax;
  }
  d.q_pos = Q30::fromRaw(normalise(w_pos, wmax));
  d.q_th = Q30::fromRaw(normalise(w_th, wmax));
  d.q_pos_n = Q30::fromRaw(normalise(w_pos_n, wmax));
  d.q_th_n = Q30::fromRaw(normalise(w_th_n, wmax));
  d.r = Q30::fromRaw(normalise(w_r, wmax));
  if (d.r.raw() == 0) {
    return MpcConfigError::kWeights;  // r negligible against the state weights: no strong convexity
  }
  d.weight_scale_q16 = fx::detail::saturate(fx::detail::roundShift(wmax, 16));

  const Coef t = Coef::ratio(c.period_us, 1000000);
  d.t_half_q32 = static_cast<std::int32_t>(fx::detail::roundDiv(std::int64_t{c.period_us} << 31, 1000000));
  const std::int64_t tb_q30 = fx::detail::roundDiv(std::int64_t{c.period_us} << 30, std::int64_t{1000000}) * (std::int64_t{1} << 20) / c.axle_length.raw();
  if (tb_q30 >= (std::int64_t{1} << 31)) {
    return MpcConfigError::kAxle;
  }
  d.t_over_b_q30 = static_cast<std::int32_t>(tb_q30);
  const Coef t_half = Coef::ratio(c.period_us, 2000000);
  d.half_axle = Real::fromRaw(static_cast<std::int32_t>(fx::detail::roundShift(c.axle_length.raw(), 1)));

  // L <= r + sum over (j < k) of the weighted squared Frobenius norm of Phi(k, j+1) B_j:
  // 2 [q_pos (T/2 + (T/b) |S_jk|)^2 + q_th (T/b)^2] with |S_jk| <= T u_max (k - j - 1)
  // (Phi = I + sum of nilpotent terms; S_jk is the reference displacement between them).
  // Computed in Q20 (64-bit: a^2 < 2^43 for every accepted setting) and rounded up.
  const auto q20 = [](std::int64_t q30) { return (q30 >> 10) + 1; };
  const std::int64_t tb = (tb_q30 >> 10) + 1;
  const std::int64_t th = (std::int64_t{t_half.raw()} >> 8) + 1;
  const std::int64_t tu = ((std::int64_t{t.raw()} * c.max_wheel_speed.raw()) >> 28) + 1;  // T u_max, Q20
  const std::int64_t tb2 = ((tb * tb) >> 20) + 1;
  const std::int64_t tbtu = ((tb * tu) >> 20) + 1;
  const std::int64_t n = c.horizon;
  std::int64_t lipschitz_q20 = q20(d.r.raw());
  for (std::int64_t dist = 1; dist <= n; ++dist) {
    const std::int64_t a = th + tbtu * (dist - 1);
    const std::int64_t a2 = ((a * a) >> 20) + 1;
    const std::int64_t stage = 2 * (((q20(d.q_pos.raw()) * a2) >> 20) + ((q20(d.q_th.raw()) * tb2) >> 20) + 2);
    const std::int64_t terminal = 2 * (((q20(d.q_pos_n.raw()) * a2) >> 20) + ((q20(d.q_th_n.raw()) * tb2) >> 20) + 2);
    lipschitz_q20 += (n - dist) * stage + terminal;
  }
  d.lipschitz_q30 = lipschitz_q20 * 1024;
  // step = 4/L in Q24 (the inner loop's weights are the normalised ones / 4), rounded down
  // so that it never exceeds 4/L.
  d.step = fx::Q24::fromRaw(fx::detail::saturate((std::int64_t{1} << 46) / lipschitz_q20));
  // momentum = (1 - sqrt(mu/L)) / (1 + sqrt(mu/L)), mu = r.
  const Q30 ratio = Q30::fromRaw(fx::detail::saturate((std::int64_t{d.r.raw()} << 20) / lipschitz_q20));
  const Q30 root = fx::sqrt(ratio);
  d.momentum = Q30::fromRaw(fx::detail::saturate(
      fx::detail::roundDiv((kOneQ30 - root.raw()) << 30, kOneQ30 + root.raw())));

  config_ = c;
  d_ = d;
  configured_ = true;
  warm_ = false;
  return MpcConfigError::kNone;
}

void Mpc::linearise(std::span<const ReferenceState> reference) {
  const std::size_t n = config_.horizon;
  const Real umax = config_.max_wheel_speed;
  for (std::size_t k = 0; k < n; ++k) {
    MpcStage& s = stages_[k];
    // Warm start: the previous solution's absolute wheel speeds, shifted by one period
    // (the last one repeated). Read before this stage is overwritten.
    const std::size_t src = k + 1 < n ? k + 1 : k;
    const Real warm_l = stages_[src].ref_l + stages_[src].u_l;
    const Real warm_r = stages_[src].ref_r + stages_[src].u_r;

    const ReferenceState& r = reference[k];
    const fx::SinCos<30> sc = fx::sinCos<30>(r.theta);
    const Real v = fx::clamp(r.v, -umax, umax);
    const auto q30 = [](std::int64_t a, std::int32_t b_q30) {
      return static_cast<std::int32_t>(fx::detail::roundShift(a * b_q30, 30));
    };
    s.c_half_q32 = q30(d_.t_half_q32, sc.cos.raw());
    s.s_half_q32 = q30(d_.t_half_q32, sc.sin.raw());
    // T v in Q32: (T/2 in Q32) · v(Q20) · 2 / 2^20; |T v| <= 0.2.
    const std::int64_t tv_q32 = fx::detail::roundShift(std::int64_t{d_.t_half_q32} * v.raw(), 19);
    s.a13_q32 = -q30(tv_q32, sc.sin.raw());
    s.a23_q32 = q30(tv_q32, sc.cos.raw());
    const Real w = mul<20>(r.omega, d_.half_axle);
    s.ref_l = r.v - w;
    s.ref_r = r.v + w;
    s.lo_l = -umax - s.ref_l;
    s.hi_l = umax - s.ref_l;
    s.lo_r = -umax - s.ref_r;
    s.hi_r = umax - s.ref_r;
    const Real du_l = warm_ ? fx::clamp(warm_l - s.ref_l, s.lo_l, s.hi_l) : fx::clamp(Real{}, s.lo_l, s.hi_l);
    const Real du_r = warm_ ? fx::clamp(warm_r - s.ref_r, s.lo_r, s.hi_r) : fx::clamp(Real{}, s.lo_r, s.hi_r);
    s.u_l = du_l;
    s.u_r = du_r;
    s.z_l = du_l;
    s.z_r = du_r;
  }
}

namespace {

// Inner-loop products: the high word of a 32x32->64 multiply (one instruction's result on
// Cortex-M3/M4; floor rounding), or a shift by 30/31/24 for the Q30/Q31/Q24 factors.
[[gnu::always_inline]] inline std::int32_t hi32(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>((std::int64_t{a} * b) >> 32);
}
template <int Shift>
[[gnu::always_inline]] inline std::int32_t mulShift(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>((std::int64_t{a} * b) >> Shift);
}
[[gnu::always_inline]] inline std::int32_t clampRaw(std::int32_t v, std::int32_t lo, std::int32_t hi) {
  return v < lo ? lo : (v > hi ? hi : v);
}

// One step of the error dynamics, e_{k+1} = A_k e_k + B_k u_k with the inputs as wheel-speed
// sum and difference (raw Q20); the new error is also stored in the stage.
[[gnu::always_inline]] inline void propagate(MpcStage& s, std::int32_t t_over_b_q30, std::int32_t sum,
                                             std::int32_t diff, std::int32_t& ex, std::int32_t& ey,
                                             std::int32_t& eth) {
  ex += hi32(s.a13_q32, eth) + hi32(s.c_half_q32, sum);
  ey += hi32(s.a23_q32, eth) + hi32(s.s_half_q32, sum);
  eth += mulShift<30>(t_over_b_q30, diff);
  s.ex = Real::fromRaw(ex);
  s.ey = Real::fromRaw(ey);
  s.eth = Real::fromRaw(eth);
}

}  // namespace

void Mpc::gradientStep() {
  const std::size_t n = config_.horizon;
  const std::int32_t tb = d_.t_over_b_q30;
  // Normalised weights / 4, read as Q32 (the same raw value as the Q30 weight).
  const std::int32_t q_pos = d_.q_pos.raw();
  const std::int32_t q_th = d_.q_th.raw();
  const std::int32_t r = d_.r.raw();
  const std::int32_t step = d_.step.raw();           // 4/L, Q24
  const std::int32_t beta = fx::detail::saturate(std::int64_t{d_.momentum.raw()} * 2);  // Q31 (< 1)
  // Forward pass at the extrapolated point z: e_{k+1} = A_k e_k + B_k z_k.
  std::int32_t ex = e0_.x.raw();
  std::int32_t ey = e0_.y.raw();
  std::int32_t eth = e0_.theta.raw();
  for (std::size_t k = 0; k < n; ++k) {
    MpcStage& s = stages_[k];
    propagate(s, tb, s.z_l.raw() + s.z_r.raw(), s.z_r.raw() - s.z_l.raw(), ex, ey, eth);
  }
  // Backward (adjoint) pass: lambda_N = Q_N e_N, g_k = r z_k + B_k' lambda_{k+1},
  // lambda_k = Q e_k + A_k' lambda_{k+1}; the projected step and the momentum update of
  // stage k happen as soon as g_k is known.
  std::int32_t lx = hi32(d_.q_pos_n.raw(), stages_[n - 1].ex.raw());
  std::int32_t ly = hi32(d_.q_pos_n.raw(), stages_[n - 1].ey.raw());
  std::int32_t lth = hi32(d_.q_th_n.raw(), stages_[n - 1].eth.raw());
  for (std::size_t k = n; k-- > 0;) {
    MpcStage& s = stages_[k];
    const std::int32_t p = hi32(s.c_half_q32, lx) + hi32(s.s_half_q32, ly);
    const std::int32_t m = mulShift<30>(tb, lth);
    const std::int32_t zl = s.z_l.raw();
    const std::int32_t zr = s.z_r.raw();
    const std::int32_t g_l = hi32(r, zl) + p - m;
    const std::int32_t g_r = hi32(r, zr) + p + m;
    const std::int32_t u_l = clampRaw(zl - mulShift<24>(step, g_l), s.lo_l.raw(), s.hi_l.raw());
    const std::int32_t u_r = clampRaw(zr - mulShift<24>(step, g_r), s.lo_r.raw(), s.hi_r.raw());
    s.z_l = Real::fromRaw(u_l + mulShift<31>(beta, u_l - s.u_l.raw()));
    s.z_r = Real::fromRaw(u_r + mulShift<31>(beta, u_r - s.u_r.raw()));
    s.u_l = Real::fromRaw(u_l);
    s.u_r = Real::fromRaw(u_r);
    if (k > 0) {
      const MpcStage& prev = stages_[k - 1];  // holds e_k
      lth += hi32(s.a13_q32, lx) + hi32(s.a23_q32, ly) + hi32(q_th, prev.eth.raw());
      lx += hi32(q_pos, prev.ex.raw());
      ly += hi32(q_pos, prev.ey.raw());
    }
  }
}

std::uint32_t Mpc::finalCost() {
  // Forward pass at the solution; cost in Q20 (normalised weights), then un-normalised.
  const std::size_t n = config_.horizon;
  const std::int32_t tb = d_.t_over_b_q30;
  std::int32_t ex = e0_.x.raw();
  std::int32_t ey = e0_.y.raw();
  std::int32_t eth = e0_.theta.raw();
  std::int64_t cost_q20 = 0;
  for (std::size_t k = 0; k < n; ++k) {
    MpcStage& s = stages_[k];
    const std::int32_t ul = s.u_l.raw();
    const std::int32_t ur = s.u_r.raw();
    propagate(s, tb, ul + ur, ur - ul, ex, ey, eth);
    const bool last = k + 1 == n;
    const std::int32_t qp = (last ? d_.q_pos_n : d_.q_pos).raw();
    const std::int32_t qt = (last ? d_.q_th_n : d_.q_th).raw();
    // Squares in Q20, weights in Q30 -> Q20 terms.
    const std::int64_t ex2 = (std::int64_t{ex} * ex) >> 20;
    const std::int64_t ey2 = (std::int64_t{ey} * ey) >> 20;
    const std::int64_t et2 = (std::int64_t{eth} * eth) >> 20;
    const std::int64_t u2 = (std::int64_t{ul} * ul + std::int64_t{ur} * ur) >> 20;
    cost_q20 += (qp * ex2 + qp * ey2 + qt * et2 + d_.r.raw() * u2) >> 30;
  }
  // 1/2 · cost(Q20) · scale(Q16) -> Q16.
  const std::int64_t c = fx::detail::roundShift(cost_q20 * d_.weight_scale_q16, 21);
  return c < 0 ? 0U : (c > 0xFFFFFFFF ? 0xFFFFFFFFU : static_cast<std::uint32_t>(c));
}

MpcResult Mpc::solve(const Pose& pose, std::span<const ReferenceState> reference) {
  MpcResult result;
  if (!configured_ || reference.size() < config_.horizon) {
    return result;
  }
  const Real one = Real::one();
  e0_.x = fx::clamp(pose.x - reference[0].x, -one, one);
  e0_.y = fx::clamp(pose.y - reference[0].y, -one, one);
  e0_.theta = fx::angleDiff(pose.theta, reference[0].theta);
  linearise(reference);
  for (std::uint16_t it = 0; it < config_.iterations; ++it) {
    gradientStep();
  }
  warm_ = true;
  const MpcStage& s0 = stages_[0];
  const Real umax = config_.max_wheel_speed;
  result.command.left = fx::clamp(s0.ref_l + s0.u_l, -umax, umax);
  result.command.right = fx::clamp(s0.ref_r + s0.u_r, -umax, umax);
  result.saturated = result.command.left == umax || result.command.left == -umax ||
                     result.command.right == umax || result.command.right == -umax;
  result.cost_q16 = finalCost();
  return result;
}

}  // namespace pushgrasp::core

#include "ermcsi/verify/passivity.h"

#include <fmt/format.h>

#include <unsupported/Eigen/Polynomials>

#include <algorithm>
#include <cmath>
#include <limits>

#include "ermcsi/core/checks.h"
#include "ermcsi/verify/real_roots.h"

namespace ermcsi {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string num(double v) { return fmt::format("{:.6g}", v); }
std::string freq(double w) { return std::isinf(w) ? "ω → ∞" : fmt::format("ω = {:.6g} rad/s", w); }

// |p(x)| <= tol Σ|p_i| x^i, evaluated in 1/x for x > 1 so that nothing overflows.
bool negligible(const Polynomial& p, double x, double tol) {
  if (p.is_zero()) return true;
  if (std::fabs(x) <= 1.0) return std::fabs(p(x)) <= tol * p.magnitude(x);
  const double t = 1.0 / x;
  double v = 0.0, m = 0.0;
  for (double c : p.c) {
    v = v * t + c;
    m = m * std::fabs(t) + std::fabs(c);
  }
  return std::fabs(v) <= tol * m;
}

std::vector<std::complex<double>> polynomial_roots(const Polynomial& p) {
  std::vector<std::complex<double>> r;
  if (p.degree() < 1) return r;
  Eigen::VectorXd c(p.degree() + 1);
  for (int i = 0; i <= p.degree(); ++i) c(i) = p.c[static_cast<size_t>(i)];
  Eigen::PolynomialSolver<double, Eigen::Dynamic> solver(c);
  for (int i = 0; i < solver.roots().size(); ++i) r.push_back(solver.roots()(i));
  return r;
}

std::complex<double> horner(const Polynomial& p, std::complex<double> s) {
  std::complex<double> acc = 0.0;
  for (auto it = p.c.rbegin(); it != p.c.rend(); ++it) acc = acc * s + *it;
  return acc;
}

// p / 2^e with 2^e the leading power of two of max |p_i| (exact): products of the normalised
// polynomials cannot overflow. Stores 2^e in *factor.
Polynomial normalised(const Polynomial& p, double* factor) {
  double m = 0.0;
  for (double c : p.c) m = std::max(m, std::fabs(c));
  *factor = m > 0 ? std::ldexp(1.0, std::ilogb(m)) : 1.0;
  return scale(p, 1.0 / *factor);
}

// The exact method squares coefficients: refuse a spread that would underflow (and so turn a
// small coefficient into an exact zero) instead of silently changing G.
Status check_coefficient_range(const Polynomial& p, const std::string& what) {
  double lo = kInf, hi = 0.0;
  for (double c : p.c)
    if (c != 0.0) {
      lo = std::min(lo, std::fabs(c));
      hi = std::max(hi, std::fabs(c));
    }
  if (hi > 0.0 && lo / hi < 1e-140)
    return invalid_input(fmt::format(
        "{}: nonzero coefficients span {} .. {}, a ratio beyond the allowed 1e140 (the exact method "
        "squares them); rescale the frequency variable s",
        what, format_number(lo), format_number(hi)));
  return Status::Ok();
}

IndexResult scaled(IndexResult r, double factor) {
  if (r.value != 0.0) r.value *= factor;
  return r;
}

}  // namespace

Status FilterCheckOptions::Validate() const {
  if (band) {
    ERMCSI_RETURN_IF_ERROR(require_in_range("band low", band->first, 0.0, 1e300));
    if (std::isnan(band->second) || !(band->second > band->first))
      return invalid_input(fmt::format("band high: value {} must be greater than band low {}",
                                       format_number(band->second), format_number(band->first)));
  }
  ERMCSI_RETURN_IF_ERROR(require_int_in_range("grid_points", grid_points, 16, 1000000));
  ERMCSI_RETURN_IF_ERROR(require_in_range("grid_margin_decades", grid_margin_decades, 0.0, 12.0));
  ERMCSI_RETURN_IF_ERROR(require_in_range("zero_tolerance", zero_tolerance, 0.0, 1e-3, true));
  ERMCSI_RETURN_IF_ERROR(require_in_range("axis_tolerance", axis_tolerance, 0.0, 1e-6, true));
  return Status::Ok();
}

AxisRealPart real_part_on_axis(const Polynomial& a_in, const Polynomial& b_in,
                               const FilterCheckOptions& options) {
  AxisRealPart f;
  const Polynomial a = trim(a_in);
  // Re[A/B](jω) = Re[A(jω) B(−jω)] / |B(jω)|². Exact factors of B first: s^k0 from trailing
  // zero coefficients, then (s² + ω0²)^k for roots within axis_tolerance of the axis.
  const int k0 = trailing_zeros(trim(b_in));
  Polynomial b2 = shift_down(trim(b_in), k0);
  struct AxisPole { double x0; int k; };
  std::vector<AxisPole> axis;
  std::vector<double> rejected;
  for (int guard = 0; guard < 64 && b2.degree() >= 2; ++guard) {
    bool divided = false;
    for (const auto& z : polynomial_roots(b2)) {
      if (!(z.imag() > 0.0) || std::fabs(z.real()) > options.axis_tolerance * std::abs(z)) continue;
      const double x0 = std::norm(z);
      if (std::any_of(rejected.begin(), rejected.end(),
                      [&](double r) { return std::fabs(r - x0) <= 1e-9 * x0; }))
        continue;
      Polynomial rem;
      Polynomial q = divide(b2, Polynomial{{x0, 0.0, 1.0}}, &rem);
      const double w0 = std::sqrt(x0);
      if (rem.magnitude(w0) > 10 * options.axis_tolerance * b2.magnitude(w0)) {
        rejected.push_back(x0);
        continue;
      }
      b2 = q;
      auto it = std::find_if(axis.begin(), axis.end(), [&](const AxisPole& p) {
        return std::fabs(p.x0 - x0) <= 1e3 * options.axis_tolerance * x0;
      });
      if (it == axis.end())
        axis.push_back({x0, 1});
      else
        ++it->k;
      divided = true;
      break;
    }
    if (!divided) break;
  }

  // P = Re[A(s) B2(−s) (−s)^k0] at s = jω, as a polynomial in x; Q = x^k0 |B2(jω)|².
  TrackedPolynomial m = tracked_product(a, reflect(b2));
  if (k0 > 0 && !m.value.is_zero()) {
    const double sign = k0 % 2 == 0 ? 1.0 : -1.0;
    for (double& v : m.value.c) v *= sign;
    m.value = shift_up(m.value, k0);
    m.scale.insert(m.scale.begin(), static_cast<size_t>(k0), 0.0);
  }
  f.P = clean_even_part_on_axis(m);
  f.Q = clean_even_part_on_axis(tracked_product(b2, reflect(b2)));
  if (f.P.is_zero()) {
    f.notes.push_back("the real part is identically zero (lossless)");
    return f;
  }
  // x^k0 in Q against the exact x-power of P (the limit at a zero/pole of G at s = 0).
  const int cancel = std::min(trailing_zeros(f.P), k0);
  f.P = shift_down(f.P, cancel);
  const int remaining = k0 - cancel;
  if (k0 > 0)
    f.notes.push_back(fmt::format("factor s^{} at s = 0: x^{} cancelled exactly{}", k0, cancel,
                                  remaining > 0 ? fmt::format(", x^{} remains", remaining) : ""));
  if (remaining > 0) {
    if (f.P(0.0) < 0.0) f.minus_infinity_at.push_back(0.0);
    f.Q = shift_up(f.Q, remaining);
  }
  // (x0 − x)^k: cancel simple factors of P that vanish at x0 (the real-residue case, e.g. a
  // notch), then an odd remaining power, or an even one over P(x0) < 0, is unbounded below.
  const double cancel_tol = std::max(options.zero_tolerance, 10 * options.axis_tolerance);
  for (auto [x0, k] : axis) {
    int cancelled = 0;
    while (k > 0 && negligible(f.P, x0, cancel_tol)) {
      f.P = scale(deflate(f.P, x0), -1.0);  // P/(x0 − x) = −P/(x − x0)
      --k;
      ++cancelled;
    }
    f.notes.push_back(fmt::format("factor (s² + {})^{} on the imaginary axis at ω0 = {}: {} "
                                  "cancelled in the limit, {} remain",
                                  num(x0), k + cancelled, num(std::sqrt(x0)), cancelled, k));
    if (k > 0) {
      if (k % 2 == 1 || f.P(x0) < 0.0) f.minus_infinity_at.push_back(x0);
      for (int i = 0; i < k; ++i) f.Q = f.Q * Polynomial{{x0, -1.0}};
    }
  }
  return f;
}

IndexResult infimum_on_axis(const AxisRealPart& f, double x_low, double x_high,
                            const FilterCheckOptions& options) {
  IndexResult best{kInf, std::sqrt(x_low), false};
  if (f.P.is_zero()) return {0.0, std::sqrt(x_low), true};
  for (double m : f.minus_infinity_at)
    if (m >= x_low && m <= x_high) return {-kInf, std::sqrt(m), false};

  auto consider = [&](double x, double value, bool boundary) {
    if (std::isnan(value)) return;
    if (value < best.value) best = {value, std::isinf(x) ? kInf : std::sqrt(x), boundary};
  };
  auto evaluate = [&](double x) {
    if (negligible(f.P, x, options.zero_tolerance)) {
      if (f.Q(x) != 0.0) consider(x, 0.0, true);
      return;
    }
    consider(x, evaluate_ratio(f.P, f.Q, x), false);
  };

  std::vector<double> xs{x_low};
  const Polynomial w = derivative(f.P) * f.Q - f.P * derivative(f.Q);
  for (double r : nonnegative_real_roots(w))
    if (r > x_low && r < x_high) xs.push_back(r);
  if (std::isfinite(x_high)) xs.push_back(x_high);
  std::sort(xs.begin(), xs.end());
  for (double x : xs) evaluate(x);

  if (std::isinf(x_high)) {
    const int dp = f.P.degree(), dq = f.Q.degree();
    const double ratio = f.P.leading() / f.Q.leading();
    if (dp > dq)
      consider(kInf, std::copysign(kInf, ratio), false);
    else if (dp == dq)
      consider(kInf, ratio, false);
    else
      consider(kInf, 0.0, true);  // f → 0: the infimum is at most 0
  }
  if (best.value == 0.0) best.boundary = true;
  return best;
}

std::vector<FrequencyBand> negative_bands(const AxisRealPart& f, const FilterCheckOptions& options) {
  std::vector<FrequencyBand> bands;
  if (f.P.is_zero()) return bands;
  std::vector<double> cuts;
  for (double r : nonnegative_real_roots(f.P))
    if (r > 0) cuts.push_back(r);
  for (double r : nonnegative_real_roots(f.Q))
    if (r > 0) cuts.push_back(r);
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  std::vector<double> edges{0.0};
  edges.insert(edges.end(), cuts.begin(), cuts.end());
  edges.push_back(kInf);
  for (size_t i = 0; i + 1 < edges.size(); ++i) {
    const double lo = edges[i], hi = edges[i + 1];
    bool negative = false;
    if (std::isinf(hi)) {
      negative = f.P.leading() * f.Q.leading() < 0.0;
    } else {
      const double x = lo > 0 ? std::sqrt(lo * hi) : 0.5 * hi;
      negative = !negligible(f.P, x, options.zero_tolerance) && evaluate_ratio(f.P, f.Q, x) < 0.0;
    }
    if (!negative) continue;
    const double wl = std::sqrt(lo), wh = std::isinf(hi) ? kInf : std::sqrt(hi);
    if (!bands.empty() && bands.back().high == wl)
      bands.back().high = wh;
    else
      bands.push_back({wl, wh});
  }
  return bands;
}

Expected<FilterVerdict> check_filter(const TransferFunction& g, const FilterCheckOptions& options) {
  ERMCSI_RETURN_IF_ERROR(options.Validate());
  FilterVerdict v;
  v.filter = g;
  v.poles = g.poles();
  v.stable = g.asymptotically_stable();
  const Polynomial n = from_descending(g.num), d = from_descending(g.den);
  ERMCSI_RETURN_IF_ERROR(check_coefficient_range(n, g.name + " numerator"));
  ERMCSI_RETURN_IF_ERROR(check_coefficient_range(d, g.name + " denominator"));
  double kn = 1.0, kd = 1.0;
  const Polynomial nn = normalised(n, &kn), dn = normalised(d, &kd);

  if (g.is_zero()) {
    v.output_index = {kInf, 0.0, false};
    v.input_index = {0.0, 0.0, true};
    v.notes.push_back("G ≡ 0: Re G = ρ|G|² = 0 holds for every ρ");
  } else {
    // Re[1/G] = (kd/kn) Re[dn/nn] and Re G = (kn/kd) Re[nn/dn], with powers of two kn, kd.
    const AxisRealPart out = real_part_on_axis(dn, nn, options);
    const AxisRealPart in = real_part_on_axis(nn, dn, options);
    const double out_factor = kd / kn, in_factor = kn / kd;
    for (const auto& s : out.notes) v.notes.push_back("Re[1/G]: " + s);
    for (const auto& s : in.notes) v.notes.push_back("Re G: " + s);
    v.output_index = scaled(infimum_on_axis(out, 0.0, kInf, options), out_factor);
    v.input_index = scaled(infimum_on_axis(in, 0.0, kInf, options), in_factor);
    v.negative_real_bands = negative_bands(in, options);
    if (options.band) {
      BandVerdict b;
      b.band = {options.band->first, options.band->second};
      const double xl = b.band.low * b.band.low;
      const double xh = std::isinf(b.band.high) ? kInf : b.band.high * b.band.high;
      b.output_index = scaled(infimum_on_axis(out, xl, xh, options), out_factor);
      b.input_index = scaled(infimum_on_axis(in, xl, xh, options), in_factor);
      b.osp = v.stable && b.output_index.value > 0.0 && !b.output_index.boundary;
      v.band = b;
    }
  }
  v.osp = v.stable && v.output_index.value > 0.0 && !v.output_index.boundary;

  if (!v.stable) {
    double worst = -kInf;
    for (const auto& p : v.poles) worst = std::max(worst, p.real());
    v.reason = fmt::format("not asymptotically stable (a pole has real part {}); ρ* = {} at {}",
                           num(worst + 0.0), num(v.output_index.value), freq(v.output_index.frequency));
  } else if (v.output_index.value == -kInf) {
    v.reason = fmt::format("Re[1/G(jω)] is unbounded below (→ −∞ at {})",
                           freq(v.output_index.frequency));
  } else if (v.output_index.boundary) {
    v.reason = fmt::format("boundary case: ρ* = 0 exactly at {} (not OSP)",
                           freq(v.output_index.frequency));
  } else if (v.output_index.value < 0.0) {
    v.reason = fmt::format("Re[1/G(jω)] < 0: ρ* = {} at {}", num(v.output_index.value),
                           freq(v.output_index.frequency));
  } else {
    v.reason = fmt::format("OSP with ρ* = {} at {}", num(v.output_index.value),
                           freq(v.output_index.frequency));
  }

  // Cross-check grid, evaluated directly from N(jω), D(jω).
  std::vector<double> marks;
  auto mark = [&](double w) {
    if (std::isfinite(w) && w > 0) marks.push_back(w);
  };
  for (const auto& p : v.poles) mark(std::abs(p));
  for (const auto& z : polynomial_roots(n)) mark(std::abs(z));
  mark(v.output_index.frequency);
  mark(v.input_index.frequency);
  for (const auto& b : v.negative_real_bands) {
    mark(b.low);
    mark(b.high);
  }
  if (options.band) {
    mark(options.band->first);
    mark(options.band->second);
  }
  double lo = 1.0, hi = 1.0;
  if (!marks.empty()) {
    lo = *std::min_element(marks.begin(), marks.end());
    hi = *std::max_element(marks.begin(), marks.end());
  }
  const double widen = std::pow(10.0, std::max(options.grid_margin_decades, 1.0));
  GridCheck& grid = v.grid;
  grid.omega_min = lo / widen;
  grid.omega_max = hi * widen;
  grid.output_index = {kInf, 0.0, false};
  grid.input_index = {kInf, 0.0, false};
  bool output_ok = true, input_ok = true;
  // Log grid plus the pole/zero magnitudes and the exact minimisers themselves (where a
  // resonance or an exactly-zero value sits), in increasing order.
  std::vector<double> omegas;
  for (int i = 0; i < options.grid_points; ++i)
    omegas.push_back(grid.omega_min *
                     std::pow(grid.omega_max / grid.omega_min, static_cast<double>(i) / (options.grid_points - 1)));
  omegas.insert(omegas.end(), marks.begin(), marks.end());
  std::sort(omegas.begin(), omegas.end());
  omegas.erase(std::unique(omegas.begin(), omegas.end()), omegas.end());
  grid.points = static_cast<int>(omegas.size());
  for (double w : omegas) {
    const std::complex<double> s{0.0, w};
    const std::complex<double> nj = horner(n, s), dj = horner(d, s);
    const std::complex<double> gj = nj / dj, inv = dj / nj;
    grid.omega.push_back(w);
    grid.re_g.push_back(gj.real());
    grid.im_g.push_back(gj.imag());
    grid.re_inv_g.push_back(inv.real());
    if (std::isfinite(inv.real()) && inv.real() < grid.output_index.value)
      grid.output_index = {inv.real(), w, false};
    if (std::isfinite(gj.real()) && gj.real() < grid.input_index.value)
      grid.input_index = {gj.real(), w, false};
    // A grid value below the exact infimum (beyond rounding) would expose a wrong exact value.
    auto below = [](double value, double exact, double magnitude) {
      if (!std::isfinite(value) || !std::isfinite(exact)) return false;
      return value < exact - 1e-9 * (std::fabs(value) + std::fabs(exact)) - 1e-10 * magnitude;
    };
    if (!g.is_zero() && below(inv.real(), v.output_index.value, std::abs(inv))) output_ok = false;
    if (!g.is_zero() && below(gj.real(), v.input_index.value, std::abs(gj))) input_ok = false;
  }
  grid.consistent = output_ok && input_ok;
  // A grid value below the exact infimum means double precision could not resolve the
  // polynomials (e.g. s² + 1e-9 s + 1 squares to (1 − x)² + 1e-18 x, and 1e-18 is lost). The
  // grid value is a true value of the function, so it replaces the index: never a wrong "OSP".
  if (!output_ok) {
    v.output_index = {grid.output_index.value, grid.output_index.frequency, grid.output_index.value == 0.0};
    v.notes.push_back("the grid found Re[1/G] below the exact infimum: the exact method lost "
                      "resolution (coefficients near a degenerate case); the grid value is used");
  }
  if (!input_ok) {
    v.input_index = {grid.input_index.value, grid.input_index.frequency, grid.input_index.value == 0.0};
    v.notes.push_back("the grid found Re G below the exact infimum: the exact method lost resolution "
                      "(coefficients near a degenerate case); the grid value is used");
  }
  if (!output_ok) {
    v.osp = v.stable && v.output_index.value > 0.0 && !v.output_index.boundary;
    v.reason += fmt::format("; corrected by the grid: Re[1/G] = {} at {}", num(v.output_index.value),
                            freq(v.output_index.frequency));
    if (!v.osp) v.reason = "not OSP (grid-corrected): " + v.reason;
  }
  return v;
}

Expected<SisoSprVerdict> check_siso_spr(const TransferFunction& g, const FilterCheckOptions& options) {
  ERMCSI_RETURN_IF_ERROR(options.Validate());
  SisoSprVerdict v;
  v.stable = g.asymptotically_stable();
  v.relative_degree = g.is_zero() ? -1 : g.order() - (static_cast<int>(g.num.size()) - 1);
  if (g.is_zero()) {
    v.reason = "G ≡ 0 is not SPR";
    return v;
  }
  const Polynomial n = from_descending(g.num), d = from_descending(g.den);
  ERMCSI_RETURN_IF_ERROR(check_coefficient_range(n, g.name + " numerator"));
  ERMCSI_RETURN_IF_ERROR(check_coefficient_range(d, g.name + " denominator"));
  double kn = 1.0, kd = 1.0;  // positive scale factors do not change the verdict's sign tests
  AxisRealPart re = real_part_on_axis(normalised(n, &kn), normalised(d, &kd), options);
  v.negative_real_bands = negative_bands(re, options);
  if (v.relative_degree == 1) re.P = re.P * Polynomial{{1.0, 1.0}};
  v.weighted_index = scaled(infimum_on_axis(re, 0.0, kInf, options), kn / kd);
  const bool positive = v.weighted_index.value > 0.0 && !v.weighted_index.boundary;
  v.spr = v.stable && v.relative_degree <= 1 && positive;
  if (!v.stable)
    v.reason = "not asymptotically stable";
  else if (v.relative_degree > 1)
    v.reason = fmt::format("relative degree {} > 1 (ω² Re G(jω) → 0 or below)", v.relative_degree);
  else if (!positive)
    v.reason = fmt::format("{} Re G(jω) is not bounded away from 0: infimum {} at {}",
                           v.relative_degree == 1 ? "(1 + ω²)" : "", num(v.weighted_index.value),
                           freq(v.weighted_index.frequency));
  else
    v.reason = fmt::format("SPR: inf {}Re G(jω) = {} at {}", v.relative_degree == 1 ? "(1 + ω²) " : "",
                           num(v.weighted_index.value), freq(v.weighted_index.frequency));
  return v;
}

bool ChannelSprResult::spr() const {
  return decoupled && !verdicts.empty() &&
         std::all_of(verdicts.begin(), verdicts.end(), [](const SisoSprVerdict& v) { return v.spr; });
}

Expected<ChannelSprResult> check_spr_channels(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                              const Eigen::MatrixXd& C, const FilterCheckOptions& options) {
  ERMCSI_RETURN_IF_ERROR(options.Validate());
  if (B.cols() != C.rows() || B.cols() == 0)
    return invalid_input(fmt::format("state space: B has {} columns but C has {} rows (G must be square)",
                                     B.cols(), C.rows()));
  ChannelSprResult r;
  const Eigen::Index p = B.cols();
  double diag = 0.0, off = 0.0;
  for (Eigen::Index i = 0; i < p; ++i)
    for (Eigen::Index j = 0; j < p; ++j) {
      auto g = siso_transfer_function(A, B.col(j), C.row(i), 0.0, fmt::format("g_{}{}", i + 1, j + 1));
      if (!g) return g.error();
      double m = 0.0;
      for (double c : g->num) m = std::max(m, std::fabs(c));
      if (i == j) {
        diag = std::max(diag, m);
        r.channels.push_back(*g);
      } else {
        off = std::max(off, m);
      }
    }
  r.coupling = diag > 0 ? off / diag : (off > 0 ? kInf : 0.0);
  r.decoupled = r.coupling <= 1e-10;
  if (!r.decoupled) return r;
  for (const auto& g : r.channels) {
    auto v = check_siso_spr(g, options);
    if (!v) return v.error();
    r.verdicts.push_back(*v);
  }
  return r;
}

std::string FilterVerdict::BriefReport() const {
  return fmt::format("{}: {} — {}", filter.name, osp ? "OSP" : "not OSP", reason);
}

std::string FilterVerdict::FullReport() const {
  auto index = [](const IndexResult& r) {
    return fmt::format("{} at {}{}", num(r.value), freq(r.frequency), r.boundary ? " (exactly 0)" : "");
  };
  std::string s = BriefReport() + "\n";
  s += fmt::format("  stable: {}\n", stable ? "yes" : "no");
  s += fmt::format("  output passivity index rho* = inf Re[1/G(jw)]: {}\n", index(output_index));
  s += fmt::format("  input passivity index  nu*  = inf Re G(jw):    {}\n", index(input_index));
  if (negative_real_bands.empty()) {
    s += "  negative-real bands: none\n";
  } else {
    s += "  negative-real bands (Re G(jw) < 0):";
    for (const auto& b : negative_real_bands) s += fmt::format(" [{}, {}]", num(b.low), num(b.high));
    s += " rad/s\n";
  }
  if (band)
    s += fmt::format("  in band [{}, {}] rad/s: {}; rho*_band = {}; nu*_band = {}\n", num(band->band.low),
                     num(band->band.high), band->osp ? "OSP" : "not OSP", index(band->output_index),
                     index(band->input_index));
  s += fmt::format("  grid check ({} points, {} .. {} rad/s): min Re[1/G] = {}, min Re G = {}, {}\n",
                   grid.points, num(grid.omega_min), num(grid.omega_max), index(grid.output_index),
                   index(grid.input_index), grid.consistent ? "consistent" : "INCONSISTENT");
  for (const auto& n : notes) s += "  note: " + n + "\n";
  return s;
}

}  // namespace ermcsi

// focusjet cavitation: impact loading (see impact.hpp).
#include "liquid/cavitation/impact.hpp"

#include <gsl/gsl_sf_gamma.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace fj::liquid::cavitation {

PulseShape pulse_shape_from(const std::string& name) {
  if (name == "half_sine") return PulseShape::HalfSine;
  if (name == "triangle") return PulseShape::Triangle;
  if (name == "rectangle") return PulseShape::Rectangle;
  throw std::invalid_argument("unknown pulse shape '" + name +
                              "' (allowed: half_sine, triangle, rectangle)");
}

double ImpactLoading::peak_acceleration_m_per_s2() const {
  return a_m_per_s2.empty() ? 0.0 : *std::max_element(a_m_per_s2.begin(), a_m_per_s2.end());
}

namespace {
double interp(const std::vector<double>& x, const std::vector<double>& y, double t, double left,
              double right) {
  if (x.empty() || t <= x.front()) return left;
  if (t >= x.back()) return right;
  const auto it = std::upper_bound(x.begin(), x.end(), t);
  const std::size_t i = static_cast<std::size_t>(it - x.begin());
  const double w = (t - x[i - 1]) / (x[i] - x[i - 1]);
  return (1 - w) * y[i - 1] + w * y[i];
}
}  // namespace

double ImpactLoading::acceleration(double t) const {
  if (t < 0 || t > duration_s) return 0.0;
  return interp(t_s, a_m_per_s2, t, a_m_per_s2.front(), a_m_per_s2.back());
}

double ImpactLoading::velocity_change(double t) const {
  return interp(t_s, dv_m_per_s, t, 0.0, dv_m_per_s.back());
}

ImpactLoading make_loading(std::vector<double> t, std::vector<double> a, std::string source) {
  if (t.size() < 2 || t.size() != a.size())
    throw std::runtime_error("impact table needs at least two (t, a) rows");
  ImpactLoading L;
  L.dv_m_per_s.assign(t.size(), 0.0);
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (!(t[i] > t[i - 1])) throw std::runtime_error("impact table: t must increase strictly");
    L.dv_m_per_s[i] = L.dv_m_per_s[i - 1] + 0.5 * (a[i] + a[i - 1]) * (t[i] - t[i - 1]);
  }
  L.duration_s = t.back() - t.front();
  L.t_s = std::move(t);
  L.a_m_per_s2 = std::move(a);
  L.source = std::move(source);
  return L;
}

ImpactLoading pulse_loading(PulseShape shape, double tau, double v, double rebound, int n) {
  const double U0 = v + rebound;
  std::vector<double> t(static_cast<std::size_t>(n)), a(t.size());
  double peak = 0;
  switch (shape) {
    case PulseShape::HalfSine:
      peak = std::numbers::pi * U0 / (2 * tau);
      break;
    case PulseShape::Triangle:
      peak = 2 * U0 / tau;
      break;
    case PulseShape::Rectangle:
      peak = U0 / tau;
      break;
  }
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / (n - 1);
    t[static_cast<std::size_t>(i)] = s * tau;
    double f = 1.0;
    if (shape == PulseShape::HalfSine) f = std::sin(std::numbers::pi * s);
    if (shape == PulseShape::Triangle) f = 1.0 - std::abs(2 * s - 1);
    a[static_cast<std::size_t>(i)] = peak * f;
  }
  const char* names[] = {"half-sine", "triangle", "rectangle"};
  ImpactLoading L = make_loading(std::move(t), std::move(a),
                                 std::string(names[static_cast<int>(shape)]) + " pulse");
  // Rescale the trapezoid sum so the velocity change is exactly U0 (quadrature error ~1e-7).
  const double k = U0 / L.dv_m_per_s.back();
  for (double& x : L.a_m_per_s2) x *= k;
  for (double& x : L.dv_m_per_s) x *= k;
  L.impact_speed_m_per_s = v;
  L.rebound_m_per_s = rebound;
  return L;
}

ImpactLoading table_loading(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open impact table");
  std::vector<double> t, a;
  std::string line;
  int ln = 0;
  while (std::getline(in, line)) {
    ++ln;
    if (auto h = line.find('#'); h != std::string::npos) line.erase(h);
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream is(line);
    double x, y;
    if (!(is >> x)) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      if (t.empty()) continue;  // header
      throw std::runtime_error(file.string() + ":" + std::to_string(ln) + ": not a number");
    }
    if (!(is >> y) || !std::isfinite(x) || !std::isfinite(y))
      throw std::runtime_error(file.string() + ":" + std::to_string(ln) +
                               ": expected two finite numbers t_s, a_m_per_s2");
    t.push_back(x);
    a.push_back(y);
  }
  if (t.size() < 2) throw std::runtime_error(file.string() + ": fewer than two rows");
  if (t.front() != 0.0) throw std::runtime_error(file.string() + ": the first time must be 0");
  try {
    return make_loading(std::move(t), std::move(a), "table " + file.filename().string());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
}

double hertz_effective_modulus(double E1, double nu1, double E2, double nu2) {
  return 1.0 / ((1 - nu1 * nu1) / E1 + (1 - nu2 * nu2) / E2);
}

double hertz_max_overlap(const HertzParams& p) {
  const double Es = hertz_effective_modulus(p.E1_Pa, p.nu1, p.E2_Pa, p.nu2);
  const double v = p.impact_speed_m_per_s;
  return std::pow(15.0 * p.mass_kg * v * v / (16.0 * Es * std::sqrt(p.radius_m)), 0.4);
}

double hertz_duration(const HertzParams& p) {
  return 2.0 * 0.4 * gsl_sf_beta(0.4, 0.5) * hertz_max_overlap(p) / p.impact_speed_m_per_s;
}

ImpactLoading hertz_loading(const HertzParams& p) {
  const double Es = hertz_effective_modulus(p.E1_Pa, p.nu1, p.E2_Pa, p.nu2);
  const double k = 4.0 / 3.0 * Es * std::sqrt(p.radius_m) / p.mass_kg;
  const auto acc = [k](double x) { return x > 0 ? -k * std::pow(x, 1.5) : 0.0; };
  const double v = p.impact_speed_m_per_s;
  const double T = 1.2 * hertz_duration(p);
  const int n = 20000;
  const double h = T / n;
  std::vector<double> t{0.0}, a{0.0};
  double x = 0, u = v;  // approach and approach speed
  for (int i = 0; i < n; ++i) {
    const double k1x = u, k1u = acc(x);
    const double k2x = u + 0.5 * h * k1u, k2u = acc(x + 0.5 * h * k1x);
    const double k3x = u + 0.5 * h * k2u, k3u = acc(x + 0.5 * h * k2x);
    const double k4x = u + h * k3u, k4u = acc(x + h * k3x);
    const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double un = u + h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
    if (xn <= 0) {  // separation: linear interpolation of the exit time
      const double s = x / (x - xn);
      t.push_back(t.back() + s * h);
      a.push_back(0.0);
      break;
    }
    x = xn;
    u = un;
    t.push_back(t.back() + h);
    a.push_back(-acc(x));
  }
  const double scale = 0.5 * (1.0 + p.restitution);
  for (double& ai : a) ai *= scale;
  std::ostringstream src;
  src << "Hertz contact (m = " << p.mass_kg << " kg, R = " << p.radius_m << " m, E* = " << Es
      << " Pa, e = " << p.restitution << ")";
  ImpactLoading L = make_loading(std::move(t), std::move(a), src.str());
  L.impact_speed_m_per_s = v;
  L.rebound_m_per_s = p.restitution * v;
  return L;
}

}  // namespace fj::liquid::cavitation

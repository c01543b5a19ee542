// focusjet liquid: Bessel-series and collocation solutions (see series.hpp).
#include "liquid/series.hpp"

#include <gsl/gsl_integration.h>
#include <gsl/gsl_sf_bessel.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace fj::liquid {

double j1_zero(int n) {
  return gsl_sf_bessel_zero_J1(static_cast<unsigned>(n));
}

namespace {
struct QuadCtx {
  const std::function<double(double)>* g;
  double k;
};
double quad(const std::function<double(double)>& g, double k, double R) {
  QuadCtx c{&g, k};
  gsl_function F;
  F.function = [](double r, void* p) {
    auto* q = static_cast<QuadCtx*>(p);
    return (*q->g)(r)*gsl_sf_bessel_J0(q->k * r) * r;
  };
  F.params = &c;
  gsl_integration_workspace* w = gsl_integration_workspace_alloc(2000);
  double res = 0, err = 0;
  gsl_integration_qag(&F, 0.0, R, 1e-15, 1e-13, 2000, GSL_INTEG_GAUSS61, w, &res, &err);
  gsl_integration_workspace_free(w);
  return res;
}
// cosh(k z) / cosh(k zw) and sinh(k z) / cosh(k zw), overflow-free for z <= zw.
double cosh_ratio(double k, double z, double zw) {
  return std::exp(k * (z - zw)) * (1 + std::exp(-2 * k * z)) / (1 + std::exp(-2 * k * zw));
}
double sinh_ratio(double k, double z, double zw) {
  return std::exp(k * (z - zw)) * (1 - std::exp(-2 * k * z)) / (1 + std::exp(-2 * k * zw));
}
}  // namespace

FlatSeries::FlatSeries(double R, double h, const std::function<double(double)>& g, int modes)
    : h_(h) {
  g0_ = 2.0 / (R * R) * quad(g, 0.0, R);
  for (int n = 1; n <= modes; ++n) {
    const double k = j1_zero(n) / R;
    const double j0 = gsl_sf_bessel_J0(k * R);
    k_.push_back(k);
    gn_.push_back(quad(g, k, R) / (0.5 * R * R * j0 * j0));
  }
}

double FlatSeries::P(double r, double z) const {
  double p = g0_ * (h_ - z);
  for (std::size_t n = 0; n < k_.size(); ++n) {
    // sinh(k (h - z)) / cosh(k h)
    const double k = k_[n];
    const double s =
        std::exp(-k * z) * (1 - std::exp(-2 * k * (h_ - z))) / (1 + std::exp(-2 * k * h_));
    p += gn_[n] * gsl_sf_bessel_J0(k * r) * s / k;
  }
  return p;
}

double FlatSeries::dPdz(double r, double z) const {
  double d = -g0_;
  for (std::size_t n = 0; n < k_.size(); ++n) {
    const double k = k_[n];
    const double c =
        std::exp(-k * z) * (1 + std::exp(-2 * k * (h_ - z))) / (1 + std::exp(-2 * k * h_));
    d -= gn_[n] * gsl_sf_bessel_J0(k * r) * c;
  }
  return d;
}

MeniscusCollocation::MeniscusCollocation(const Column& col, int modes)
    : R_(col.radius_m()), za_(col.depth_below_apex_m), zw_(col.wall_height_m()) {
  const int N = modes, M = 4 * modes + 8;
  for (int n = 1; n <= N; ++n) k_.push_back(j1_zero(n) / R_);
  Eigen::MatrixXd A(M, N + 1);
  Eigen::VectorXd b(M);
  for (int j = 0; j < M; ++j) {
    // Chebyshev-Lobatto points in the profile parameter (clustered at apex and contact line).
    const double t = 0.5 * (1 - std::cos(std::numbers::pi * j / (M - 1)));
    const Point2 q = col.profile->at(t);
    A(j, 0) = 1.0;
    for (int n = 0; n < N; ++n)
      A(j, n + 1) = gsl_sf_bessel_J0(k_[n] * q.r) * cosh_ratio(k_[n], za_ + q.z, zw_);
    b[j] = za_ + q.z;  // P = c0 - z + ... = 0  ->  c0 + sum = z
  }
  Eigen::VectorXd scale = A.colwise().norm().transpose();
  for (int c = 0; c <= N; ++c) A.col(c) /= scale[c];
  Eigen::VectorXd x = A.colPivHouseholderQr().solve(b);
  for (int c = 0; c <= N; ++c) x[c] /= scale[c];
  c0_ = x[0];
  a_.assign(x.data() + 1, x.data() + N + 1);
  double s2 = 0;
  const int S = 2000;
  for (int j = 0; j <= S; ++j) {
    const Point2 q = col.profile->at(static_cast<double>(j) / S);
    s2 += std::pow(P(q.r, za_ + q.z), 2);
  }
  rms_ = std::sqrt(s2 / (S + 1)) / zw_;
}

double MeniscusCollocation::P(double r, double z) const {
  double p = c0_ - z;
  for (std::size_t n = 0; n < k_.size(); ++n)
    p += a_[n] * gsl_sf_bessel_J0(k_[n] * r) * cosh_ratio(k_[n], z, zw_);
  return p;
}

std::array<double, 2> MeniscusCollocation::grad(double r, double z) const {
  double pr = 0, pz = -1;
  for (std::size_t n = 0; n < k_.size(); ++n) {
    const double k = k_[n];
    pr += -a_[n] * k * gsl_sf_bessel_J1(k * r) * cosh_ratio(k, z, zw_);
    pz += a_[n] * k * gsl_sf_bessel_J0(k * r) * sinh_ratio(k, z, zw_);
  }
  return {pr, pz};
}

double MeniscusCollocation::focusing_factor() const {
  return -grad(0.0, za_)[1];
}

}  // namespace fj::liquid

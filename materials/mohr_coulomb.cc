#include "materials/mohr_coulomb.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>

#include "materials/return_mapping.h"

namespace geohazard::materials {

namespace {
using Vec3 = Eigen::Vector3d;

/// Gradient of plane (i, j) (sigma_i major, sigma_j minor) for sin(angle) sa:
/// d/dsigma [sigma_i (1 + sa) - sigma_j (1 - sa)].
Vec3 plane_normal(int i, int j, double sa)
{
  Vec3 n = Vec3::Zero();
  n(i) = 1.0 + sa;
  n(j) = -(1.0 - sa);
  return n;
}

/// Principal values of a symmetric tensor in ascending order and, with vectors != nullptr,
/// the unit eigenvectors as columns in the same order. A plane-strain state (t_xz = t_yz = 0,
/// every 2D caller) is decomposed in closed form: the in-plane pair from the 2x2 block, t_zz
/// as the third. Otherwise Eigen's symmetric QR solver.
Vec3 principal(const Tensor2& t, Eigen::Matrix3d* vectors)
{
  if (t(0, 2) != 0.0 || t(1, 2) != 0.0 || t(2, 0) != 0.0 || t(2, 1) != 0.0) {
    Eigen::SelfAdjointEigenSolver<Tensor2> es(
        t, vectors ? Eigen::ComputeEigenvectors : Eigen::EigenvaluesOnly);
    if (vectors) *vectors = es.eigenvectors();
    return es.eigenvalues();
  }
  const double b = 0.5 * (t(0, 1) + t(1, 0));
  const double m = 0.5 * (t(0, 0) + t(1, 1)), h = 0.5 * (t(0, 0) - t(1, 1));
  const double r = std::hypot(h, b);
  // Sorted: three values, each with its direction (in-plane major, in-plane minor, z).
  std::array<std::pair<double, int>, 3> v = {{{m + r, 0}, {m - r, 1}, {t(2, 2), 2}}};
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& c) { return a.first < c.first; });
  if (vectors) {
    const double theta = 0.5 * std::atan2(b, h);  // direction of the in-plane major value
    const double c = std::cos(theta), s = std::sin(theta);
    const Vec3 dir[3] = {Vec3(c, s, 0.0), Vec3(-s, c, 0.0), Vec3(0.0, 0.0, 1.0)};
    for (int k = 0; k < 3; ++k) vectors->col(k) = dir[v[k].second];
  }
  return Vec3(v[0].first, v[1].first, v[2].first);
}
} // namespace

MohrCoulomb::MohrCoulomb(const Elasticity& elasticity, const Strength& strength)
    : el_(elasticity), st_(strength)
{
}

double MohrCoulomb::yield_function(const Tensor2& sigma, double eps_p) const
{
  const Vec3 l = principal(sigma, nullptr);  // ascending: sigma_3, sigma_2, sigma_1
  const double phi = std::atan(st_.tan_friction(eps_p));
  return (l(2) - l(0)) + (l(2) + l(0)) * std::sin(phi) - 2.0 * st_.cohesion(eps_p) * std::cos(phi);
}

Regime MohrCoulomb::frozen_return(const Tensor2& trial, double eps_p, Tensor2& stress) const
{
  const double phi = std::atan(st_.tan_friction(eps_p));
  const double sphi = std::sin(phi), cphi = std::cos(phi);
  const double spsi = std::sin(std::min(st_.psi, phi));
  const double c = st_.cohesion(eps_p);
  const double strength = 2.0 * c * cphi;
  // The elastic test needs the principal values only; the directions only a return.
  Vec3 l = principal(trial, nullptr);
  if ((l(2) - l(0)) + (l(2) + l(0)) * sphi - strength <=
      1e-14 * (std::abs(l(2)) + std::abs(l(0)) + strength)) {
    stress = trial;
    return Regime::elastic;
  }
  Eigen::Matrix3d V;
  l = principal(trial, &V);
  // Principal trial stresses in the order sigma_1 >= sigma_2 >= sigma_3.
  const Vec3 st(l(2), l(1), l(0));
  const double K = el_.bulk_modulus(), G = el_.shear_modulus();
  auto D = [&](const Vec3& n) {  // isotropic elasticity in principal axes
    return ((K - 2.0 * G / 3.0) * n.sum()) * Vec3::Ones() + 2.0 * G * n;
  };
  auto f = [&](const Vec3& s, int i, int j) {
    return plane_normal(i, j, sphi).dot(s) - strength;
  };
  const double scale = std::abs(st(0)) + std::abs(st(2)) + strength;
  const double tol = 1e-12 * scale;
  auto assemble = [&](const Vec3& s) {
    stress = V * Vec3(s(2), s(1), s(0)).asDiagonal() * V.transpose();
  };

  const double f13 = f(st, 0, 2);
  // Main plane.
  const Vec3 a13 = plane_normal(0, 2, sphi), Dn13 = D(plane_normal(0, 2, spsi));
  const Vec3 s_main = st - (f13 / a13.dot(Dn13)) * Dn13;
  if (s_main(0) >= s_main(1) - tol && s_main(1) >= s_main(2) - tol) {
    assemble(s_main);
    return Regime::surface;
  }
  // Edge: sigma_2 left the sextant below sigma_3 (edge sigma_2 = sigma_3, second plane
  // sigma_1 - sigma_2) or above sigma_1 (edge sigma_1 = sigma_2, second plane sigma_2 - sigma_3).
  const bool lower_edge = s_main(1) < s_main(2);
  const int bi = lower_edge ? 0 : 1, bj = lower_edge ? 1 : 2;
  {
    const Vec3 ab = plane_normal(bi, bj, sphi), Dnb = D(plane_normal(bi, bj, spsi));
    Eigen::Matrix2d A;
    A << a13.dot(Dn13), a13.dot(Dnb), ab.dot(Dn13), ab.dot(Dnb);
    const Eigen::Vector2d rhs(f13, f(st, bi, bj));
    const Eigen::Vector2d dg = A.partialPivLu().solve(rhs);
    const Vec3 s = st - dg(0) * Dn13 - dg(1) * Dnb;
    if (dg(0) >= 0.0 && dg(1) >= 0.0 && s(0) >= s(1) - tol && s(1) >= s(2) - tol) {
      assemble(s);
      return Regime::surface;
    }
  }
  // Apex (only a frictional surface has one).
  if (sphi > 0.0) {
    assemble(Vec3::Constant(c * cphi / sphi));
    return Regime::apex;
  }
  // phi = 0 (Tresca) has no apex; both edges are tried.
  const int ci = lower_edge ? 1 : 0, cj = lower_edge ? 2 : 1;
  const Vec3 ab = plane_normal(ci, cj, sphi), Dnb = D(plane_normal(ci, cj, spsi));
  Eigen::Matrix2d A;
  A << a13.dot(Dn13), a13.dot(Dnb), ab.dot(Dn13), ab.dot(Dnb);
  const Eigen::Vector2d dg = A.partialPivLu().solve(Eigen::Vector2d(f13, f(st, ci, cj)));
  assemble(st - dg(0) * Dn13 - dg(1) * Dnb);
  return Regime::surface;
}

Regime MohrCoulomb::update(PlasticState& state, const Tensor2& d_eps, const Tensor2& d_spin,
                           Tangent* tangent) const
{
  return integrate(*this, state, d_eps, d_spin, tangent);
}

} // namespace geohazard::materials

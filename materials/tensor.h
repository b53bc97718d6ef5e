#pragma once
/// Stress and strain tensors of the constitutive laws, and their invariants.
///
/// Sign convention (the one of the whole project): **tension positive**, for stress and strain,
/// as in deal.II and most SPH soil papers (Bui et al. 2008). Stresses are effective stresses
/// [Pa]. Every law works on the full 3D symmetric tensor; a plane-strain caller keeps sigma_zz
/// and passes a zero eps_zz increment. The mean pressure p = -tr(sigma)/3 is positive in
/// compression, which is how soil mechanics quotes it; q = sqrt(3 J2).
///
/// Voigt order where 6-vectors are used: xx, yy, zz, xy, yz, xz, with engineering shear strain
/// (gamma_xy = 2 eps_xy) in strain vectors and tensor shear in stress vectors.
#include <Eigen/Core>
#include <Eigen/LU>  // determinant (j3), inverse
#include <cmath>

namespace geohazard::materials {

/// A symmetric second-order tensor (stress [Pa] or strain [-]).
using Tensor2 = Eigen::Matrix3d;
/// A fourth-order tangent in Voigt form (stress = D strain, engineering shear strain) [Pa].
using Tangent = Eigen::Matrix<double, 6, 6>;
using Voigt = Eigen::Matrix<double, 6, 1>;

/// First invariant tr(sigma) [Pa].
inline double trace(const Tensor2& t) { return t(0, 0) + t(1, 1) + t(2, 2); }

/// Mean pressure p = -tr(sigma)/3 [Pa], positive in compression.
inline double mean_pressure(const Tensor2& sigma) { return -trace(sigma) / 3.0; }

/// Deviatoric part s = sigma - tr(sigma)/3 I.
inline Tensor2 deviator(const Tensor2& t)
{
  Tensor2 s = t;
  const double m = trace(t) / 3.0;
  s(0, 0) -= m;
  s(1, 1) -= m;
  s(2, 2) -= m;
  return s;
}

/// J2 = s:s/2 [Pa^2].
inline double j2(const Tensor2& t)
{
  const Tensor2 s = deviator(t);
  return 0.5 * (s.array() * s.array()).sum();
}

/// J3 = det(s) [Pa^3].
inline double j3(const Tensor2& t) { return deviator(t).determinant(); }

/// Von Mises equivalent stress q = sqrt(3 J2) [Pa].
inline double von_mises(const Tensor2& t) { return std::sqrt(3.0 * j2(t)); }

/// Lode angle theta in [-pi/6, pi/6] from sin(3 theta) = -3 sqrt(3) J3 / (2 J2^1.5): theta = +pi/6
/// on the triaxial compression meridian (sigma_1 = sigma_2 > sigma_3 with tension positive, i.e.
/// the two lateral stresses less compressive than the axial one), -pi/6 in triaxial extension.
/// Returns 0 for a hydrostatic state.
inline double lode_angle(const Tensor2& t)
{
  const double J2 = j2(t);
  if (J2 <= 1e-300)
    return 0.0;
  double s3 = -1.5 * std::sqrt(3.0) * j3(t) / std::pow(J2, 1.5);
  s3 = s3 > 1.0 ? 1.0 : (s3 < -1.0 ? -1.0 : s3);
  return std::asin(s3) / 3.0;
}

/// Stress in Voigt form (tensor shear).
inline Voigt to_voigt_stress(const Tensor2& t)
{
  Voigt v;
  v << t(0, 0), t(1, 1), t(2, 2), t(0, 1), t(1, 2), t(0, 2);
  return v;
}

/// Strain in Voigt form (engineering shear).
inline Voigt to_voigt_strain(const Tensor2& t)
{
  Voigt v;
  v << t(0, 0), t(1, 1), t(2, 2), 2.0 * t(0, 1), 2.0 * t(1, 2), 2.0 * t(0, 2);
  return v;
}

/// Stress tensor from Voigt form (tensor shear).
inline Tensor2 from_voigt_stress(const Voigt& v)
{
  Tensor2 t;
  t << v(0), v(3), v(5), v(3), v(1), v(4), v(5), v(4), v(2);
  return t;
}

/// Strain tensor from Voigt form (engineering shear).
inline Tensor2 from_voigt_strain(const Voigt& v)
{
  Tensor2 t;
  t << v(0), 0.5 * v(3), 0.5 * v(5), 0.5 * v(3), v(1), 0.5 * v(4), 0.5 * v(5), 0.5 * v(4), v(2);
  return t;
}

/// Objective rotation of a stress by a spin increment dW = W dt (W = (grad v - grad v^T)/2,
/// W_ij = (dv_i/dx_j - dv_j/dx_i)/2), the Jaumann part of the stress update:
/// sigma <- R sigma R^T with the Hughes-Winget rotation R = (I - dW/2)^-1 (I + dW/2), which is
/// exactly orthogonal, so the invariants are unchanged to round-off for any increment; to first
/// order it is sigma + dW sigma - sigma dW (Hughes & Winget 1980). For the skew A = dW/2 with
/// axial vector a (A x = a x x) this Cayley transform is R = I + 2 (A + A^2) / (1 + |a|^2),
/// with A^2 = a a^T - |a|^2 I: no matrix inverse. dW must be skew.
inline Tensor2 rotate_by_spin(const Tensor2& sigma, const Tensor2& spin_increment)
{
  const Tensor2 A = 0.5 * spin_increment;
  const double a0 = A(2, 1), a1 = A(0, 2), a2 = A(1, 0);
  const double a_sq = a0 * a0 + a1 * a1 + a2 * a2;
  const double f = 2.0 / (1.0 + a_sq);
  Tensor2 R;
  R << 1.0 - f * (a_sq - a0 * a0), f * (a0 * a1 - a2), f * (a0 * a2 + a1),
      f * (a0 * a1 + a2), 1.0 - f * (a_sq - a1 * a1), f * (a1 * a2 - a0),
      f * (a0 * a2 - a1), f * (a1 * a2 + a0), 1.0 - f * (a_sq - a2 * a2);
  return R * sigma * R.transpose();
}

} // namespace geohazard::materials

#pragma once
/// PM4Sand, version 3.1: the stress-ratio controlled, critical-state compatible, bounding-surface
/// sand plasticity model of Boulanger & Ziotopoulou (2017, report UCD/CGM-17/01, "the manual";
/// equation numbers below are the manual's), for liquefaction analyses.
///
/// Plane strain, as in the manual: the model works on the in-plane components (xx, yy, xy) of
/// the effective stress, with p = (sigma_xx + sigma_yy)/2 (eq. 1), the in-plane deviator
/// s = sigma - p I and stress ratio r = s/p (eq. 2). The caller passes full 3D tensors with
/// tension positive (materials/tensor.h); internally the manual's compression-positive signs are
/// used. The out-of-plane stress sigma_zz does not enter the yield, bounding, dilatancy or
/// critical surfaces; it is carried elastically from the elastic part of the in-plane
/// volumetric strain, d sigma_zz = (K - 2G/3) d eps_v^e with d eps_v^e = d eps_v - <L> D, so it
/// follows the mean-stress changes (it drops with p under undrained loading). eps_zz
/// increments, out-of-plane shear strains and out-of-plane stress components are not used
/// (plane strain); the out-of-plane shear stresses stay zero.
///
/// Stages: a new point starts in its elastic stage (eq. 12 without the fabric and stress-ratio
/// factors, alpha follows r), for gravity and initial stress; begin_plastic() switches it to
/// the plastic model and resolves the per-point parameters A_do and z_max from the state then.
/// set_post_shake() turns on the post-shaking reconsolidation modulus factor F_sed (eq. 93-95).
///
/// Integration: explicit, each call split into sub-increments no larger than
/// max_strain_increment (any tensor strain component), each integrated by modified Euler with
/// error control (Sloan 1987; relative stress error <= tolerance), after an elastic predictor
/// with the exact yield-surface intersection (Pegasus iteration) at elastic-plastic transitions.
/// After each sub-increment the consistency f = 0 is restored by correcting the back-stress
/// ratio alpha (the stress is kept). Stress reversals (eq. 31-34: alpha_in, alpha_in^true,
/// alpha_in^p and the fabric at reversal) are detected at the start of each sub-increment from
/// the elastic trial direction.

#include "materials/pm4sand_parameters.h"
#include "materials/tensor.h"

namespace geohazard::materials {

/// An in-plane symmetric tensor (xx, yy, xy tensor components) in the manual's sign
/// convention; ":" is the full double contraction (xy counted twice).
struct Sym2 {
  double xx = 0, yy = 0, xy = 0;
  Sym2() = default;
  Sym2(double a, double b, double c) : xx(a), yy(b), xy(c) {}
  Sym2 operator+(const Sym2& o) const { return {xx + o.xx, yy + o.yy, xy + o.xy}; }
  Sym2 operator-(const Sym2& o) const { return {xx - o.xx, yy - o.yy, xy - o.xy}; }
  Sym2 operator*(double k) const { return {xx * k, yy * k, xy * k}; }
  Sym2& operator+=(const Sym2& o) {
    xx += o.xx;
    yy += o.yy;
    xy += o.xy;
    return *this;
  }
  double dot(const Sym2& o) const { return xx * o.xx + yy * o.yy + 2.0 * xy * o.xy; }
  double norm() const { return std::sqrt(dot(*this)); }
  double trace() const { return xx + yy; }
  /// In-plane deviator a - tr(a)/2 I.
  Sym2 deviator() const {
    const double h = 0.5 * (xx + yy);
    return {xx - h, yy - h, xy};
  }
  static Sym2 identity() { return {1.0, 1.0, 0.0}; }
};

/// Per-point state of PM4Sand.
struct Pm4SandState {
  Tensor2 stress = Tensor2::Zero();  ///< effective stress [Pa], tension positive, full 3D
  // Internal variables, manual's sign convention (compression positive), in-plane.
  Sym2 alpha;       ///< back-stress ratio alpha [-] (eq. 3)
  Sym2 alpha_in;    ///< apparent back-stress ratio at the last reversal alpha_in^app [-] (eq. 32)
  Sym2 alpha_in_p;  ///< alpha_in before the last reversal alpha_in^p [-]
  Sym2 alpha_in_true;  ///< true back-stress ratio at the last reversal alpha_in^true [-]
  Sym2 alpha_in_max;   ///< largest negative alpha components seen at reversals [-]
  Sym2 alpha_in_min;   ///< smallest positive alpha components seen at reversals [-]
  Sym2 fabric;         ///< fabric-dilatancy tensor z [-] (eq. 57)
  Sym2 fabric_in;      ///< fabric at the last reversal z_in [-]
  double z_cum = 0;    ///< cumulative fabric path length z_cum [-] (eq. 59)
  double z_peak = 0;   ///< peak fabric magnitude z_peak [-]
  double p_zp = 0;     ///< mean stress at the last update of the peak fabric product p_zp [Pa]
  double z_xp = 0;     ///< peak of |z| p at reversals [Pa]
  bool p_zp_unset = true;
  double eps_v = 0;         ///< accumulated in-plane volumetric strain, compression positive [-]
  double A_do = 0;          ///< resolved dilatancy parameter of this point [-]
  double z_max = 0;         ///< resolved fabric limit of this point [-]
  double p_min = 0;         ///< minimum mean stress p_min [Pa]
  double G = 0;             ///< current elastic shear modulus [Pa]
  double L = 0;             ///< last plastic multiplier <L> [-]
  bool plastic = false;     ///< false: elastic stage; true: PM4Sand
  bool post_shake = false;  ///< post-shaking reconsolidation factor on
};

namespace pm4sand_detail {
struct Point;
struct Rates;
}  // namespace pm4sand_detail

class PM4Sand {
 public:
  /// Resolves the parameters (throws std::invalid_argument for values out of range).
  explicit PM4Sand(const Pm4SandParameters& parameters);

  /// A point at the effective stress sigma0 [Pa] (tension positive), in its elastic stage.
  Pm4SandState initial_state(const Tensor2& sigma0) const;

  /// Switches a point from its elastic stage to the plastic model at its current stress:
  /// p_min, A_do (Bolton, eq. 76) and z_max (eq. 78) from xi_R of this state, alpha = r scaled
  /// inside the bounding and dilatancy surfaces, reversal history reset.
  void begin_plastic(Pm4SandState& state) const;

  /// Turns on the post-shaking reconsolidation (F_sed, eq. 93-95).
  void set_post_shake(Pm4SandState& state) const { state.post_shake = true; }

  /// Advances the state by the strain increment d_eps and the spin increment d_spin (W dt),
  /// both full 3D, tension positive: Jaumann rotation of the stress and of the tensorial
  /// internal variables, then the elastic stage or the sub-stepped PM4Sand integration.
  void update(Pm4SandState& state, const Tensor2& d_eps, const Tensor2& d_spin) const;

  const Pm4SandConstants& constants() const { return c_; }

  /// Relative state parameter index xi_R = D_R,cs - D_R with D_R,cs = R / (Q - ln(100 p/p_A))
  /// (eq. 6-7) for the relative density D_R [-] and mean stress p [Pa].
  double xi_R(double D_R, double p) const;
  /// Bounding and dilatancy stress ratios M^b, M^d for xi_R (eq. 8-9).
  void surfaces(double xi, double& M_b, double& M_d) const;
  /// Yield function f = |s - p alpha| - sqrt(1/2) m p [Pa] (eq. 3), manual signs.
  double yield_function(const Sym2& sigma, const Sym2& alpha) const;
  /// Current relative density from the void ratio e = e_0 - (1 + e_0) eps_v (eq. 5).
  double relative_density(const Pm4SandState& state) const;
  /// Stress ratio q/p = 2 sqrt(((s_xx - s_yy)/2)^2 + s_xy^2)/p of a stress (manual signs).
  static double stress_ratio(const Sym2& sigma);

 private:
  using Point = pm4sand_detail::Point;
  using Rates = pm4sand_detail::Rates;
  double shear_modulus(const Point& x, const Pm4SandState& s) const;
  Rates rates(const Point& x, const Pm4SandState& s, const Sym2& d_eps) const;
  void detect_reversal(Pm4SandState& s, const Point& x, const Sym2& d_eps) const;
  void elastic_step(Point& x, const Pm4SandState& s, const Sym2& d_eps) const;
  double intersection(const Point& x, const Pm4SandState& s, const Sym2& d_eps, double a0,
                      double a1) const;
  void plastic_substep(Point& x, Pm4SandState& s, const Sym2& d_eps) const;
  void modified_euler(Point& x, Pm4SandState& s, const Sym2& d_eps) const;
  void restore_consistency(Point& x, const Pm4SandState& s) const;

  Pm4SandConstants c_;
  double tol_f_;  ///< yield function tolerance [Pa]
};

}  // namespace geohazard::materials

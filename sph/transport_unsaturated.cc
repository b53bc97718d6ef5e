// The unsaturated medium of the transport module (sph.transport.retention): Richards' equation
// in Celia's mixed form for the pore water's freshwater head h, with the pressure head
// psi = h - z,
//   d theta / dt + div q = 0,   q = -K_0 (mu_0 / mu(c)) k_rel(psi) (grad h + rho_r(c) e_z),
//   theta(psi) = n S(psi) for psi < 0, n + S_s psi for psi >= 0,
// S(psi) and k_rel(psi) from materials/retention.h (the FEM stage's and the soil's laws).
// Each hydraulic sub-step of tau is a backward-Euler step solved with modified Picard
// iterations (Celia, Bouloutas & Zarba 1990): theta(h^(m+1)) ~ theta^m + C^m (h^(m+1) - h^m),
// C = d theta / d psi, and k_rel at h^m, on the pairs and with the wall rules of the saturated
// flow (sph/transport_flow.cc), k_rel entering each pair as the mean of its two particles'. The
// water content the sub-step ends with is its water balance, theta_old + tau (source - sum_j
// Q_ij) / V, not theta(h): the water is then conserved to round-off whatever the Picard
// tolerance, and the solute's storage V (theta + rho_b K_d) follows the same water. A sub-step
// whose iterations do not converge, or that changes a particle's water content by more than
// sph.transport.water_content_step, is halved; the next one grows back.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "sph/transport.h"
#include "sph/transport_flow_law.h"

namespace geohazard::sph {

double TransportModule::water_content(double psi, double& capacity, double& k_rel) const {
  if (psi >= 0) {
    capacity = Ss_;
    k_rel = 1;
    return n_ * retention_.s_sat + Ss_ * psi;
  }
  const materials::RetentionState s = retention_.state(psi);
  capacity = n_ * s.capacity;
  k_rel = s.k_rel;
  return n_ * s.saturation;
}

void TransportModule::relative_conductivities(const ParticleSet& ps, std::vector<double>* theta,
                                              std::vector<double>* capacity) {
  const std::size_t n = ps.n_active();
  const std::int32_t* kind = ps.kind();
  const double* x = ps.data(Field::position);
  const FlowLaw law = flow_law();
  kr_.assign(n, 1.0);
  if (theta) theta->assign(n, 0.0);
  if (capacity) capacity->assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) continue;
    double C, k;
    const double t = water_content(head_[i] - law.z(&x[2 * i]), C, k);
    kr_[i] = k;
    if (theta) (*theta)[i] = t;
    if (capacity) (*capacity)[i] = C;
  }
  // A wall lends its image's k_rel to the pairs through an impermeable part.
  for (std::size_t j = 0; j < n; ++j) {
    if (kind[j] != Kind::wall || image_first_[j + 1] == image_first_[j]) continue;
    double k = 0;
    for (std::uint32_t m = image_first_[j]; m < image_first_[j + 1]; ++m)
      k += image_weight_[m] * kr_[image_other_[m]];
    kr_[j] = k;
  }
}

void TransportModule::write_water_state(ParticleSet& ps, const std::vector<double>* theta) {
  const std::size_t n = ps.n_active();
  const std::int32_t* kind = ps.kind();
  const double* x = ps.data(Field::position);
  double* t = ps.data(Field::water_content);
  double* S = ps.data(Field::saturation);
  const FlowLaw law = flow_law();
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) continue;
    const double psi = head_[i] - law.z(&x[2 * i]);
    double C, k;
    t[i] = theta ? (*theta)[i] : water_content(psi, C, k);
    S[i] = psi >= 0 ? retention_.s_sat : retention_.saturation(psi);
  }
}

void TransportModule::steady_unsaturated(ParticleSet& ps) {
  const std::size_t n = ps.n_active();
  const std::int32_t* kind = ps.kind();
  flow_walls(ps, time_);
  store_diag_.assign(n, 0.0);
  store_rhs_.assign(n, 0.0);
  auto largest_change = [&](const std::vector<double>& old) {
    double change = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (kind[i] == Kind::fluid) change = std::max(change, std::abs(head_[i] - old[i]));
    return change;
  };
  // The saturated flow first, then Picard iterations on k_rel. The relaxation is halved when a
  // step does not shrink the change (an oscillation between the wet and dry sides of a steep
  // k_rel) and regrown towards 1 otherwise.
  kr_.clear();
  solve_heads(ps, false);
  const std::vector<double> saturated = head_;
  double omega = 1, previous = 1e300, change = 1e300;
  std::vector<double> old;
  int it = 0;
  for (; it < picard_iterations_ && !(change < head_tolerance_); ++it) {
    relative_conductivities(ps, nullptr, nullptr);
    old = head_;
    solve_heads(ps, false);
    for (std::size_t i = 0; i < n; ++i)
      if (kind[i] == Kind::fluid) head_[i] = old[i] + omega * (head_[i] - old[i]);
    change = largest_change(old);
    omega = change >= previous ? std::max(0.05, 0.5 * omega) : std::min(1.0, 1.25 * omega);
    previous = change;
  }
  // Rain on dry ground defeats them: Picard swings between a wet and a dry column. The steady
  // state is then the end of the transient flow from the saturated solution (the water table
  // of the heads with the ground above it drained to its suction), in backward-Euler steps
  // from the time the water takes to cross one spacing at K_0, each as long as its Picard
  // iterations allow (an easy one doubles the next, a failed one is halved). It is steady when
  // a step of at least that time changes no head by the tolerance.
  int march = 0;
  if (!(change < head_tolerance_)) {
    head_ = saturated;
    std::vector<double> theta;
    relative_conductivities(ps, &theta, nullptr);
    const double tau0 = env_.dp * n_ / K0_;
    double tau = tau0;
    change = 1e300;
    for (; march < 40 * picard_iterations_; ++march) {
      old = head_;
      if (!picard_step(ps, tau, theta)) {
        head_ = old;
        tau *= 0.5;
        continue;
      }
      it += last_picard_;
      change = largest_change(old);
      relative_conductivities(ps, &theta, nullptr);
      if (change < head_tolerance_ && tau >= tau0) break;
      if (last_picard_ <= easy_iterations()) tau *= 2;
    }
    store_diag_.assign(n, 0.0);
    store_rhs_.assign(n, 0.0);
  }
  last_picard_ = it;
  most_picard_ = std::max(most_picard_, it);
  if (!(change < head_tolerance_)) {
    std::ostringstream m;
    m << "transport: the steady unsaturated flow did not converge in " << picard_iterations_
      << " Picard iterations nor in " << march << " steps of its transient flow (largest head "
      << "change " << change << " m, target " << head_tolerance_ << " m); raise "
      << "sph.transport.picard_iterations or sph.transport.head_tolerance";
    throw core::NumericalError(m.str());
  }
  flow_fluxes(ps);
  write_water_state(ps, nullptr);
}

bool TransportModule::picard_step(const ParticleSet& ps, double tau,
                                  const std::vector<double>& theta_old) {
  const std::size_t n = ps.n_active();
  const std::int32_t* kind = ps.kind();
  std::vector<double> theta, capacity, old;
  for (int it = 1; it <= picard_iterations_; ++it) {
    relative_conductivities(ps, &theta, &capacity);
    for (std::size_t i = 0; i < n; ++i) {
      if (kind[i] != Kind::fluid) continue;
      store_diag_[i] = volume_[i] * capacity[i] / tau;
      store_rhs_[i] = volume_[i] * (capacity[i] * head_[i] - theta[i] + theta_old[i]) / tau;
    }
    old = head_;
    solve_heads(ps, false);
    double change = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (kind[i] == Kind::fluid) change = std::max(change, std::abs(head_[i] - old[i]));
    last_picard_ = it;
    if (!std::isfinite(change)) return false;
    if (change < head_tolerance_) {
      most_picard_ = std::max(most_picard_, it);
      return true;
    }
  }
  return false;
}

void TransportModule::unsaturated_step(ParticleSet& ps, double dt) {
  const std::size_t n = ps.n_active();
  const std::int32_t* kind = ps.kind();
  const double* t_field = ps.data(Field::water_content);
  std::vector<double> theta(t_field, t_field + n), theta_new(n, 0.0), h_old = head_;
  std::vector<double> q_sum(advect_.size(), 0.0), c_sum(n, 0.0);
  store_diag_.assign(n, 0.0);
  store_rhs_.assign(n, 0.0);
  // length: the sub-step the control asks for; the last of a step is clipped to its end.
  double done = 0, length = flow_substep_ > 0 ? 2 * flow_substep_ : dt;
  int substeps = 0;
  WaterBalance wb;
  while (done < dt * (1 - 1e-12)) {
    const double tau = std::min(length, dt - done);
    flow_walls(ps, time_ + done + tau);
    head_ = h_old;
    if (!picard_step(ps, tau, theta)) {
      length = 0.5 * tau;
      if (length < 1e-6 * dt) {
        std::ostringstream m;
        m << "transport: the unsaturated flow's Picard iterations do not converge at t = "
          << time_ + done << " s even in a sub-step of " << tau
          << " s; raise sph.transport.picard_iterations or sph.transport.head_tolerance";
        throw core::NumericalError(m.str());
      }
      continue;
    }
    flow_fluxes(ps);
    // The water content the sub-step ends with: its water balance. A sub-step that changes a
    // particle's by more than water_content_step is too long for the front it moves: halved.
    double largest = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (kind[i] != Kind::fluid) continue;
      double net = source_[i];
      for (std::uint32_t e = first_[i]; e < first_[i + 1]; ++e) net -= advect_[e];
      theta_new[i] = theta[i] + tau * net / volume_[i];
      largest = std::max(largest, std::abs(theta_new[i] - theta[i]));
    }
    if (largest > theta_step_ && tau > 1e-6 * dt) {
      length = 0.5 * tau;
      continue;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (kind[i] != Kind::fluid) continue;
      wb.in += tau * source_[i];
      for (std::uint32_t e = first_[i]; e < first_[i + 1]; ++e) {
        const std::uint32_t j = other_[e];
        q_sum[e] += tau * advect_[e];
        if (kind[j] != Kind::wall) continue;
        const int hb = head_box_[j];
        if (hb >= 0 && head_boxes_[hb].word != "inflow")
          (advect_[e] > 0 ? wb.out : wb.in) += tau * std::abs(advect_[e]);
        else
          wb.walls -= tau * advect_[e];
      }
      theta[i] = theta_new[i];
      c_sum[i] += tau * source_c_[i];
    }
    h_old = head_;
    done += tau;
    ++substeps;
    flow_substep_ = length;
    if (largest < 0.5 * theta_step_ && last_picard_ <= easy_iterations()) length *= 2;
  }
  for (std::size_t e = 0; e < advect_.size(); ++e) advect_[e] = q_sum[e] / dt;
  for (std::size_t i = 0; i < n; ++i) source_c_[i] = c_sum[i] / dt;
  write_water_state(ps, &theta);
  water_balance_.in += wb.in;
  water_balance_.out += wb.out;
  water_balance_.walls += wb.walls;
  most_flow_substeps_ = std::max(most_flow_substeps_, substeps);
}

double TransportModule::water(const ParticleSet& ps) const {
  const double* m = ps.data(Field::mass);
  const double* rho = ps.data(Field::density);
  const double* theta = unsaturated_ ? ps.data(Field::water_content) : nullptr;
  double sum = 0;
  for (std::size_t i = 0; i < ps.n_active(); ++i)
    if (ps.kind()[i] == Kind::fluid) sum += m[i] / rho[i] * (theta ? theta[i] : n_);
  return sum;
}

}  // namespace geohazard::sph

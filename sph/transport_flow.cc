// The pore water's flow through the fixed medium of the transport module (flow = darcy):
// the freshwater head h = p / (rho_0 g) + z of Darcy's law with a density and a viscosity that
// follow the concentration (Boussinesq: the volume balance of the water),
//   S_s dh/dt + div q = 0,   q = -K_0 (mu_0 / mu(c)) (grad h + rho_r(c) e_z),
//   rho_r = (rho(c) - rho_0) / rho_0 = (rho_s / rho_0 - 1) c,  mu(c) = mu_0 + (mu_s - mu_0) c,
// solved implicitly once per step (steady when S_s = 0) on the pairs of the transport's
// Laplacian: the water leaving i for j is
//   Q_ij = C_ij kappa_ij [(h_i - h_j) + rho_r,ij (z_i - z_j)],
// C_ij the Laplacian's pair weight, kappa_ij the harmonic mean of K_0 mu_0 / mu. The same Q_ij
// carry the solute (sph/transport.cc), so the flow the solute sees is divergence-free on the
// particles (a uniform c stays uniform whatever the flow). Walls:
// - impermeable: the pair of i with a wall is the pair of i with the wall's image j',
//   Q = C_ij kappa_ij' [(h_i - h_j') + rho_r,ij' (z_i - z_j')] (the wall lends the head of the
//   image continued hydrostatically to its own place), so that each pair with a wall is
//   cancelled by its mirror twin and no water crosses, and a water at rest stays at rest
//   however its density is layered (lending the image's phi = h + rho_r z instead, the
//   piezometric head of uniform water, drives a flow along a wall across the layers);
// - head H: h = H on the wall surface (the wall lends 2 H - h_image);
// - sea Z: sea water of c = 1 standing to the level Z: h = z + (rho_s / rho_0) (Z - z) on the
//   wall surface below Z (impermeable above);
// - inflow Q: Q [m/s] into the medium across the box's wall surface, shared among the medium
//   particles by their weights with the box's walls (impermeable otherwise); the water brings
//   the concentration of the sph.transport.boundaries box its walls lie in (0 in none).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/parameters.h"
#include "sph/retention_keys.h"
#include "sph/transport.h"
#include "sph/transport_flow_law.h"

namespace geohazard::sph {

TransportModule::~TransportModule() = default;

void TransportModule::read_flow(const core::Parameters& prm) {
  const std::string& file = prm.source_file();
  flow_ = prm.text("sph.transport.flow") == "darcy" ? Flow::darcy : Flow::uniform;
  K0_ = prm.real("sph.transport.hydraulic_conductivity");
  Ss_ = prm.real("sph.transport.specific_storage");
  rho_s_ = prm.real("sph.transport.solute_density");
  if (rho_s_ == 0) rho_s_ = rho_f_;
  mu0_ = prm.real("sph.transport.fluid_viscosity");
  mu_s_ = prm.real("sph.transport.solute_viscosity");
  if (mu_s_ == 0) mu_s_ = mu0_;
  head_boxes_ =
      read_wall_boxes(prm, "sph.transport.heads", env_.dim, {"head", "sea", "inflow"}, "H",
                      "the head [m] (head), the sea level [m] (sea) or the inflow "
                      "[m/s] (inflow)");
  for (const auto& b : head_boxes_) heads_vary_ = heads_vary_ || !b.series.empty();
  if (flow_ == Flow::darcy) {
    bool fixes_head = false;
    for (const auto& b : head_boxes_) fixes_head = fixes_head || b.word != "inflow";
    if (!fixes_head)
      throw core::InputError(file, "sph.transport.heads",
                             "flow = darcy needs a box of walls at a head or a sea level: "
                             "without one the head is not fixed");
    const auto q = prm.tuples("sph.transport.darcy_flux");
    if (q.size() == 1 && (q[0][0] != 0 || q[0][1] != 0))
      throw core::InputError(file, "sph.transport.darcy_flux",
                             "flow = darcy computes the flux from the heads: leave darcy_flux "
                             "at 0, 0");
  } else if (!head_boxes_.empty()) {
    throw core::InputError(file, "sph.transport.heads", "heads need flow = darcy");
  }
  flow_varies_ = rho_s_ != rho_f_ || mu_s_ != mu0_ || heads_vary_;
  unsaturated_ = read_retention(prm, "sph.transport", retention_);
  head_tolerance_ = prm.real("sph.transport.head_tolerance");
  picard_iterations_ = static_cast<int>(prm.integer("sph.transport.picard_iterations"));
  theta_step_ = prm.real("sph.transport.water_content_step");
  if (unsaturated_ && flow_ != Flow::darcy)
    throw core::InputError(file, "sph.transport.retention",
                           "an unsaturated medium needs flow = darcy (its water content follows "
                           "the heads)");
}

FlowLaw TransportModule::flow_law() const {
  return FlowLaw(env_, rho_s_ / rho_f_, K0_, mu0_, mu_s_);
}

void TransportModule::flow_walls(const ParticleSet& ps, double t) {
  const std::size_t n = ps.n_active();
  const std::int32_t* kind = ps.kind();
  const FlowFields f(ps, flow_law());
  const FlowLaw& law = f.law;
  for (auto& b : head_boxes_) b.set_time(t);
  // Each wall's box among the heads, its concentration and its image's c.
  head_box_.assign(n, -1);
  wall_c_.assign(n, 0.0);
  image_c_.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::wall) continue;
    double ci = 0;
    for (std::uint32_t k = image_first_[i]; k < image_first_[i + 1]; ++k)
      ci += image_weight_[k] * f.c[image_other_[k]];
    image_c_[i] = ci;
    const int tb = wall_box_[i];
    wall_c_[i] = tb >= 0 ? wall_boxes_[tb].value : ci;
    const double b[2] = {0.5 * (f.x[2 * i] + f.image[2 * i]),
                         0.5 * (f.x[2 * i + 1] + f.image[2 * i + 1])};
    for (std::size_t k = 0; k < head_boxes_.size(); ++k)
      if (head_boxes_[k].holds(b, 2)) {
        const bool dry = head_boxes_[k].word == "sea" && law.z(b) >= head_boxes_[k].value;
        if (!dry) head_box_[i] = static_cast<int>(k);
        break;
      }
  }
  // The length of the box's part of the wall surface a first-layer wall particle stands for:
  // the stretch of dp along the surface about its surface point, clipped to the box (so that
  // the box's inflow is Q times its own length, not a whole number of spacings).
  auto surface_in_box = [&](std::size_t i, const WallBox& box) {
    const double nx = f.x[2 * i] - f.image[2 * i], ny = f.x[2 * i + 1] - f.image[2 * i + 1];
    const double norm = std::hypot(nx, ny);
    const double tangent[2] = {-ny / norm, nx / norm};
    const double b[2] = {0.5 * (f.x[2 * i] + f.image[2 * i]),
                         0.5 * (f.x[2 * i + 1] + f.image[2 * i + 1])};
    double lo = -0.5 * env_.dp, hi = 0.5 * env_.dp;  // along the tangent from b
    for (int d = 0; d < 2; ++d) {
      if (std::abs(tangent[d]) < 1e-12) continue;  // the box holds b in this direction already
      double a = (box.lo[d] - b[d]) / tangent[d], e = (box.hi[d] - b[d]) / tangent[d];
      if (a > e) std::swap(a, e);
      lo = std::max(lo, a);
      hi = std::min(hi, e);
    }
    return std::max(0.0, hi - lo);
  };
  // The inflow boxes' water, shared by the weights with their walls.
  std::vector<double> box_weight(head_boxes_.size(), 0.0), box_length(head_boxes_.size(), 0.0),
      box_c(head_boxes_.size(), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const int k = kind[i] == Kind::wall ? head_box_[i] : -1;
    if (k < 0 || head_boxes_[k].word != "inflow") continue;
    const double gap = std::hypot(f.x[2 * i] - f.image[2 * i], f.x[2 * i + 1] - f.image[2 * i + 1]);
    if (gap < 1.2 * env_.dp) box_length[k] += surface_in_box(i, head_boxes_[k]);
    box_c[k] = wall_box_[i] >= 0 ? wall_boxes_[wall_box_[i]].value : 0.0;
  }
  auto inflow_wall = [&](std::uint32_t j) {
    return kind[j] == Kind::wall && head_box_[j] >= 0 && head_boxes_[head_box_[j]].word == "inflow";
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) continue;
    for (std::uint32_t e = first_[i]; e < first_[i + 1]; ++e)
      if (inflow_wall(other_[e])) box_weight[head_box_[other_[e]]] += conduct_[e];
  }
  source_.assign(n, 0.0);
  source_c_.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) continue;
    for (std::uint32_t e = first_[i]; e < first_[i + 1]; ++e) {
      const std::uint32_t j = other_[e];
      const int hb = head_box_[j];
      if (!inflow_wall(j) || box_weight[hb] <= 0) continue;
      const double inflow = head_boxes_[hb].value * box_length[hb] * conduct_[e] / box_weight[hb];
      source_[i] += inflow;
      source_c_[i] += inflow * box_c[hb];
    }
  }
}

void TransportModule::solve_heads(const ParticleSet& ps, bool reuse) {
  const std::size_t n = ps.n_active();
  const std::int32_t* kind = ps.kind();
  const FlowFields f(ps, flow_law());
  const FlowLaw& law = f.law;
  auto kr = [&](std::size_t i) { return kr_.empty() ? 1.0 : kr_[i]; };
  // The pair's conductance with the harmonic mean of the two particles' kappa (and the
  // arithmetic mean of their k_rel: the harmonic one would take the dry side's across a wetting
  // front, which then could not advance into dry ground).
  auto conductance = [&](std::uint32_t e, double ki, double kj) {
    return conduct_[e] * 2 * ki * kj / (ki + kj);
  };
  // The unknowns: the heads of the medium's particles.
  std::vector<int> unknown(n, -1);
  int N = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (kind[i] == Kind::fluid) unknown[i] = N++;

  // The equations: sum_j Q_ij + store_diag_i h_i = store_rhs_i + source_i. The matrix follows c
  // only through the viscosity, and the saturation through k_rel: with mu_s = mu_0, a saturated
  // medium and the same storage its factors are kept, and a step assembles and solves with new
  // buoyancy only. A sea level that moves changes which walls are wet, and with them the matrix.
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(N);
  const bool same = reuse && solver_ && factored_n_ == N && mu_s_ == mu0_ && kr_.empty() &&
                    factored_store_ == store_diag_ && factored_head_box_ == head_box_;
  auto add = [&](int r, int col, double v) {
    if (!same) triplets.emplace_back(r, col, v);
  };
  if (head_.size() != n) head_.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) continue;
    const int row = unknown[i];
    const double zi = f.z(i), ri = law.rho_r(f.c[i]), ki = law.kappa(f.c[i]), kri = kr(i);
    double diagonal = 0;
    for (std::uint32_t e = first_[i]; e < first_[i + 1]; ++e) {
      const std::uint32_t j = other_[e];
      const double zj = f.z(j);
      if (kind[j] == Kind::fluid) {
        const double w = conductance(e, ki, law.kappa(f.c[j])) * 0.5 * (kri + kr(j));
        diagonal += w;
        add(row, unknown[j], -w);
        rhs[row] -= w * 0.5 * (ri + law.rho_r(f.c[j])) * (zi - zj);
        continue;
      }
      const int hb = head_box_[j];
      if (hb >= 0 && head_boxes_[hb].word != "inflow") {
        // At a head: h_j = 2 H_s - h_image, with H_s the head on the wall surface.
        const double zs = f.surface_z(j), Hs = law.surface_head(head_boxes_[hb], zs);
        const double krs = kr_.empty() ? 1.0 : retention_.relative_conductivity(Hs - zs);
        const double w = conductance(e, ki, law.kappa(wall_c_[j])) * 0.5 * (kri + krs);
        diagonal += w;
        for (std::uint32_t k = image_first_[j]; k < image_first_[j + 1]; ++k)
          add(row, unknown[image_other_[k]], w * image_weight_[k]);
        rhs[row] += w * 2 * Hs - w * 0.5 * (ri + law.rho_r(wall_c_[j])) * (zi - zj);
      } else {
        // Impermeable (or an inflow box): the pair of i with the image j', with the image's
        // conductivity in the pair's means (so that its mirror twin, the pair of the particle
        // at j' with the wall that mirrors i, has the same and cancels it).
        const double w = conductance(e, ki, law.kappa(image_c_[j])) * 0.5 * (kri + kr(j));
        diagonal += w;
        for (std::uint32_t k = image_first_[j]; k < image_first_[j + 1]; ++k)
          add(row, unknown[image_other_[k]], -w * image_weight_[k]);
        rhs[row] -= w * 0.5 * (ri + law.rho_r(image_c_[j])) * (zi - f.image_z(j));
      }
    }
    diagonal += store_diag_[i];
    rhs[row] += store_rhs_[i] + source_[i];
    add(row, row, diagonal);
  }
  if (!same) {
    Eigen::SparseMatrix<double> A(N, N);
    A.setFromTriplets(triplets.begin(), triplets.end());
    solver_ = std::make_unique<FlowSolver>();
    solver_->compute(A);
    if (solver_->info() != Eigen::Success)
      throw core::NumericalError("transport: the flow's head equations are singular (" +
                                 solver_->lastErrorMessage() + ")");
    factored_n_ = N;
    factored_store_ = store_diag_;
    factored_head_box_ = head_box_;
    ++factorizations_;
  }
  const Eigen::VectorXd h = solver_->solve(rhs);
  for (std::size_t i = 0; i < n; ++i)
    if (kind[i] == Kind::fluid) head_[i] = h[unknown[i]];
}

void TransportModule::flow_fluxes(ParticleSet& ps) {
  const std::size_t n = ps.n_active();
  const std::int32_t* kind = ps.kind();
  const FlowFields f(ps, flow_law());
  const FlowLaw& law = f.law;
  double* qf = ps.data(Field::darcy_flux);
  double* head_field = ps.data(Field::head);
  auto kr = [&](std::size_t i) { return kr_.empty() ? 1.0 : kr_[i]; };
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) continue;
    head_field[i] = head_[i];
    const double zi = f.z(i), ri = law.rho_r(f.c[i]), ki = law.kappa(f.c[i]), kri = kr(i);
    double gx = 0, gy = 0;
    for (std::uint32_t e = first_[i]; e < first_[i + 1]; ++e) {
      const std::uint32_t j = other_[e];
      const double zj = f.z(j);
      double hj, Q;
      if (kind[j] == Kind::fluid) {
        const double kj = law.kappa(f.c[j]);
        hj = head_[j];
        Q = conduct_[e] * 2 * ki * kj / (ki + kj) * 0.5 * (kri + kr(j)) *
            (head_[i] - hj + 0.5 * (ri + law.rho_r(f.c[j])) * (zi - zj));
      } else {
        double himg = 0;
        for (std::uint32_t k = image_first_[j]; k < image_first_[j + 1]; ++k)
          himg += image_weight_[k] * head_[image_other_[k]];
        const int hb = head_box_[j];
        if (hb >= 0 && head_boxes_[hb].word != "inflow") {
          const double zs = f.surface_z(j), Hs = law.surface_head(head_boxes_[hb], zs);
          const double krs = kr_.empty() ? 1.0 : retention_.relative_conductivity(Hs - zs);
          const double kj = law.kappa(wall_c_[j]);
          hj = 2 * Hs - himg;
          Q = conduct_[e] * 2 * ki * kj / (ki + kj) * 0.5 * (kri + krs) *
              (head_[i] - hj + 0.5 * (ri + law.rho_r(wall_c_[j])) * (zi - zj));
        } else {
          const double zimg = f.image_z(j), rbar = 0.5 * (ri + law.rho_r(image_c_[j]));
          hj = himg + rbar * (zimg - zj);
          const double kj = law.kappa(image_c_[j]);
          Q = conduct_[e] * 2 * ki * kj / (ki + kj) * 0.5 * (kri + kr(j)) *
              (head_[i] - himg + rbar * (zi - zimg));
        }
      }
      advect_[e] = Q;
      gx += (hj - head_[i]) * grad_[2 * e];
      gy += (hj - head_[i]) * grad_[2 * e + 1];
    }
    const double* L = &inverse_moment_[3 * i];
    const double hx = L[0] * gx + L[2] * gy, hy = L[2] * gx + L[1] * gy;
    qf[2 * i] = -ki * kri * (hx + ri * law.up[0]);
    qf[2 * i + 1] = -ki * kri * (hy + ri * law.up[1]);
  }
}

void TransportModule::solve_flow(ParticleSet& ps, double dt) {
  const std::size_t n = ps.n_active();
  const double* hf = ps.data(Field::head);
  // The heads the step starts from: those of the last solve (sorted with the particles).
  if (flow_started_)
    head_.assign(hf, hf + n);
  else
    head_.assign(n, 0.0);
  if (unsaturated_) {
    if (dt > 0 && flow_started_)
      unsaturated_step(ps, dt);
    else
      steady_unsaturated(ps);
  } else {
    // The boundary values of the step: at its end for the implicit transient head, at its
    // start for a steady one (with the concentration the step starts from).
    const bool transient = dt > 0 && Ss_ > 0 && flow_started_;
    flow_walls(ps, transient ? time_ + dt : time_);
    store_diag_.assign(n, 0.0);
    store_rhs_.assign(n, 0.0);
    if (transient)
      for (std::size_t i = 0; i < n; ++i) {
        store_diag_[i] = Ss_ * volume_[i] / dt;
        store_rhs_[i] = store_diag_[i] * head_[i];
      }
    solve_heads(ps, true);
    flow_fluxes(ps);
  }
  flow_started_ = true;
  ++flow_solves_;
}

}  // namespace geohazard::sph

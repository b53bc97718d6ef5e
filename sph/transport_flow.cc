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
//   Q = C_ij kappa_i [(h_i - h_j') + rho_r,ij' (z_i - z_j')] (the wall lends the head of the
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
#include "sph/transport.h"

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
}

void TransportModule::solve_flow(ParticleSet& ps, double dt) {
  const std::size_t n = ps.n_active();
  const std::int32_t* kind = ps.kind();
  const double* x = ps.data(Field::position);
  const double* image = ps.data(Field::wall_image);
  const double* c = ps.data(Field::concentration);
  double* qf = ps.data(Field::darcy_flux);
  const double g = std::hypot(env_.gravity[0], env_.gravity[1]);
  // The upward unit vector: z = x . up.
  const double up[2] = {g > 0 ? -env_.gravity[0] / g : 0.0, g > 0 ? -env_.gravity[1] / g : 1.0};
  // The boundary values of the step: at its end for the implicit transient head, at its start
  // for a steady one (with the concentration the step starts from).
  const bool transient = dt > 0 && Ss_ > 0 && !head_.empty();
  for (auto& b : head_boxes_) b.set_time(transient ? time_ + dt : time_);
  const double beta = rho_s_ / rho_f_ - 1;
  auto rho_r = [&](double conc) { return beta * conc; };
  auto kappa = [&](double conc) { return K0_ * mu0_ / (mu0_ + (mu_s_ - mu0_) * conc); };
  auto z_of = [&](const double* p) { return p[0] * up[0] + p[1] * up[1]; };
  // The head on the wall surface of wall particle j in a head or sea box hb.
  auto surface_head = [&](std::uint32_t j, int hb) {
    double b[2];
    for (int d = 0; d < 2; ++d) b[d] = 0.5 * (x[2 * j + d] + image[2 * j + d]);
    const double zs = z_of(b);
    return head_boxes_[hb].word == "head" ? head_boxes_[hb].value
                                          : zs + (rho_s_ / rho_f_) * (head_boxes_[hb].value - zs);
  };
  // The pair's conductance with the harmonic mean of the two particles' kappa.
  auto conductance = [&](std::uint32_t e, double ki, double kj) {
    return conduct_[e] * 2 * ki * kj / (ki + kj);
  };

  // The unknowns: the heads of the medium's particles.
  std::vector<int> unknown(n, -1);
  int N = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (kind[i] == Kind::fluid) unknown[i] = N++;
  // Each wall's box among the heads, its concentration and its image's c.
  head_box_.assign(n, -1);
  std::vector<double> wall_c(n, 0.0), image_c(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::wall) continue;
    double ci = 0;
    for (std::uint32_t k = image_first_[i]; k < image_first_[i + 1]; ++k)
      ci += image_weight_[k] * c[image_other_[k]];
    image_c[i] = ci;
    const int tb = wall_box_[i];
    wall_c[i] = tb >= 0 ? boxes_[tb].c : ci;
    double b[2];
    for (int d = 0; d < 2; ++d) b[d] = 0.5 * (x[2 * i + d] + image[2 * i + d]);
    for (std::size_t k = 0; k < head_boxes_.size(); ++k)
      if (head_boxes_[k].holds(b, 2)) {
        const bool dry = head_boxes_[k].word == "sea" && z_of(b) >= head_boxes_[k].value;
        if (!dry) head_box_[i] = static_cast<int>(k);
        break;
      }
  }
  // The length of the box's part of the wall surface a first-layer wall particle stands for:
  // the stretch of dp along the surface about its surface point, clipped to the box (so that
  // the box's inflow is Q times its own length, not a whole number of spacings).
  auto surface_in_box = [&](std::size_t i, const WallBox& box) {
    const double nx = x[2 * i] - image[2 * i], ny = x[2 * i + 1] - image[2 * i + 1];
    const double norm = std::hypot(nx, ny);
    const double t[2] = {-ny / norm, nx / norm};
    const double b[2] = {0.5 * (x[2 * i] + image[2 * i]), 0.5 * (x[2 * i + 1] + image[2 * i + 1])};
    double lo = -0.5 * env_.dp, hi = 0.5 * env_.dp;  // along t from b
    for (int d = 0; d < 2; ++d) {
      if (std::abs(t[d]) < 1e-12) continue;  // the box holds b in this direction already
      double a = (box.lo[d] - b[d]) / t[d], c = (box.hi[d] - b[d]) / t[d];
      if (a > c) std::swap(a, c);
      lo = std::max(lo, a);
      hi = std::min(hi, c);
    }
    return std::max(0.0, hi - lo);
  };
  // The inflow boxes' water, shared by the weights with their walls.
  std::vector<double> share(n, 0.0), box_weight(head_boxes_.size(), 0.0),
      box_length(head_boxes_.size(), 0.0), box_c(head_boxes_.size(), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const int k = kind[i] == Kind::wall ? head_box_[i] : -1;
    if (k < 0 || head_boxes_[k].word != "inflow") continue;
    const double gap = std::hypot(x[2 * i] - image[2 * i], x[2 * i + 1] - image[2 * i + 1]);
    if (gap < 1.2 * env_.dp) box_length[k] += surface_in_box(i, head_boxes_[k]);
    box_c[k] = wall_box_[i] >= 0 ? boxes_[wall_box_[i]].c : 0.0;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) continue;
    for (std::uint32_t e = first_[i]; e < first_[i + 1]; ++e) {
      const std::uint32_t j = other_[e];
      if (kind[j] != Kind::wall || head_box_[j] < 0 || head_boxes_[head_box_[j]].word != "inflow")
        continue;
      box_weight[head_box_[j]] += conduct_[e];
    }
  }
  source_.assign(n, 0.0);
  source_c_.assign(n, 0.0);

  // The equations: sum_j Q_ij + S_s V_i (h_i - h_i^old) / dt = source_i. The matrix follows c
  // only through the viscosity (and the storage through dt): with mu_s = mu_0 and the same dt
  // its factors are kept, and a step assembles and solves with new buoyancy only.
  // A sea level that moves changes which walls are wet, and with them the matrix.
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(N);
  const bool same = solver_ && factored_n_ == N && mu_s_ == mu0_ &&
                    factored_dt_ == (transient ? dt : 0) && factored_head_box_ == head_box_;
  auto add = [&](int r, int col, double v) {
    if (!same) triplets.emplace_back(r, col, v);
  };
  if (head_.size() != n) head_.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) continue;
    const int row = unknown[i];
    const double zi = z_of(&x[2 * i]), ri = rho_r(c[i]), ki = kappa(c[i]);
    double diagonal = 0;
    for (std::uint32_t e = first_[i]; e < first_[i + 1]; ++e) {
      const std::uint32_t j = other_[e];
      const double zj = z_of(&x[2 * j]);
      if (kind[j] == Kind::fluid) {
        const double w = conductance(e, ki, kappa(c[j]));
        diagonal += w;
        add(row, unknown[j], -w);
        rhs[row] -= w * 0.5 * (ri + rho_r(c[j])) * (zi - zj);
        continue;
      }
      const int hb = head_box_[j];
      if (hb >= 0 && head_boxes_[hb].word != "inflow") {
        // At a head: h_j = 2 H_s - h_image, with H_s the head on the wall surface.
        const double Hs = surface_head(j, hb);
        const double w = conductance(e, ki, kappa(wall_c[j]));
        diagonal += w;
        for (std::uint32_t k = image_first_[j]; k < image_first_[j + 1]; ++k)
          add(row, unknown[image_other_[k]], w * image_weight_[k]);
        rhs[row] += w * 2 * Hs - w * 0.5 * (ri + rho_r(wall_c[j])) * (zi - zj);
      } else {
        // Impermeable (or an inflow box): the pair of i with the image j'.
        const double w = conduct_[e] * ki;
        diagonal += w;
        for (std::uint32_t k = image_first_[j]; k < image_first_[j + 1]; ++k)
          add(row, unknown[image_other_[k]], -w * image_weight_[k]);
        rhs[row] -= w * 0.5 * (ri + rho_r(image_c[j])) * (zi - z_of(&image[2 * j]));
        if (hb >= 0 && box_weight[hb] > 0) {
          const double inflow =
              head_boxes_[hb].value * box_length[hb] * conduct_[e] / box_weight[hb];
          source_[i] += inflow;
          source_c_[i] += inflow * box_c[hb];
        }
      }
    }
    if (transient) {
      const double s = Ss_ * volume_[i] / dt;
      diagonal += s;
      rhs[row] += s * head_[i];
    }
    rhs[row] += source_[i];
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
    factored_dt_ = transient ? dt : 0;
    factored_head_box_ = head_box_;
    ++factorizations_;
  }
  const Eigen::VectorXd h = solver_->solve(rhs);
  double* head_field = ps.data(Field::head);
  for (std::size_t i = 0; i < n; ++i)
    if (kind[i] == Kind::fluid) head_field[i] = head_[i] = h[unknown[i]];

  // The pair fluxes and the particles' Darcy flux.
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) continue;
    const double zi = z_of(&x[2 * i]), ri = rho_r(c[i]), ki = kappa(c[i]);
    double gx = 0, gy = 0;
    for (std::uint32_t e = first_[i]; e < first_[i + 1]; ++e) {
      const std::uint32_t j = other_[e];
      const double zj = z_of(&x[2 * j]);
      double hj, Q;
      if (kind[j] == Kind::fluid) {
        hj = head_[j];
        Q = conductance(e, ki, kappa(c[j])) *
            (head_[i] - hj + 0.5 * (ri + rho_r(c[j])) * (zi - zj));
      } else {
        double himg = 0;
        for (std::uint32_t k = image_first_[j]; k < image_first_[j + 1]; ++k)
          himg += image_weight_[k] * head_[image_other_[k]];
        const int hb = head_box_[j];
        if (hb >= 0 && head_boxes_[hb].word != "inflow") {
          hj = 2 * surface_head(j, hb) - himg;
          Q = conductance(e, ki, kappa(wall_c[j])) *
              (head_[i] - hj + 0.5 * (ri + rho_r(wall_c[j])) * (zi - zj));
        } else {
          const double zimg = z_of(&image[2 * j]), rbar = 0.5 * (ri + rho_r(image_c[j]));
          hj = himg + rbar * (zimg - zj);
          Q = conduct_[e] * ki * (head_[i] - himg + rbar * (zi - zimg));
        }
      }
      advect_[e] = Q;
      gx += (hj - head_[i]) * grad_[2 * e];
      gy += (hj - head_[i]) * grad_[2 * e + 1];
    }
    const double* L = &inverse_moment_[3 * i];
    const double hx = L[0] * gx + L[2] * gy, hy = L[2] * gx + L[1] * gy;
    qf[2 * i] = -ki * (hx + ri * up[0]);
    qf[2 * i + 1] = -ki * (hy + ri * up[1]);
  }
  ++flow_solves_;
  flow_varies_ = rho_s_ != rho_f_ || mu_s_ != mu0_ || heads_vary_;
}

}  // namespace geohazard::sph

// Solute transport through a fixed porous medium (sph/transport.h; docs/design.md, "Solute
// transport").
#include "sph/transport.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "core/hdf5_file.h"
#include "core/parameters.h"
#include "sph/retention_keys.h"
#include "sph/wall_image.h"

namespace geohazard::sph {

namespace {
constexpr const char* section = "sph.transport";
/// A sub-step keeps dt s_i at most this (s_i: the particle's sum of its pair coefficients):
/// an Euler stage with the limited upwind value, which lies between the two particles' values
/// and weighs the difference by at most 2, is then a mean with positive weights.
constexpr double substep_share = 0.5;
/// crosses_: a wall water crosses (a head or sea box), and one that feeds its water to the
/// particles near it (an inflow box); 0: water runs along it.
constexpr unsigned char crossing_wall = 1, feeding_wall = 2;
/// van Leer's mean of the two slope estimates a and b (0 at an extremum).
inline double van_leer(double a, double b) { return a * b > 0 ? a * b / (a + b) : 0.0; }
}  // namespace

void TransportModule::declare_parameters(core::ParameterSchema& s) {
  s.add_real(section, "porosity", 0.35, 1e-6, 1, "-", "porosity n of the fixed porous medium");
  s.add_real(section, "fluid_density", 1000, 1, 1e5, "kg/m3",
             "density rho_f0 of the solute-free pore water (the particles' reference density)");
  s.add_real(section, "longitudinal_dispersivity", 0, 0, 1e6, "m",
             "longitudinal dispersivity alpha_L: D_L = alpha_L |v| + D*, v = q / n");
  s.add_real(section, "transverse_dispersivity", 0, 0, 1e6, "m",
             "transverse dispersivity alpha_T: D_T = alpha_T |v| + D*");
  s.add_real(section, "molecular_diffusion", 1e-9, 0, 1, "m2/s",
             "effective molecular diffusion D* of the solute in the pore water");
  s.add_real(section, "bulk_density", 1600, 0, 1e5, "kg/m3",
             "dry bulk density rho_b of the medium (linear sorption)");
  s.add_real(section, "distribution_coefficient", 0, 0, 1e6, "m3/kg",
             "linear sorption K_d: the retardation R_d = 1 + rho_b K_d / n");
  s.add_real(section, "decay_rate", 0, 0, 1e6, "1/s",
             "first-order decay lambda of the dissolved and the sorbed solute");
  s.add_real(section, "initial_concentration", 0, 0, 1e12, "-",
             "concentration c / c_0 of the medium at t = 0; the particles of "
             "geometry.particle_file take its dataset 'concentration' when it has one (within "
             "[0, 1] when the density or viscosity follows c)");
  s.add_real(section, "plume_concentration", 0.5, 1e-12, 1e12, "-",
             "C_p of summary.csv's plume columns: the area of the medium where c >= C_p and "
             "the bounds in x and y of its particles (the toe of a saltwater wedge is its "
             "least x with C_p = 0.5 and the sea to the right)");
  s.add_selection(section, "flow", "uniform", "uniform|darcy",
                  "the pore water's flow: uniform (the Darcy flux darcy_flux everywhere), or "
                  "darcy (the freshwater head h of S_s dh/dt + div q = 0, q = -K_0 (mu_0 / "
                  "mu(c)) (grad h + (rho(c) - rho_0) / rho_0 e_z), between the walls of heads; "
                  "steady at each step when specific_storage is 0)");
  s.add_tuples(section, "darcy_flux", "0, 0", 2, "m/s", "Darcy flux q of flow = uniform (2D)");
  s.add_real(section, "hydraulic_conductivity", 1e-4, 1e-15, 1, "m/s",
             "hydraulic conductivity K_0 of the medium for the solute-free water (flow = darcy)");
  s.add_real(
      section, "specific_storage", 0, 0, 1, "1/m",
      "specific storage S_s of the medium (flow = darcy); 0: the flow is steady at each step");
  s.add_real(section, "solute_density", 0, 0, 1e5, "kg/m3",
             "density rho_s of the water at c = c_0 (rho linear in c); 0 takes fluid_density");
  s.add_real(section, "fluid_viscosity", 1e-3, 1e-9, 1e3, "Pa s",
             "dynamic viscosity mu_0 of the solute-free water");
  s.add_real(section, "solute_viscosity", 0, 0, 1e3, "Pa s",
             "dynamic viscosity mu_s of the water at c = c_0 (mu linear in c); 0 takes "
             "fluid_viscosity");
  s.add_tuples(section, "sources", "", 3, "-",
               "point sources of solute: ';'-separated x, y, M with the position [m] and the mass "
               "rate M per metre of thickness, in units of c_0 m3/s per m (e.g. kg/s per m for "
               "c_0 = 1 kg/m3), each given to the particle of the medium nearest its point");
  s.add_text(section, "heads", "",
             "flow = darcy: ';'-separated boxes of wall particles, 'x0, y0, x1, y1: head H' "
             "(freshwater head H [m] on the wall surface), 'x0, y0, x1, y1: sea Z' (sea water of "
             "c = c_0 standing to the level Z [m]: hydrostatic below it) or 'x0, y0, x1, y1: "
             "inflow Q' (Q [m/s] into the medium across the wall surface, with the concentration "
             "of the boundaries box its walls lie in, 0 in none); other walls are impermeable. "
             "H, Z or Q may be a time series 'H0 @ t0, H1 @ t1, ...' [s], linear between its "
             "points (two at one time make a step): a tide, a lowered inland head");
  s.add_text(section, "boundaries", "",
             "';'-separated boxes of wall particles at a concentration, 'x0, y0, x1, y1: fixed C' "
             "(c = C on the wall surface, inflow brings C) or 'x0, y0, x1, y1: open C' (inflow "
             "brings C, outflow leaves with the resident c, no dispersion across); walls in no "
             "box are impermeable. C may be a time series 'C0 @ t0, C1 @ t1, ...' [s], linear "
             "between its points (two at one time make a step)");
  declare_retention(
      s, section,
      "the medium's unsaturated pore water (flow = darcy): none (saturated everywhere); "
      "van_genuchten or gardner (materials/retention.h, the FEM stage's laws): the saturation "
      "S(psi) and relative conductivity k_rel(psi) at the pressure head psi = h - z, the flow "
      "advancing the water content theta = n S(psi) (n + S_s psi where saturated) by Richards' "
      "equation in the mixed form, implicit with Picard iterations, and the solute stored in "
      "V (theta + rho_b K_d) with v = q / theta; the flow starts from its steady state for the "
      "boxes at t = 0");
  s.add_real(section, "head_tolerance", 1e-6, 1e-12, 1, "m",
             "unsaturated flow: the Picard iterations end when no head changes by more");
  s.add_integer(section, "picard_iterations", 50, 1, 100000,
                "unsaturated flow: Picard iterations of a hydraulic sub-step (not converged: the "
                "sub-step is halved) and of the steady state at t = 0 (not converged: an error)");
  s.add_real(section, "water_content_step", 0.002, 1e-6, 1, "-",
             "unsaturated flow: the most a hydraulic sub-step may change the water content "
             "theta of a particle (a longer one is halved): the time resolution of a wetting "
             "front");
}

TransportModule::TransportModule(const core::Parameters& prm, const Environment& env)
    : env_(env),
      n_(prm.real("sph.transport.porosity")),
      alpha_L_(prm.real("sph.transport.longitudinal_dispersivity")),
      alpha_T_(prm.real("sph.transport.transverse_dispersivity")),
      D_star_(prm.real("sph.transport.molecular_diffusion")),
      rho_b_(prm.real("sph.transport.bulk_density")),
      K_d_(prm.real("sph.transport.distribution_coefficient")),
      lambda_(prm.real("sph.transport.decay_rate")),
      rho_f_(prm.real("sph.transport.fluid_density")),
      c_initial_(prm.real("sph.transport.initial_concentration")),
      plume_c_(prm.real("sph.transport.plume_concentration")) {
  const std::string& file = prm.source_file();
  if (env.dim != 2)
    throw core::InputError(file, "sph.dimension",
                           "the transport module is two-dimensional (its dispersion weight is "
                           "calibrated on the 2D lattice)");
  if (alpha_T_ > alpha_L_)
    throw core::InputError(file, "sph.transport.transverse_dispersivity",
                           "alpha_T exceeds alpha_L: dispersion is largest along the flow");
  if (alpha_L_ > 0 && alpha_T_ == 0 && D_star_ == 0)
    throw core::InputError(file, "sph.transport.transverse_dispersivity",
                           "alpha_L > 0 with alpha_T = 0 and D* = 0 leaves no transverse "
                           "dispersion (the weight covers D_L / D_T up to 100)");
  if (alpha_T_ > 0 && alpha_L_ > DispersionWeight::largest_ratio * alpha_T_)
    throw core::InputError(file, "sph.transport.longitudinal_dispersivity",
                           "alpha_L / alpha_T above 100, more than the dispersion weight covers");
  retardation_ = 1 + rho_b_ * K_d_ / n_;
  const auto q = prm.tuples("sph.transport.darcy_flux");
  if (q.size() != 1)
    throw core::InputError(file, "sph.transport.darcy_flux", "expected one flux qx, qy");
  q_uniform_ = {q[0][0], q[0][1]};
  read_boxes(prm);
  read_flow(prm);
  if (c_initial_ > c_max())
    throw core::InputError(file, "sph.transport.initial_concentration",
                           "above 1 (c_0), where the density and viscosity laws end (they are "
                           "linear between c = 0 and c = c_0)");
  const double eta2 = 0.01 * env_.h * env_.h;
  with_kernel(env_, [&](const auto& kernel) {
    if constexpr (std::decay_t<decltype(kernel)>::dimension == 2) {
      weight_.calibrate(kernel, env_.dp, eta2);
      // The lattice's second moments of the Laplacian's and the gradient's weights.
      const double dp = env_.dp;
      const int reach = static_cast<int>(std::ceil(kernel.support() / dp)) + 1;
      double lap = 0, grad = 0;
      for (int i = -reach; i <= reach; ++i)
        for (int j = -reach; j <= reach; ++j) {
          if (i == 0 && j == 0) continue;
          const double r2 = (i * i + j * j) * dp * dp;
          const double f = -dp * dp * kernel.gradient_factor(std::sqrt(r2)) * i * i * dp * dp;
          lap += f * r2 / (r2 + eta2);
          grad += f;
        }
      laplacian_norm_ = lap;
      gradient_norm_ = grad;
    }
  });
}

void TransportModule::read_boxes(const core::Parameters& prm) {
  for (const auto& w : read_wall_boxes(prm, "sph.transport.boundaries", env_.dim, {"fixed", "open"},
                                       "C", "the concentration c / c_0")) {
    bool negative = w.value < 0;
    for (const auto& p : w.series) negative = negative || p[1] < 0;
    if (negative)
      throw core::InputError(
          prm.source_file(), "sph.transport.boundaries",
          "a concentration below 0 in box " + std::to_string(wall_boxes_.size() + 1));
    box_fixed_.push_back(w.word == "fixed");
    wall_boxes_.push_back(w);
  }
  source_file_ = prm.source_file();
  for (const auto& t : prm.tuples("sph.transport.sources")) {
    if (!(t[2] >= 0) || !std::isfinite(t[2]))
      throw core::InputError(prm.source_file(), "sph.transport.sources",
                             "a mass rate below 0 or not finite in source " +
                                 std::to_string(point_sources_.size() + 1));
    point_sources_.push_back({t[0], t[1], t[2], -1});
  }
}

std::vector<Field> TransportModule::fields() const {
  std::vector<Field> f = {Field::concentration, Field::darcy_flux, Field::wall_image,
                          Field::wall_mirror, Field::acceleration};
  if (flow_ == Flow::darcy) f.push_back(Field::head);
  if (unsaturated_) f.insert(f.end(), {Field::water_content, Field::saturation});
  return f;
}

std::vector<double> TransportModule::file_concentration(const ParticleSet& ps) const {
  const std::string& path = env_.particle_file;
  if (path.empty()) return {};
  // The dataset is read once (check_particles reads it before the run, initialize after).
  if (!file_read_) {
    const core::Hdf5Reader in(path);
    file_read_ = true;
    if (!in.has("concentration")) return {};
    file_c_ = in.read_real("concentration");
    file_particles_ = in.read_real("position").size() / 2;
  }
  if (file_c_.empty() && file_particles_ == 0) return {};
  const std::vector<double>& c = file_c_;
  // The file's particles are the first of the fill, in file order: ids 0 to n - 1.
  const std::size_t n = file_particles_;
  if (c.size() != n) {
    std::ostringstream m;
    m << "holds " << c.size() << " values for the file's " << n << " particles";
    throw core::InputError(path, "concentration", m.str());
  }
  const double largest = c_max();
  for (std::size_t k = 0; k < n; ++k)
    if (!(c[k] >= 0 && c[k] <= largest)) {
      std::ostringstream m;
      m << "particle " << k << " has c = " << c[k] << ", outside the scene's range [0, " << largest
        << "]"
        << (largest == 1 ? " (the density and viscosity laws of sph.transport are linear "
                           "between c = 0 and c = c_0)"
                         : "");
      throw core::InputError(path, "concentration", m.str());
    }
  std::vector<double> out(ps.size(), std::numeric_limits<double>::quiet_NaN());
  std::size_t found = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const auto id = static_cast<std::size_t>(ps.id()[i]);
    if (ps.kind()[i] != Kind::fluid || id >= n) continue;
    out[i] = c[id];
    ++found;
  }
  if (found != n)
    throw core::InputError(path, "concentration",
                           "the file's particles belong to another body than the transport's "
                           "(the file fills the first module of sph.modules)");
  return out;
}

double TransportModule::c_max() const {
  return rho_s_ != rho_f_ || mu_s_ != mu0_ ? 1.0 : std::numeric_limits<double>::infinity();
}

void TransportModule::initialize(ParticleSet& ps) {
  double* c = ps.data(Field::concentration);
  double* q = ps.data(Field::darcy_flux);
  const std::vector<double> from_file = file_concentration(ps);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    c[i] = ps.kind()[i] != Kind::fluid                       ? 0.0
           : !from_file.empty() && !std::isnan(from_file[i]) ? from_file[i]
                                                             : c_initial_;
    for (int d = 0; d < 2; ++d) q[2 * i + d] = q_uniform_[d];
  }
  if (unsaturated_) {  // saturated until the flow's first solve
    double* theta = ps.data(Field::water_content);
    std::fill(theta, theta + ps.size(), n_);
  }
  initial_solute_ = solute(ps);
  initialized_ = true;
}

void TransportModule::check_particles(const ParticleSet& ps) const {
  check_wall_boxes_hold_walls(wall_boxes_, ps, source_file_, "sph.transport.boundaries",
                              "would hold no concentration");
  check_wall_boxes_hold_walls(head_boxes_, ps, source_file_, "sph.transport.heads",
                              "would hold no head");
  source_particles(ps);  // each source near the medium
  file_concentration(ps);  // the particle file's c within the scene's range
  if (flow_ == Flow::darcy) return;
  // A uniform flow must run along every impermeable wall: its mirror keeps q.
  const double qn = std::hypot(q_uniform_[0], q_uniform_[1]);
  if (qn == 0) return;
  const double* M = ps.data(Field::wall_mirror);
  const double* x = ps.data(Field::position);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.kind()[i] != Kind::wall || wall_box_of(wall_boxes_, ps, i) >= 0) continue;
    const double mx = M[6 * i + 0] * q_uniform_[0] + M[6 * i + 3] * q_uniform_[1];
    const double my = M[6 * i + 3] * q_uniform_[0] + M[6 * i + 1] * q_uniform_[1];
    if (std::hypot(mx - q_uniform_[0], my - q_uniform_[1]) > 1e-9 * qn) {
      std::ostringstream m;
      m << "the uniform Darcy flux (" << q_uniform_[0] << ", " << q_uniform_[1]
        << ") m/s crosses the impermeable wall at (" << x[2 * i] << ", " << x[2 * i + 1]
        << "): put the faces it enters and leaves by in sph.transport.boundaries";
      throw core::InputError(source_file_, "sph.transport.darcy_flux", m.str());
    }
  }
}

int TransportModule::crossing_box(const double* x, const double* image, std::size_t i,
                                  std::uint32_t j) const {
  // A corner's wall particle mirrors through the corner point (its mirror has determinant +1,
  // a plane's -1): its own surface point, the corner, is where its pairs meet the walls.
  const double* R = &mirror_[3 * j];
  if (R[0] * R[1] - R[2] * R[2] > 0) return wall_box_[j];
  // The wall surface of j is the plane midway between j and its image, normal to j - image.
  double n[2], mid[2];
  for (int d = 0; d < 2; ++d) {
    n[d] = x[2 * j + d] - image[2 * j + d];
    mid[d] = 0.5 * (x[2 * j + d] + image[2 * j + d]);
  }
  const double along = (x[2 * j] - x[2 * i]) * n[0] + (x[2 * j + 1] - x[2 * i + 1]) * n[1];
  const double to_plane = (mid[0] - x[2 * i]) * n[0] + (mid[1] - x[2 * i + 1]) * n[1];
  const double s = along != 0 ? std::clamp(to_plane / along, 0.0, 1.0) : 1.0;
  const double p[2] = {x[2 * i] + s * (x[2 * j] - x[2 * i]),
                       x[2 * i + 1] + s * (x[2 * j + 1] - x[2 * i + 1])};
  for (std::size_t k = 0; k < wall_boxes_.size(); ++k)
    if (wall_boxes_[k].holds(p, 2)) return static_cast<int>(k);
  return -1;
}

template <class K>
void TransportModule::coefficients(const ParticleSet& ps, const NeighbourList& nl,
                                   const K& kernel) {
  const std::size_t n = ps.n_active();
  const double* x = ps.data(Field::position);
  const double* m = ps.data(Field::mass);
  const double* rho = ps.data(Field::density);
  const double* image = ps.data(Field::wall_image);
  const double* M = ps.data(Field::wall_mirror);
  const std::int32_t* kind = ps.kind();
  // The walls: their box, their image's neighbours (the narrow kernel's weights, normalised)
  // and their mirror.
  const K narrow(0.5 * env_.dp);
  wall_box_.assign(n, -1);
  mirror_.assign(3 * n, 0.0);
  image_first_.assign(n + 1, 0);
  image_other_.clear();
  image_weight_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    image_first_[i] = static_cast<std::uint32_t>(image_other_.size());
    if (kind[i] != Kind::wall) continue;
    wall_box_[i] = wall_box_of(wall_boxes_, ps, i);
    mirror_[3 * i] = M[6 * i];
    mirror_[3 * i + 1] = M[6 * i + 1];
    mirror_[3 * i + 2] = M[6 * i + 3];
    double sn = 0, sw = 0;
    const std::size_t start = image_other_.size();
    for_image_soil(nl, i, image, x, kernel, narrow, [&](std::uint32_t j, double wn, double w) {
      if (kind[j] != Kind::fluid) return;
      image_other_.push_back(j);
      image_weight_.push_back(m[j] / rho[j] * wn);
      sn += m[j] / rho[j] * wn;
      sw += m[j] / rho[j] * w;
    });
    if (sn <= 0) {  // no medium within one spacing: the full kernel
      std::size_t k = start;
      for_image_soil(nl, i, image, x, kernel, narrow, [&](std::uint32_t j, double, double w) {
        if (kind[j] == Kind::fluid) image_weight_[k++] = m[j] / rho[j] * w;
      });
      sn = sw;
    }
    for (std::size_t k = start; k < image_weight_.size(); ++k)
      image_weight_[k] = sn > 0 ? image_weight_[k] / sn : 0.0;
  }
  image_first_[n] = static_cast<std::uint32_t>(image_other_.size());

  // The entries of the moving particles: their geometry and the pair weights that do not
  // change while the particles stand still.
  first_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    first_[i + 1] =
        first_[i] + (kind[i] == Kind::fluid ? static_cast<std::uint32_t>(nl.size(i)) : 0);
  const std::size_t entries = first_[n];
  other_.resize(entries);
  conduct_.resize(entries);
  carry_.resize(entries);
  disperse_.resize(entries);
  isotropic_.assign(alpha_L_ == alpha_T_ ? entries : 0, 0.0);
  advect_.resize(entries);
  grad_.resize(2 * entries);
  rel_.resize(2 * entries);
  pair_box_.resize(entries);
  inverse_moment_.assign(3 * n, 0.0);
  storage_.assign(n, 0.0);
  volume_.assign(n, 0.0);
  const double eta2 = 0.01 * env_.h * env_.h;
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    volume_[i] = m[i] / rho[i];
    if (kind[i] != Kind::fluid) continue;
    const double Vi = m[i] / rho[i];
    storage_[i] = Vi * n_ * retardation_;
    double B[3] = {0, 0, 0};
    std::uint32_t e = first_[i];
    for (const std::uint32_t* it = nl.begin(i); it != nl.end(i); ++it, ++e) {
      const std::uint32_t j = *it;
      other_[e] = j;
      const double dx = x[2 * i] - x[2 * j], dy = x[2 * i + 1] - x[2 * j + 1];
      const double r2 = dx * dx + dy * dy;
      const double F = kernel.gradient_factor(std::sqrt(r2));
      const double Vj = m[j] / rho[j];
      grad_[2 * e] = Vj * F * dx;
      grad_[2 * e + 1] = Vj * F * dy;
      rel_[2 * e] = dx;
      rel_[2 * e + 1] = dy;
      pair_box_[e] = kind[j] == Kind::wall ? crossing_box(x, image, i, j) : -1;
      B[0] -= Vj * F * dx * dx;
      B[1] -= Vj * F * dy * dy;
      B[2] -= Vj * F * dx * dy;
      conduct_[e] = Vi * Vj * 2 * (-F) * r2 / (r2 + eta2) / laplacian_norm_;
      carry_[e] = Vi * 2 * Vj * F / gradient_norm_;
      if (!isotropic_.empty()) {
        const double r = std::sqrt(r2);
        isotropic_[e] = weight_(1.0, 1.0, 0.0, dx / r, dy / r) * conduct_[e];
      }
    }
    const double det = B[0] * B[1] - B[2] * B[2];
    if (std::abs(det) > 1e-12 * (B[0] * B[0] + B[1] * B[1])) {
      inverse_moment_[3 * i] = B[1] / det;
      inverse_moment_[3 * i + 1] = B[0] / det;
      inverse_moment_[3 * i + 2] = -B[2] / det;
    }
  }
}

std::vector<long> TransportModule::source_particles(const ParticleSet& ps) const {
  const double* x = ps.data(Field::position);
  std::vector<long> out;
  for (const auto& src : point_sources_) {
    double best = 1e300;
    long nearest = -1;
    for (std::size_t i = 0; i < ps.n_active(); ++i) {
      if (ps.kind()[i] != Kind::fluid) continue;
      const double d2 =
          (x[2 * i] - src.x) * (x[2 * i] - src.x) + (x[2 * i + 1] - src.y) * (x[2 * i + 1] - src.y);
      if (d2 < best) {
        best = d2;
        nearest = static_cast<long>(i);
      }
    }
    if (nearest < 0 || std::sqrt(best) > env_.dp) {
      std::ostringstream m;
      m << "the source at (" << src.x << ", " << src.y
        << ") lies more than one spacing from every particle of the medium";
      throw core::InputError(source_file_, "sph.transport.sources", m.str());
    }
    out.push_back(nearest);
  }
  return out;
}

void TransportModule::weights(const ParticleSet& ps) {
  const std::size_t n = ps.n_active();
  const std::int32_t* kind = ps.kind();
  const double* q_field = ps.data(Field::darcy_flux);
  // The walls water crosses: a head or sea box of the flow, every wall of a uniform flow. A
  // box of sph.transport.boundaries acts on the advection only there (rates()). An inflow box's
  // walls feed the water they bring to the particles near them as a source.
  crosses_.assign(n, crossing_wall);
  if (flow_ == Flow::darcy)
    for (std::size_t i = 0; i < n; ++i) {
      const int hb = kind[i] == Kind::wall ? head_box_[i] : -1;
      crosses_[i] = hb < 0 ? 0 : head_boxes_[hb].word != "inflow" ? crossing_wall : feeding_wall;
    }
  // Each particle's Darcy flux: the medium's own; a wall's from its image, mirrored across a
  // wall water does not cross.
  std::vector<double> q(2 * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] == Kind::fluid) {
      q[2 * i] = q_field[2 * i];
      q[2 * i + 1] = q_field[2 * i + 1];
      continue;
    }
    if (kind[i] != Kind::wall) continue;
    double qx = 0, qy = 0;
    for (std::uint32_t k = image_first_[i]; k < image_first_[i + 1]; ++k) {
      qx += image_weight_[k] * q_field[2 * image_other_[k]];
      qy += image_weight_[k] * q_field[2 * image_other_[k] + 1];
    }
    if (wall_box_[i] < 0 || crosses_[i] != crossing_wall) {
      const double* R = &mirror_[3 * i];
      q[2 * i] = R[0] * qx + R[2] * qy;
      q[2 * i + 1] = R[2] * qx + R[1] * qy;
    } else {
      q[2 * i] = qx;
      q[2 * i + 1] = qy;
    }
  }
  // Each particle's water content (a wall's from its image), and the medium's solute storage
  // with it: V (theta + rho_b K_d), V n R_d where saturated.
  std::vector<double> theta(n, n_);
  if (unsaturated_) {
    const double* t = ps.data(Field::water_content);
    for (std::size_t i = 0; i < n; ++i) {
      if (kind[i] == Kind::fluid) {
        theta[i] = t[i];
        storage_[i] = volume_[i] * (t[i] + rho_b_ * K_d_);
      } else if (kind[i] == Kind::wall && image_first_[i + 1] > image_first_[i]) {
        double ti = 0;
        for (std::uint32_t k = image_first_[i]; k < image_first_[i + 1]; ++k)
          ti += image_weight_[k] * t[image_other_[k]];
        theta[i] = ti;
      }
    }
  }
  const bool start = storage_start_.size() == n;
  const bool darcy = flow_ == Flow::darcy;
  const bool isotropic = !isotropic_.empty(), mechanical = alpha_L_ > 0 || alpha_T_ > 0;
  long clamped = 0;
  double smax = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : clamped) reduction(max : smax)
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) continue;
    double s = 0;
    for (std::uint32_t e = first_[i]; e < first_[i + 1]; ++e) {
      const std::uint32_t j = other_[e];
      const double dx = rel_[2 * e], dy = rel_[2 * e + 1];
      const double qx = 0.5 * (q[2 * i] + q[2 * j]), qy = 0.5 * (q[2 * i + 1] + q[2 * j + 1]);
      // The volume of water that leaves i for j per second: the flow's own pair flux, or the
      // uniform flux through the pair.
      if (!darcy) advect_[e] = carry_[e] * (qx * dx + qy * dy);
      // Dispersion at the pair's mean pore velocity (which only a dispersivity needs).
      const double porosity = 0.5 * (theta[i] + theta[j]);
      const double v = mechanical ? std::hypot(qx, qy) / porosity : 0.0;
      const double DL = alpha_L_ * v + D_star_, DT = alpha_T_ * v + D_star_;
      double d = 0;
      if (isotropic) {
        d = porosity * DT * isotropic_[e];
      } else if (DL > 0) {
        const double a = DL / DT, r = std::hypot(dx, dy);
        if (a > DispersionWeight::largest_ratio) ++clamped;
        const double vx = v > 0 ? qx / (porosity * v) : 1.0, vy = v > 0 ? qy / (porosity * v) : 0.0;
        d = porosity * DT * weight_(a, vx, vy, dx / r, dy / r) * conduct_[e];
      }
      disperse_[e] = d;
      s += std::abs(d) + std::abs(advect_[e]);
    }
    const double store = start ? std::min(storage_[i], storage_start_[i]) : storage_[i];
    smax = std::max(smax, s / store + lambda_);
  }
  clamped_pairs_ = clamped;
  limit_ = smax > 0 ? 1.0 / smax : 1e300;
}

void TransportModule::rates(const ParticleSet& ps, const std::vector<double>& c,
                            const std::vector<double>& store, std::vector<double>& rate,
                            Balance* flux) {
  const std::size_t n = ps.n_active();
  const std::int32_t* kind = ps.kind();
  // The values each particle lends its pairs: c_D to the dispersion and the gradient, c_A to
  // the advection (a box's wall brings its C).
  cD_.assign(n, 0.0);
  cA_.assign(n, 0.0);
  gradient_.assign(2 * n, 0.0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] == Kind::fluid) {
      cD_[i] = cA_[i] = c[i];
    } else if (kind[i] == Kind::wall) {
      double ci = 0;
      for (std::uint32_t k = image_first_[i]; k < image_first_[i + 1]; ++k)
        ci += image_weight_[k] * c[image_other_[k]];
      cD_[i] = cA_[i] = ci;  // the image's c: what a pair through an impermeable part lends
    }
  }
  // The values wall j lends the pair e: those of the box its crossing point lies in (the pair
  // and its mirror twin cross the wall surface at the same point, so both take the same kind
  // of wall, also at a box's ends).
  auto lent_dispersion = [&](std::uint32_t e, std::uint32_t j) {
    const int b = pair_box_[e];
    return b >= 0 && box_fixed_[b] ? 2 * wall_boxes_[b].value - cD_[j] : cD_[j];
  };
  // Through a box that water crosses, the inflow brings C. Along a wall water does not cross,
  // a fixed box lends the advection its ghost value 2 C - c (as to the dispersion: c = C on the
  // wall surface), an open box (no condition on c there) the image's c. An inflow box's wall
  // lends the image's c: the water of its pairs moves within the medium, where the inflow
  // feeds it (its solute comes with the source, source_c_), and cancels with the twin pairs'.
  auto lent_advection = [&](std::uint32_t e, std::uint32_t j) {
    const int b = pair_box_[e];
    if (b < 0 || crosses_[j] == feeding_wall) return cA_[j];
    if (crosses_[j] == crossing_wall) return wall_boxes_[b].value;
    return box_fixed_[b] ? 2 * wall_boxes_[b].value - cA_[j] : cA_[j];
  };
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) continue;
    double gx = 0, gy = 0;
    for (std::uint32_t e = first_[i]; e < first_[i + 1]; ++e) {
      const double dc = lent_dispersion(e, other_[e]) - c[i];
      gx += dc * grad_[2 * e];
      gy += dc * grad_[2 * e + 1];
    }
    const double* L = &inverse_moment_[3 * i];
    gradient_[2 * i] = L[0] * gx + L[2] * gy;
    gradient_[2 * i + 1] = L[2] * gx + L[1] * gy;
  }
  // An impermeable wall (and an inflow box's) lends the mirrored gradient at its image, a fixed
  // box's wall that water does not cross the gradient of its ghost 2 C - c (the mirrored one,
  // reversed); a box's wall that water crosses none (its C comes in unreconstructed).
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::wall || (wall_box_[i] >= 0 && crosses_[i] == crossing_wall)) continue;
    double gx = 0, gy = 0;
    for (std::uint32_t k = image_first_[i]; k < image_first_[i + 1]; ++k) {
      gx += image_weight_[k] * gradient_[2 * image_other_[k]];
      gy += image_weight_[k] * gradient_[2 * image_other_[k] + 1];
    }
    const double* R = &mirror_[3 * i];
    const double sign =
        wall_box_[i] >= 0 && box_fixed_[wall_box_[i]] && crosses_[i] != feeding_wall ? -1.0 : 1.0;
    gradient_[2 * i] = sign * (R[0] * gx + R[2] * gy);
    gradient_[2 * i + 1] = sign * (R[2] * gx + R[1] * gy);
  }
  rate.assign(n, 0.0);
  double in = 0, out = 0, decayed = 0, walls = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : in, out, decayed, walls)
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) continue;
    double sum = 0;
    for (std::uint32_t e = first_[i]; e < first_[i + 1]; ++e) {
      const std::uint32_t j = other_[e];
      const bool box_wall = kind[j] == Kind::wall && pair_box_[e] >= 0;
      // Through a box, water brings C in and leaves with the resident c only where it crosses
      // the wall (a head or sea box of the flow; any wall of a uniform flow). Where the flow's
      // wall is impermeable (an inflow box brings its water and solute as a source), the
      // water of a pair runs along the wall and cancels with its mirror twin's: it carries
      // the wall's ghost value (lent_advection) with the upwind reconstruction.
      const bool crossing = box_wall && crosses_[j] == crossing_wall;
      const double cAj = kind[j] == Kind::wall ? lent_advection(e, j) : cA_[j];
      const double cDj = kind[j] == Kind::wall ? lent_dispersion(e, j) : cD_[j];
      const double dx = rel_[2 * e], dy = rel_[2 * e + 1];
      double up;
      if (advect_[e] < 0) {
        // Water comes from j: j's value reconstructed towards i (x_ij from j to i).
        const double G = gradient_[2 * j] * dx + gradient_[2 * j + 1] * dy;
        const double delta = c[i] - cAj;
        up = cAj + van_leer(2 * G - delta, delta);
      } else if (crossing) {
        up = c[i];  // outflow through a box leaves with the resident c
      } else {
        const double G = -(gradient_[2 * i] * dx + gradient_[2 * i + 1] * dy);
        const double delta = cAj - c[i];
        up = c[i] + van_leer(2 * G - delta, delta);
      }
      const double exchange = disperse_[e] * (cDj - c[i]) - advect_[e] * up;
      sum += exchange;
      if (kind[j] == Kind::wall) {
        if (box_wall)
          (exchange > 0 ? in : out) += std::abs(exchange);
        else
          walls += exchange;
      }
    }
    if (!source_c_.empty() && source_c_[i] > 0) {
      sum += source_c_[i];
      in += source_c_[i];
    }
    const double decay = lambda_ * store[i] * c[i];
    decayed += decay;
    rate[i] = sum - decay;
  }
  for (const auto& src : point_sources_) {
    rate[src.particle] += src.rate;
    in += src.rate;
  }
  if (flux) {
    flux->in = in;
    flux->out = out;
    flux->decayed = decayed;
    flux->walls = walls;
  }
}

void TransportModule::configuration_rates(ParticleSet& ps, const NeighbourList& nl) {
  if (!initialized_) {  // a restart: the balance counts from here
    initial_solute_ = solute(ps);
    initialized_ = true;
    restarted_ = true;
  }
  if (nl.builds() != built_ || ps.n_active() != n_active_) {
    with_kernel(env_, [&](const auto& kernel) {
      if constexpr (std::decay_t<decltype(kernel)>::dimension == 2) coefficients(ps, nl, kernel);
    });
    built_ = nl.builds();
    n_active_ = ps.n_active();
    const auto nearest = source_particles(ps);
    for (std::size_t k = 0; k < nearest.size(); ++k) point_sources_[k].particle = nearest[k];
    if (flow_ == Flow::darcy) {
      if ((unsaturated_ || Ss_ > 0) && (flow_started_ || restarted_)) {
        // A transient flow goes on from its state (the heads of the checkpoint, or of before
        // another body's motion re-sorted the particles): its fluxes at those heads.
        const double* hf = ps.data(Field::head);
        head_.assign(hf, hf + ps.n_active());
        flow_walls(ps, time_);
        if (unsaturated_)
          relative_conductivities(ps, nullptr, nullptr);
        else
          kr_.clear();
        flow_fluxes(ps);
        flow_started_ = true;
      } else {
        solve_flow(ps, 0);
      }
    }
    weights(ps);
  }
}

void TransportModule::update_configuration(ParticleSet& ps, double dt) {
  const std::size_t n = ps.n_active();
  double* c = ps.data(Field::concentration);
  const std::int32_t* kind = ps.kind();
  // An unsaturated medium's water content changes over the step: the solute's storage S goes
  // linearly from its value at the start to that at the end, and the stages advance the
  // solute S c (so that a uniform c stays uniform as the water comes and goes, and a drying
  // particle keeps its solute).
  const bool wetting = flow_ == Flow::darcy && flow_varies_ && unsaturated_;
  if (wetting) storage_start_ = storage_;
  // The flow of the step's start (its density and viscosity follow c; with storage, the head
  // is implicit over the step), and with it the transport's pair weights.
  if (flow_ == Flow::darcy && flow_varies_) {
    solve_flow(ps, dt);
    weights(ps);
  }
  const int steps = std::max(1, static_cast<int>(std::ceil(dt / (substep_share * limit_) - 1e-9)));
  const double h = dt / steps;
  c0_.assign(c, c + n);
  std::vector<double>& Sa = wetting ? store_a_ : storage_;
  std::vector<double>& Sb = wetting ? store_b_ : storage_;
  for (int k = 0; k < steps; ++k) {
    if (wetting) {
      store_a_.resize(n);
      store_b_.resize(n);
      const double a = static_cast<double>(k) / steps, b = static_cast<double>(k + 1) / steps;
      for (std::size_t i = 0; i < n; ++i) {
        store_a_[i] = storage_start_[i] + a * (storage_[i] - storage_start_[i]);
        store_b_[i] = storage_start_[i] + b * (storage_[i] - storage_start_[i]);
      }
    }
    // Shu & Osher's two stages on the solute m = S c: m1 = m + h F(c); m <- (m + m1 + h F(c1))
    // / 2, with c1 = m1 / S at the stage's end.
    Balance f0, f1;
    rates(ps, c0_, Sa, rate_, &f0);
    c1_ = c0_;
    for (std::size_t i = 0; i < n; ++i)
      if (kind[i] == Kind::fluid) c1_[i] = (Sa[i] * c0_[i] + h * rate_[i]) / Sb[i];
    rates(ps, c1_, Sb, rate_, &f1);
    for (std::size_t i = 0; i < n; ++i)
      if (kind[i] == Kind::fluid)
        c0_[i] = 0.5 * (Sa[i] * c0_[i] + Sb[i] * c1_[i] + h * rate_[i]) / Sb[i];
    balance_.in += 0.5 * h * (f0.in + f1.in);
    balance_.out += 0.5 * h * (f0.out + f1.out);
    balance_.decayed += 0.5 * h * (f0.decayed + f1.decayed);
    balance_.walls += 0.5 * h * (f0.walls + f1.walls);
  }
  for (std::size_t i = 0; i < n; ++i)
    if (kind[i] == Kind::fluid) c[i] = c0_[i];
  last_substeps_ = steps;
  most_substeps_ = std::max(most_substeps_, steps);
}

void TransportModule::interact(ParticleSet& ps, const NeighbourList& nl) {
  // The medium stands still: no force, no motion. The coefficients are set here too, so that
  // the stage's first time step sees the transport's limit.
  configuration_rates(ps, nl);
  double* a = ps.data(Field::acceleration);
  std::fill(a, a + 2 * ps.n_active(), 0.0);
}

double TransportModule::stable_time_step(const ParticleSet&) const {
  if (!(unsaturated_ && flow_varies_)) return limit_;
  // A transient unsaturated flow sets the pace: a few of its hydraulic sub-steps (before its
  // first, the time the water takes to cross one spacing at K_0), so that the outputs see a
  // wetting front as it moves, not only where it ends.
  const double pace = flow_substep_ > 0 ? 4 * flow_substep_ : env_.dp * n_ / K0_;
  return std::min(limit_, pace);
}

void TransportModule::set_time(double t) {
  time_ = t;
  for (auto& b : wall_boxes_) b.set_time(t);
  // The heads: solve_flow sets them for its step (its start, or its end when transient).
}

double TransportModule::solute(const ParticleSet& ps) const {
  const double* c = ps.data(Field::concentration);
  const double* m = ps.data(Field::mass);
  const double* rho = ps.data(Field::density);
  const double* theta = unsaturated_ ? ps.data(Field::water_content) : nullptr;
  double sum = 0;
  for (std::size_t i = 0; i < ps.n_active(); ++i)
    if (ps.kind()[i] == Kind::fluid)
      sum += m[i] / rho[i] * (theta ? theta[i] + rho_b_ * K_d_ : n_ * retardation_) * c[i];
  return sum;
}

}  // namespace geohazard::sph

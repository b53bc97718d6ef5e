// The SPH soil module's pore water flow (pore_pressure = consolidating) and the load on its free
// surface (surface_pressure).
//
// Flow: Biot's mixture with incompressible grains and the pore water's storage 1 / K_f,
//   du/dt = K_f (-tr D + div(k / gamma_w grad phi)),   phi = u - rho_w g . x,
// the volume part in the stress update (as undrained), the Darcy part here, with the Laplacian
// of Brookshaw (1985) and Cleary & Monaghan (1999):
//   div(k grad phi)_i = sum_j V_j 2 k_ij (phi_i - phi_j) F_ij r^2 / (r^2 + eta^2) / lambda,
// lambda the sum's second moment on the lattice (calibrate_drained_surface),
// F_ij = (1/r) dW/dr, k_ij the harmonic mean. Walls are impermeable: a wall particle stands for
// the reflection of the soil particle nearest its mirror image (a ghost, with that particle's
// phi and k), so that the wall is a plane of symmetry of phi and the ghosts' fluxes cancel
// (leaving the walls out of the sum instead halves the curvature the sum sees next to them:
// the column then drains as one about a spacing longer). A drained free surface: the neighbours
// missing beyond it hold u continued linearly through 0 at the surface, u_j = u_i (x_ij . n + d) /
// d with n the outward normal and d the depth of particle i below the surface. Their part of the
// sum needs only the first moment of the missing support, which is minus that of the present one
// (S1 = sum_present w_ij x_ij, the full support's being 0): 2 k_i (-u_i |S1| / d + rho_w g . S1).
// It vanishes for a hydrostatic u = rho_w g d with the water table at the surface. The depth d
// comes from the particle's Shepard sum, against that of the rows of a regular lattice below a flat
// surface.
#include <algorithm>
#include <cmath>
#include <limits>

#include "sph/soil.h"
#include "sph/wall_image.h"

namespace geohazard::sph {

namespace {
constexpr int voigt[3][3] = {{0, 3, 5}, {3, 1, 4}, {5, 4, 2}};
/// No soil particle near the image of a wall particle.
constexpr std::uint32_t no_ghost = 0xffffffffu;
/// A particle whose Shepard sum is below this share of the lattice interior's lies within the
/// kernel's reach of a free surface (on the lattice: the top two rows at h = 1.5 dp).
constexpr double surface_share = 0.99;
/// The smallest depth below the surface a particle is given [dp] (a lone particle at a corner).
constexpr double smallest_depth = 0.25;
/// The explicit flow sub-step keeps dt a_ii at most this: each new u is then a weighted mean
/// of the old ones with positive weights (no overshoot), and the step is stable (the
/// operator's eigenvalues lie in [-2 a_max, 0]); below 1, so that the highest mode is damped.
constexpr double flow_courant = 0.9;
}  // namespace

void SoilModule::calibrate_drained_surface() {
  // Rows of a regular lattice below a flat surface at y = 0, particle i at depth (k + 1/2) dp.
  const int D = env_.dim;
  const double dp = env_.dp, volume = std::pow(dp, D);
  drained_shepard_.clear();
  drained_depth_.clear();
  with_kernel(env_, [&](const auto& kernel) {
    const int reach = static_cast<int>(std::ceil(kernel.support() / dp)) + 1;
    auto shepard = [&](double depth, bool full) {
      double sum = 0;
      for (int a = -reach; a <= reach; ++a)
        for (int c = (D == 3 ? -reach : 0); c <= (D == 3 ? reach : 0); ++c)
          for (int b = -reach; b <= reach; ++b) {
            const double y = b * dp;  // relative to particle i
            if (!full && y > depth) continue;  // beyond the surface
            const double r = std::sqrt(a * a * dp * dp + y * y + c * c * dp * dp);
            sum += volume * kernel.w(r);
          }
      return sum;
    };
    // The lattice's second moment of the Laplacian's weights, -sum_j V_j F_ij (r^2 / (r^2 +
    // eta^2)) x_1^2 over a full support: 1 for the exact kernel integral with eta = 0, 0.985 on
    // the lattice at h = 1.5 dp (eta^2 = 0.01 h^2 takes 1.2 % of it, the lattice sum 0.3 %).
    // The flow divides by it, so that a gradient carries its Darcy flux on the lattice; it is
    // also the sum dp sum_rows 2 |S1| of the first moments of the rows below a flat surface,
    // so the rain a surface particle takes in, 2 r (g^ . S1) / norm, sums to r there.
    const double eta2 = 0.01 * env_.h * env_.h;
    double moment = 0;
    for (int a = -reach; a <= reach; ++a)
      for (int c = (D == 3 ? -reach : 0); c <= (D == 3 ? reach : 0); ++c)
        for (int b = -reach; b <= reach; ++b) {
          if (a == 0 && b == 0 && c == 0) continue;
          const double r2 = (a * a + b * b + c * c) * dp * dp;
          moment -=
              volume * kernel.gradient_factor(std::sqrt(r2)) * r2 / (r2 + eta2) * a * a * dp * dp;
        }
    laplacian_norm_ = moment;
    if (anisotropic_) anisotropic_weight_.calibrate(kernel, dp, eta2);
    const double interior = shepard(0, true);
    for (int k = 0;; ++k) {
      const double depth = (k + 0.5) * dp;
      const double share = shepard(depth, false) / interior;
      drained_shepard_.push_back(share);
      drained_depth_.push_back(depth);
      if (share >= 1.0 - 1e-12 || depth > kernel.support()) break;
    }
    drained_interior_ = interior;
  });
}

template <class K>
void SoilModule::wall_image_phi(const ParticleSet& ps, const NeighbourList& nl, const K& kernel,
                                bool classify) {
  constexpr int D = K::dimension;
  const std::size_t n = ps.n_active();
  const double* x = ps.data(Field::position);
  const double* m = ps.data(Field::mass);
  const double* rho = ps.data(Field::density);
  const double* u = ps.data(Field::pore_pressure);
  const double* image = ps.data(Field::wall_image);
  const std::int32_t* kind = ps.kind();
  const double* gravity = env_.gravity.data();
  const double rho_w = rho_w_;
  wall_phi_.resize(n);
  if (classify) {
    wall_inside_.assign(n, 0);
    flow_ghost_.assign(n, no_ghost);
    if (!drained_walls_.empty()) wall_box_.assign(n, -1);
  }
  double* wall_phi = wall_phi_.data();
  unsigned char* inside = wall_inside_.data();
  std::uint32_t* ghost = flow_ghost_.data();
  // A wall particle whose mirror image lies inside the soil (a Shepard sum of at least 1/2
  // there) stands for the reflection of the soil particle nearest its image (its ghost): it
  // lends that particle's phi (and k_rel), and prepare_pore_flow places it at the particle's
  // reflection. The wall is then a plane of symmetry of phi, the sum keeps its full support,
  // and every pair with a ghost has its mirrored twin with the same coefficient, so the walls'
  // fluxes cancel exactly: the flow conserves the water. (The first version interpolated phi
  // at the fixed images, as the slip walls' image velocity: a column settling by 1e-4 of its
  // height under rain then lost 4-7 % of it into its side walls.) One whose image lies outside
  // (above the soil's surface) stands for the outside and is left out as missing. The ghosts
  // are found in the classifying pass, once per step.
  const bool drained = !drained_walls_.empty();
  const double gamma_w = gamma_w_;
  // With unsaturated materials the classifying pass also sets the walls' k_rel (flow_kr_ holds
  // the soil's at the step's u).
  double* kr = classify && unsaturated_ ? flow_kr_.data() : nullptr;
#pragma omp parallel for schedule(dynamic, 512)
  for (std::size_t i = 0; i < n; ++i) {
    wall_phi[i] = 0;
    if (kind[i] != Kind::wall) continue;
    if (classify) {
      double nearest = 1e300, shepard = 0;
      for_image_soil(nl, i, image, x, kernel, kernel, [&](std::uint32_t j, double, double w) {
        shepard += m[j] / rho[j] * w;
        double r2 = 0;
        for (int d = 0; d < D; ++d) {
          const double dx = image[D * i + d] - x[D * j + d];
          r2 += dx * dx;
        }
        if (r2 < nearest) {
          nearest = r2;
          ghost[i] = j;
        }
      });
      inside[i] = shepard >= 0.5;
    }
    const std::uint32_t g = ghost[i];
    if (g == no_ghost) continue;
    double gx = 0;
    for (int d = 0; d < D; ++d) gx += gravity[d] * x[D * g + d];
    wall_phi[i] = u[g] - rho_w * gx;
    if (kr) kr[i] = kr[g];
    if (drained) {
      // A drained wall holds phi_b = gamma_w H at its surface point, midway to the image: the
      // wall particle lends the ghost's phi reflected through it, 2 phi_b - phi_g. Its box is
      // found in the classifying pass.
      if (classify) {
        double b[3] = {};
        wall_surface_point(x, image, i, D, b);
        wall_box_[i] = drained_wall_box(b);
      }
      if (wall_box_[i] >= 0)
        wall_phi[i] = 2 * gamma_w * drained_walls_[wall_box_[i]].value - wall_phi[i];
    }
  }
}

template <class K>
double SoilModule::prepare_pore_flow(const ParticleSet& ps, const NeighbourList& nl,
                                     const K& kernel) {
  // The flow is linear in u at the step's positions:
  //   du_i/dt = diag_i u_i - sum_soil c_e u_j - sum_walls c_e phi_w + const_i,
  // with one coefficient c_e per list entry. They are set once per step, and each flow
  // sub-step is then a sum over the lists with no kernel evaluated.
  constexpr int D = K::dimension;
  const std::size_t n = ps.n_active();
  const double* x = ps.data(Field::position);
  const double* m = ps.data(Field::mass);
  const double* rho = ps.data(Field::density);
  const std::int32_t* kind = ps.kind();
  const std::int32_t* material = ps.material();
  const SoilMaterial* table = materials_.data();
  double g2 = 0;
  for (int d = 0; d < D; ++d) g2 += env_.gravity[d] * env_.gravity[d];
  const double gamma_w = rho_w_ * std::sqrt(g2);
  const double coefficient = k_f_ / ((gamma_w > 0 ? gamma_w : rho_w_) * laplacian_norm_);
  const double rho_w = rho_w_, eta2 = 0.01 * env_.h * env_.h, w0 = kernel.w(0.0);
  const double* gravity = env_.gravity.data();
  const bool drained = drained_surface_;
  const double u_surface = surface_pore_pressure_;
  // Free water over the soil (the water:soil interaction): its pressure p(x_i) at the
  // particle, continued hydrostatically, gives u_s at the surface above it.
  const bool free_water = free_water_on_.size() >= n && free_water_p_.size() >= n;
  const unsigned char* wet = free_water ? free_water_on_.data() : nullptr;
  const double* p_water = free_water ? free_water_p_.data() : nullptr;
  long under_water = 0;
  const double inv_interior = 1.0 / drained_interior_;
  const double least_depth = smallest_depth * env_.dp;
  const double own_mirror2 = 0.25 * env_.dp * env_.dp;
  const std::vector<double>& shares = drained_shepard_;
  const std::vector<double>& depths = drained_depth_;
  // Only saturated pores (u > 0) carry the flow: an unsaturated particle (u <= 0, the suction
  // of the mapped state, or a pore that took in air) keeps its u as in the undrained rule, its
  // conductivity taken as 0 (van Genuchten's k(S) falls by orders of magnitude past the air
  // entry), so the phreatic surface bounds the flow.
  const double* u = ps.data(Field::pore_pressure);
  // The saturated conductivity of each particle: its material's k, or with kozeny_carman that
  // of its current porosity n = 1 - (1 - n_0) rho / rho_0 (incompressible grains: the
  // particle's volume is m / rho), k = k_0 [n^3 / (1 - n)^2] / [n_0^3 / (1 - n_0)^2].
  const double* ks = nullptr;
  if (kozeny_carman_) {
    flow_ks_.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const SoilMaterial& mi = table[material[i]];
      double k = mi.k_h;
      if (mi.kozeny_carman && kind[i] == Kind::fluid) {
        const double n0 = mi.porosity;
        const double ni = std::clamp(1.0 - (1.0 - n0) * rho[i] / mi.rho0, 1e-3, 0.999);
        k *= ni * ni * ni / ((1 - ni) * (1 - ni)) * (1 - n0) * (1 - n0) / (n0 * n0 * n0);
      }
      flow_ks_[i] = k;
    }
    ks = flow_ks_.data();
  }
  auto saturated_k = [&](std::size_t j) { return ks ? ks[j] : table[material[j]].k_h; };
  auto conductivity = [&](std::size_t j) { return u[j] > 0 ? saturated_k(j) : 0.0; };
  // An unsaturated material conducts k k_rel(psi) at every u. Between two of them the mean is
  // harmonic in k (layers in series) and arithmetic in k_rel: a harmonic k_rel would take the
  // dry side's k_rel_min across a wetting front, which then could not advance into dry soil.
  const bool unsaturated = unsaturated_;
  if (unsaturated) {
    flow_kr_.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const SoilMaterial& mi = table[material[i]];
      flow_kr_[i] = kind[i] != Kind::fluid ? 0.0
                    : mi.unsaturated       ? mi.retention.relative_conductivity(u[i] / gamma_w)
                    : u[i] > 0             ? 1.0
                                           : 0.0;
    }
  }
  wall_image_phi(ps, nl, kernel, true);
  const unsigned char* inside = wall_inside_.data();
  const std::uint32_t* ghost = flow_ghost_.data();
  const double* image = ps.data(Field::wall_image);
  const double* mirror = ps.data(Field::wall_mirror);
  const double* kr = flow_kr_.data();
  const double rain = rainfall_ * k_f_ / laplacian_norm_;  // in the rate's units (K_f theta)
  const double g_norm = std::sqrt(g2);
  // An anisotropic conductivity weighs each pair by its direction against gravity g^ (the last
  // axis without gravity): the pair's k is then k_h, and w(a, c^2) with a = k_v / k_h of the
  // pair's harmonic means and c = e . g^ (sph/anisotropic_darcy.h). The drained surface and
  // the rain take the first moment S1a of the particle's own weights.
  const bool anisotropic = anisotropic_;
  const AnisotropicWeight& weight_of = anisotropic_weight_;
  double down[D] = {};
  if (g_norm > 0)
    for (int d = 0; d < D; ++d) down[d] = gravity[d] / g_norm;
  else
    down[D - 1] = -1;
  flow_offset_.resize(n + 1);
  flow_offset_[0] = 0;
  for (std::size_t i = 0; i < n; ++i)
    flow_offset_[i + 1] = flow_offset_[i] + (kind[i] == Kind::fluid ? nl.size(i) : 0);
  flow_coef_.resize(flow_offset_[n]);
  flow_diag_.assign(n, 0.0);
  flow_const_.assign(n, 0.0);
  double* coef = flow_coef_.data();
  double a_max = 0;
  if (rain > 0) rain_in_.assign(n, 0.0);
  double* rain_in = rain > 0 ? rain_in_.data() : nullptr;
  // The water balance's particles: next to a drained wall, or drained through the surface.
  const bool drained_walls = !drained_walls_.empty();
  const std::int32_t* wall_box = drained_walls ? wall_box_.data() : nullptr;
  std::vector<unsigned char> boundary(drained || drained_walls ? n : 0, 0);
  if (drained) {
    surface_diag_.assign(n, 0.0);
    surface_const_.assign(n, 0.0);
  }
#pragma omp parallel for schedule(dynamic, 256) reduction(max : a_max) reduction(+ : under_water)
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) continue;
    const bool unsaturated_i = unsaturated && table[material[i]].unsaturated;
    const bool wet_i = wet && wet[i];
    const double k_i = unsaturated ? saturated_k(i) * kr[i] : conductivity(i);
    double gxi = 0;
    for (int d = 0; d < D; ++d) gxi += gravity[d] * x[D * i + d];
    double shepard_drained = m[i] / rho[i] * w0;
    double diag = 0, constant = 0, shepard = m[i] / rho[i] * w0, S1[D] = {}, S1a[D] = {};
    const double a_i = table[material[i]].anisotropy;
    double* c = coef + flow_offset_[i];
    for (const std::uint32_t* it = nl.begin(i); it != nl.end(i); ++it, ++c) {
      const std::uint32_t j = *it;
      *c = 0;
      const bool wall_j = kind[j] == Kind::wall;
      if (wall_j && !inside[j]) continue;  // beyond the surface: missing
      if (wall_box && wall_j && wall_box[j] >= 0) boundary[i] = 1;
      double dx[D], r2 = 0, gx = 0, r_share = -1;
      const std::uint32_t g = wall_j ? ghost[j] : no_ghost;
      if (g != no_ghost) {
        // The ghost: the reflection b + M (x_g - b) of the soil particle g through the wall
        // surface point b of wall particle j.
        double b[D], xg[D];
        wall_surface_point(x, image, j, D, b);
        for (int a = 0; a < D; ++a) {
          xg[a] = b[a];
          for (int c2 = 0; c2 < D; ++c2)
            xg[a] += mirror[6 * j + voigt[a][c2]] * (x[D * g + c2] - b[c2]);
        }
        for (int d = 0; d < D; ++d) dx[d] = x[D * i + d] - xg[d];
        // The drained surface's share takes the ghost of the wall particle's own mirror
        // particle (within dp/2 of its image) at the wall particle moved by that particle's
        // offset from the image, x_j + (x_g - image_j): the soil's own spacing continued into
        // the wall. A soil that stands off a wall by a gap (it moved away under the seepage
        // force, or the lattice is disordered) then keeps its full share there. At the
        // mirrored places the ghosts of a gap d stand 2 d from the first row, and a gap of
        // 0.02 dp already took the share below surface_share: the first row along the drained
        // upstream face of Charny's dam (a gap of 0.04 dp at dp = 0.125 m) drained at u_s as a
        // seepage face and took 12 % of q from the wall straight back out. A ghost that
        // repeats another soil particle's (its image lies farther from the soil, as behind a
        // column two particles wide) keeps its mirrored place. The rain keeps the mirrored
        // share: its term 2 r (g^ . S1) is directional, so a gap beside a wall takes no rain,
        // while the second row under a surface (0.981 of the interior's on the lattice,
        // against surface_share) must keep its part of the rain where the soil has been
        // squeezed between two walls.
        if (drained) {  // the share is used by the drained surface only
          double offset2 = 0, s2 = 0;
          for (int d = 0; d < D; ++d) {
            const double o = x[D * g + d] - image[D * j + d];
            const double e = x[D * i + d] - (x[D * j + d] + o);
            offset2 += o * o;
            s2 += e * e;
          }
          if (offset2 < own_mirror2) r_share = std::sqrt(s2);
        }
      } else {
        for (int d = 0; d < D; ++d) dx[d] = x[D * i + d] - x[D * j + d];
      }
      for (int d = 0; d < D; ++d) {
        r2 += dx[d] * dx[d];
        gx += gravity[d] * dx[d];
      }
      const double r = std::sqrt(r2);
      const double V = g != no_ghost ? m[g] / rho[g] : m[j] / rho[j];
      const double w_r = kernel.w(r);
      shepard += V * w_r;
      shepard_drained += V * (r_share >= 0 ? kernel.w(r_share) : w_r);
      if (r >= kernel.support()) continue;  // a ghost beyond the support
      const double w = V * kernel.gradient_factor(r) * r2 / (r2 + eta2);
      for (int d = 0; d < D; ++d) S1[d] += w * dx[d];
      double c_down2 = 0, own = 1;  // own: the weight at the particle's own a
      if (anisotropic) {
        double c_down = 0;
        for (int d = 0; d < D; ++d) c_down += down[d] * dx[d];
        c_down2 = c_down * c_down / r2;
        own = weight_of(a_i, c_down2, D);
        for (int d = 0; d < D; ++d) S1a[d] += own * w * dx[d];
      }
      double a_ij = a_i;
      // A ghost pair takes the conductivity its mirrored twin in the soil takes.
      double k_ij = k_i;
      const std::uint32_t jk = g != no_ghost ? g : j;
      if (!wall_j || g != no_ghost) {
        // With k_v = a k_h, the ratio of the two harmonic means.
        const double a_j = table[material[jk]].anisotropy;
        auto pair_ratio = [&](double ki, double kj) {
          const double across = a_i * ki + a_j * kj;
          return across > 0 ? a_i * a_j * (ki + kj) / across : a_i;
        };
        if (unsaturated_i && table[material[jk]].unsaturated) {
          const double ki = saturated_k(i), kj = saturated_k(jk);
          k_ij = 2.0 * ki * kj / (ki + kj) * 0.5 * (kr[i] + kr[jk]);
          if (anisotropic && a_j != a_i) a_ij = pair_ratio(ki, kj);
        } else {
          const double k_j = unsaturated ? saturated_k(jk) * kr[jk] : conductivity(jk);
          k_ij = k_i + k_j > 0 ? 2.0 * k_i * k_j / (k_i + k_j) : 0.0;
          if (anisotropic && a_j != a_i) a_ij = pair_ratio(k_i, k_j);
        }
      }
      *c = coefficient * 2.0 * k_ij * w;  // <= 0
      if (anisotropic) *c *= a_ij == a_i ? own : weight_of(a_ij, c_down2, D);
      diag += *c;
      // phi_i - phi_j = (u_i - u_j) - rho_w g . x_ij; at a wall phi_i - phi_w with
      // phi_i = u_i - rho_w g . x_i.
      constant += *c * -rho_w * (wall_j ? gxi : gx);
    }
    const double share = shepard * inv_interior, share_drained = shepard_drained * inv_interior;
    // An unsaturated particle under the surface (u < u_s) meets air there: no water leaves,
    // and rain comes in. The missing neighbours continue phi with the gradient of the Darcy
    // flux r g^ through the surface, grad phi = -gamma_w r g^ / (k k_rel); their part of the
    // sum is then 2 r (g^ . S1) (times K_f in the rate's units), whatever k, normalised on the
    // lattice (laplacian_norm_); 0 where the surface faces sideways or down. A saturated
    // particle there drains at u_s (a seepage face, or the ponding of rain the soil cannot
    // take in).
    // A particle at a surface by either share is closed to the air (a soil pressed against a
    // wall may pass the drained share's test alone; it must not drain in there with u < u_s).
    // Under free water the surface meets water, not air.
    const bool air_above = !wet_i && (share < surface_share || share_drained < surface_share) &&
                           u[i] < u_surface && (unsaturated_i || rain > 0);
    if (air_above) {
      if (rain > 0 && share < surface_share) {
        // Anisotropic: the flux r g^ is carried by grad phi = -gamma_w r g^ / k_v.
        double gs = 0;
        for (int d = 0; d < D; ++d) gs += gravity[d] * (anisotropic ? S1a[d] / a_i : S1[d]);
        const double taken = 2.0 * rain * std::max(0.0, gs / g_norm);
        constant += taken;
        rain_in[i] = m[i] / rho[i] * taken;
      }
    } else if (drained && share_drained < surface_share) {
      // The depth below the surface from the lattice rows' Shepard sums: linear between two
      // rows, and towards 0 above the top row.
      double depth = depths.back();
      if (share_drained <= shares.front()) {
        depth = depths.front() * share_drained / shares.front();
      } else {
        for (std::size_t k = 1; k < shares.size(); ++k)
          if (share_drained < shares[k]) {
            const double t = (share_drained - shares[k - 1]) / (shares[k] - shares[k - 1]);
            depth = depths[k - 1] + t * (depths[k] - depths[k - 1]);
            break;
          }
      }
      depth = std::max(depth, least_depth);
      // Anisotropic: u falls along the normal S1 / |S1|, and the weights are S1a's.
      double s1 = 0, gs = 0, s1a = 0;
      for (int d = 0; d < D; ++d) {
        s1 += S1[d] * S1[d];
        s1a += S1[d] * S1a[d];
        gs += gravity[d] * (anisotropic ? S1a[d] : S1[d]);
      }
      s1 = std::sqrt(s1);
      if (anisotropic) s1 = s1 > 0 ? s1a / s1 : 0.0;
      // 2 k_i (-(u_i - u_s) |S1| / d + rho_w g . S1)
      double u_s = u_surface;
      if (wet_i) {
        // The water's pressure at the surface point, depth d above the particle along the
        // normal S1 / |S1|: p(x_i) less rho_w |g . S1| d / |S1|.
        double s1_norm = 0, gn = 0;
        for (int d = 0; d < D; ++d) s1_norm += S1[d] * S1[d];
        s1_norm = std::sqrt(s1_norm);
        for (int d = 0; d < D; ++d) gn += gravity[d] * S1[d];
        u_s = p_water[i] - (s1_norm > 0 ? rho_w * std::abs(gn) / s1_norm * depth : 0.0);
        u_s = std::max(u_s, 0.0);
        ++under_water;
      }
      double surface_diag = -coefficient * 2.0 * k_i * s1 / depth;
      double surface_constant = coefficient * 2.0 * k_i * rho_w * gs;
      if (u_s != 0) surface_constant += coefficient * 2.0 * k_i * u_s * s1 / depth;
      diag += surface_diag;
      constant += surface_constant;
      surface_diag_[i] = surface_diag;
      surface_const_[i] = surface_constant;
      boundary[i] = 1;
    }
    flow_diag_[i] = diag;
    flow_const_[i] = constant;
    a_max = std::max(a_max, -diag);
  }
  free_water_surface_ = under_water;
  flow_boundary_.clear();
  for (std::size_t i = 0; i < boundary.size(); ++i)
    if (boundary[i]) flow_boundary_.push_back(static_cast<std::uint32_t>(i));
  // The step's rain, summed serially in the particles' (cell-sorted) order: the figure does
  // not depend on the threads.
  rain_rate_ = 0;
  if (rain_in)
    for (std::size_t i = 0; i < n; ++i) rain_rate_ += rain_in[i] / k_f_;
  return a_max;
}

void SoilModule::pore_flow_rates(const ParticleSet& ps, const NeighbourList& nl,
                                 bool walls_current) {
  if (!walls_current) with_kernel(env_, [&](const auto& k) { wall_image_phi(ps, nl, k, false); });
  const std::size_t n = ps.n_active();
  const double* u = ps.data(Field::pore_pressure);
  const std::int32_t* kind = ps.kind();
  const double* wall_phi = wall_phi_.data();
  const double* coef = flow_coef_.data();
  pore_rate_.resize(n);
  double* rate = pore_rate_.data();
  // With drained walls also each particle's exchange with each box, c (phi_i - phi_w) summed
  // (drain_rate_, in the rate's units; negative where water leaves).
  const bool drained = !drained_walls_.empty();
  const std::size_t boxes = drained_walls_.size();
  if (drained) drain_rate_.resize(n * boxes);
  const std::int32_t* wall_box = drained ? wall_box_.data() : nullptr;
  double* drain = drained ? drain_rate_.data() : nullptr;
  const int D = ps.dim();
  const double* x = ps.data(Field::position);
  const double* gravity = env_.gravity.data();
  const double rho_w = rho_w_;
#pragma omp parallel for schedule(dynamic, 512)
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) {
      rate[i] = 0;
      continue;
    }
    double sum = flow_diag_[i] * u[i] + flow_const_[i];
    const double* c = coef + flow_offset_[i];
    double phi_i = u[i];
    double* out = drained ? drain + boxes * i : nullptr;
    if (drained) {
      for (int d = 0; d < D; ++d) phi_i -= rho_w * gravity[d] * x[D * i + d];
      for (std::size_t b = 0; b < boxes; ++b) out[b] = 0;
    }
    for (const std::uint32_t* it = nl.begin(i); it != nl.end(i); ++it, ++c) {
      const std::uint32_t j = *it;
      if (kind[j] != Kind::wall) {
        sum -= *c * u[j];
        continue;
      }
      sum -= *c * wall_phi[j];
      if (drained && wall_box[j] >= 0) out[wall_box[j]] += *c * (phi_i - wall_phi[j]);
    }
    rate[i] = sum;
  }
}

void SoilModule::account_flow(const ParticleSet& ps, double step) {
  // Serially, in the particles' (cell-sorted) order: the figures do not depend on the threads.
  // Only the particles next to a drained wall or under the drained surface (flow_boundary_).
  rain_taken_ += rain_rate_ * step;
  const std::size_t boxes = drained_walls_.size();
  const bool surface = !surface_diag_.empty();
  if (boxes == 0 && !surface) return;
  const double* m = ps.data(Field::mass);
  const double* rho = ps.data(Field::density);
  const double* u = ps.data(Field::pore_pressure);
  drain_discharge_.assign(boxes, 0.0);
  drained_out_.resize(boxes, 0.0);
  double through_surface = 0;
  for (const std::uint32_t i : flow_boundary_) {
    const double V = m[i] / rho[i];
    for (std::size_t b = 0; b < boxes; ++b) drain_discharge_[b] -= V * drain_rate_[boxes * i + b];
    if (surface) through_surface -= V * (surface_diag_[i] * u[i] + surface_const_[i]);
  }
  for (std::size_t b = 0; b < boxes; ++b) {
    drain_discharge_[b] /= k_f_;
    drained_out_[b] += drain_discharge_[b] * step;
  }
  surface_discharge_ = through_surface / k_f_;
  surface_out_ += surface_discharge_ * step;
}

void SoilModule::advance_pore_flow(ParticleSet& ps, double dt) {
  if (!flow_neighbours_ || dt <= 0) return;
  const std::size_t n = ps.n_active();
  double* u = ps.data(Field::pore_pressure);
  double* s = ps.data(Field::stress);
  const std::int32_t* kind = ps.kind();
  double a_max = 0;
  with_kernel(env_, [&](const auto& k) { a_max = prepare_pore_flow(ps, *flow_neighbours_, k); });
  if (unsaturated_) {
    advance_unsaturated_flow(ps, dt);
    return;
  }
  const long substeps = std::max(1L, static_cast<long>(std::ceil(dt * a_max / flow_courant)));
  const double dt_flow = dt / static_cast<double>(substeps);
  for (long k = 0; k < substeps; ++k) {
    pore_flow_rates(ps, *flow_neighbours_, k == 0);  // the first: prepare set the walls' phi
    account_flow(ps, dt_flow);
    const double* rate = pore_rate_.data();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (kind[i] != Kind::fluid) continue;
      // The flow changes u at a fixed effective stress: the total stress takes the change.
      const double du = dt_flow * rate[i];
      u[i] += du;
      for (int c = 0; c < 3; ++c) s[6 * i + c] -= du;
    }
  }
  flow_substeps_ += substeps;
  flow_substeps_max_ = std::max(flow_substeps_max_, substeps);
  ++flow_steps_;
}

void SoilModule::advance_unsaturated_flow(ParticleSet& ps, double dt) {
  // An unsaturated particle advances its water content, d theta = rate dt / K_f, and takes the
  // u of the new theta; its rate per Pa is then a_ii / (K_f C) with the capacity C = d theta /
  // du, which changes with u: each sub-step is as long as the stiffest particle allows at the
  // current u. The total stress takes the change of chi u (the effective stress stays).
  const std::size_t n = ps.n_active();
  double* u = ps.data(Field::pore_pressure);
  double* s = ps.data(Field::stress);
  const std::int32_t* kind = ps.kind();
  const std::int32_t* material = ps.material();
  const SoilMaterial* table = materials_.data();
  const double k_f = k_f_;
  flow_theta_.resize(n);
  double* theta = flow_theta_.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    if (kind[i] == Kind::fluid && table[material[i]].unsaturated)
      theta[i] = water_content(table[material[i]], u[i]);
  double remaining = dt;
  long substeps = 0;
  while (remaining > 0) {
    double a_max = 0;
#pragma omp parallel for schedule(static) reduction(max : a_max)
    for (std::size_t i = 0; i < n; ++i) {
      if (kind[i] != Kind::fluid) continue;
      const SoilMaterial& m = table[material[i]];
      const double a = -flow_diag_[i] / (m.unsaturated ? k_f * water_capacity(m, u[i]) : 1.0);
      a_max = std::max(a_max, a);
    }
    double step = a_max > 0 ? std::min(remaining, flow_courant / a_max) : remaining;
    if (remaining - step <= 1e-9 * dt) step = remaining;
    pore_flow_rates(ps, *flow_neighbours_, substeps == 0);
    account_flow(ps, step);
    const double* rate = pore_rate_.data();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (kind[i] != Kind::fluid) continue;
      const SoilMaterial& m = table[material[i]];
      double change = step * rate[i];
      if (m.unsaturated) {
        theta[i] += change / k_f;
        const double u_new = pore_pressure_at(m, theta[i], u[i]);
        change = bishop_chi(m, u_new) * u_new - bishop_chi(m, u[i]) * u[i];
        u[i] = u_new;
      } else {
        u[i] += change;
      }
      for (int c = 0; c < 3; ++c) s[6 * i + c] -= change;
    }
    remaining -= step;
    ++substeps;
  }
  flow_substeps_ += substeps;
  flow_substeps_max_ = std::max(flow_substeps_max_, substeps);
  ++flow_steps_;
}

void SoilModule::compute_surcharge(const ParticleSet& ps, const NeighbourList& nl) {
  // The load q on the free surface: the momentum sum of the stress sigma + q I, whose free
  // surface is traction free, less that of sigma. The difference is this sum of q alone; it
  // vanishes inside the body, where the neighbourhood is full.
  with_kernel(env_, [&](const auto& kernel) {
    constexpr int D = std::decay_t<decltype(kernel)>::dimension;
    const std::size_t n = ps.n_active();
    const double* x = ps.data(Field::position);
    const double* m = ps.data(Field::mass);
    const double* rho = ps.data(Field::density);
    const double* L = kernel_correction_ ? ps.data(Field::kernel_correction) : nullptr;
    const std::int32_t* kind = ps.kind();
    const bool multi = materials_.size() > 1;
    const double q = surface_pressure_;
    surcharge_acc_.assign(static_cast<std::size_t>(D) * n, 0.0);
    double* acc = surcharge_acc_.data();
#pragma omp parallel for schedule(dynamic, 256)
    for (std::size_t i = 0; i < n; ++i) {
      if (kind[i] != Kind::fluid) continue;
      double a[D] = {};
      for (const std::uint32_t* it = nl.begin(i); it != nl.end(i); ++it) {
        const std::uint32_t j = *it;
        double dx[D], r2 = 0;
        for (int d = 0; d < D; ++d) {
          dx[d] = x[D * i + d] - x[D * j + d];
          r2 += dx[d] * dx[d];
        }
        const double F = kernel.gradient_factor(std::sqrt(r2));
        const bool wall_j = kind[j] == Kind::wall;
        // The same (corrected) kernel gradient and stress form as the momentum sum.
        double grad[D];
        for (int a2 = 0; a2 < D; ++a2) {
          double g = dx[a2];
          if (L) {
            g = 0;
            for (int b = 0; b < D; ++b)
              g += (wall_j ? L[9 * i + 3 * a2 + b]
                           : 0.5 * (L[9 * i + 3 * a2 + b] + L[9 * j + 3 * a2 + b])) *
                   dx[b];
          }
          grad[a2] = F * g;
        }
        const double form = multi ? 2.0 / (rho[i] * rho[j])
                                  : 1.0 / (rho[i] * rho[i]) + 1.0 / (rho[j] * rho[j]);
        for (int d = 0; d < D; ++d) a[d] += m[j] * q * form * grad[d];
      }
      for (int d = 0; d < D; ++d) acc[D * i + d] = a[d];
    }
  });
}

}  // namespace geohazard::sph

// Pair loops of the SPH soil module (equations in sph/soil.h): wall image velocities and
// kernel-gradient correction, velocity gradient and continuity, wall stresses, momentum. Every
// loop is a gather: particle i writes only its own entries, so results do not depend on the
// thread count.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "sph/pair_simd.h"
#include "sph/soil.h"
#include "sph/wall_image.h"

namespace geohazard::sph {

namespace {
/// Index of tensor component (a, b) in the 6-vector xx, yy, zz, xy, yz, xz.
constexpr int voigt[3][3] = {{0, 3, 5}, {3, 1, 4}, {5, 4, 2}};

/// Component (a, b) of the mirror of wall particle j (Field::wall_mirror, 6 per particle).
inline double mirror_ab(const double* mirror, std::size_t j, int a, int b) {
  return mirror[6 * j + voigt[a][b]];
}

/// Component (a, b) of the projector P_j = (I - M_j) / 2 onto the wall normals of wall
/// particle j: n n^T behind a face, I behind a corner.
inline double normal_projector_ab(const double* mirror, std::size_t j, int a, int b) {
  return 0.5 * ((a == b ? 1.0 : 0.0) - mirror_ab(mirror, j, a, b));
}

/// v_i - v_j for a soil neighbour. A wall particle j lends the velocity v_w,j: on a no-slip
/// wall zero (the wall at rest), on a free-slip or friction wall the soil velocity at its mirror
/// image, mirrored (SoilModule::wall_image_velocities), so that the wall is a plane of symmetry
/// of the velocity field. A slip wall particle without soil near its image (image_j false) drops
/// out of the tangential gradient: only the part normal to the wall counts, P_j v_i with the
/// projector P_j = (I - M_j) / 2 of its mirror M_j (n n^T behind a face, I behind a corner).
template <int D>
inline void relative_velocity(const double* v, const double* v_wall, const double* mirror,
                              const unsigned char* image, std::size_t i, std::size_t j,
                              bool wall_j, bool slip, double* dv) {
  for (int d = 0; d < D; ++d) {
    if (!wall_j) {
      dv[d] = v[D * i + d] - v[D * j + d];
    } else if (!slip) {
      dv[d] = v[D * i + d];
    } else if (image[j]) {
      dv[d] = v[D * i + d] - v_wall[D * j + d];
    } else {
      double pv = 0;
      for (int b = 0; b < D; ++b)
        pv += normal_projector_ab(mirror, j, d, b) * v[D * i + b];
      dv[d] = pv;
    }
  }
}
}  // namespace

template <class K>
void SoilModule::wall_image_velocities(ParticleSet& ps, const NeighbourList& nl, const K& kernel) {
  constexpr int D = K::dimension;
  const std::size_t n = ps.n_active();
  const double* x = ps.data(Field::position);
  const double* v = ps.data(Field::velocity);
  const double* image = ps.data(Field::wall_image);
  const double* mirror = ps.data(Field::wall_mirror);
  double* vw = ps.data(Field::wall_velocity);
  const std::int32_t* kind = ps.kind();
  has_image_.resize(n);
  unsigned char* has = has_image_.data();
  // The image velocity is interpolated over the soil within one spacing of the image point
  // (the kernel with h = dp/2): on the lattice that is the one particle at the image, so that
  // the wall is a discrete plane of symmetry; a Shepard average over the full support would
  // smear the free-surface layer into the wall. With no soil that close the full support is
  // used, and with none there the wall particle has no image.
  const K narrow(0.5 * env_.dp);
#pragma omp parallel for schedule(dynamic, 512)
  for (std::size_t i = 0; i < n; ++i) {
    has[i] = 0;
    if (kind[i] != Kind::wall) continue;
    double sum_n = 0, sum_w = 0, vn[D] = {}, vf[D] = {};
    for_image_soil(nl, i, image, x, kernel, narrow, [&](std::uint32_t j, double wn, double w) {
      sum_n += wn;
      sum_w += w;
      for (int d = 0; d < D; ++d) {
        vn[d] += wn * v[D * j + d];
        vf[d] += w * v[D * j + d];
      }
    });
    const double total = sum_n > 0 ? sum_n : sum_w;
    const double* sum_v = sum_n > 0 ? vn : vf;
    for (int d = 0; d < D; ++d) {
      double mirrored = 0;
      for (int b = 0; b < D; ++b) mirrored += mirror_ab(mirror, i, d, b) * sum_v[b];
      vw[D * i + d] = total > 0 ? mirrored / total : 0.0;
    }
    has[i] = total > 0;
  }
}

template <class K>
void SoilModule::geometry_pass(ParticleSet& ps, const NeighbourList& nl, const K& kernel) {
  constexpr int D = K::dimension;
  geometry_fresh_ = true;
  if (wall_ != Wall::no_slip) wall_image_velocities(ps, nl, kernel);
  if (!kernel_correction_) return;
  const std::size_t n = ps.n_active();
  const double* x = ps.data(Field::position);
  const double* m = ps.data(Field::mass);
  const double* rho = ps.data(Field::density);
  double* L = ps.data(Field::kernel_correction);
  const std::int32_t* kind = ps.kind();
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) continue;
    Eigen::Matrix<double, D, D> A = Eigen::Matrix<double, D, D>::Zero();
    for (const std::uint32_t* it = nl.begin(i); it != nl.end(i); ++it) {
      const std::uint32_t j = *it;
      double dx[D];
      double r2 = 0;
      for (int d = 0; d < D; ++d) {
        dx[d] = x[D * i + d] - x[D * j + d];
        r2 += dx[d] * dx[d];
      }
      const double VF = m[j] / rho[j] * kernel.gradient_factor(std::sqrt(r2));
      // A = sum_j V_j grad_i W_ij (x) x_ji = -sum_j V_j F_ij x_ij (x) x_ij (symmetric).
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b) A(a, b) -= VF * dx[a] * dx[b];
    }
    double* Li = L + 9 * i;
    for (int c = 0; c < 9; ++c) Li[c] = 0;
    // A particle with too few neighbours (splashed, isolated) keeps the plain gradient; a
    // corner of the lattice (A about diag(1/2)) is still corrected.
    if (A.determinant() > (D == 2 ? 0.1 : 0.01)) {
      const Eigen::Matrix<double, D, D> inv = A.inverse();
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b) Li[3 * a + b] = inv(a, b);
    } else {
      for (int a = 0; a < D; ++a) Li[3 * a + a] = 1.0;
    }
  }
}

template <class K>
void SoilModule::velocity_gradient_with(ParticleSet& ps, const NeighbourList& nl, const K& kernel) {
  constexpr int D = K::dimension;
  const std::size_t n = ps.n_active();
  const double* x = ps.data(Field::position);
  const double* v = ps.data(Field::velocity);
  const double* m = ps.data(Field::mass);
  const double* rho = ps.data(Field::density);
  const double* L = kernel_correction_ ? ps.data(Field::kernel_correction) : nullptr;
  const double* mirror = ps.data(Field::wall_mirror);
  const bool slip = wall_ != Wall::no_slip;
  const double* v_wall = slip ? ps.data(Field::wall_velocity) : nullptr;
  const unsigned char* image = slip ? has_image_.data() : nullptr;
  double* G = ps.data(Field::velocity_gradient);
  double* drho = ps.data(Field::density_rate);
  const std::int32_t* kind = ps.kind();
#if defined(__AVX2__)
  // The 2D sum reads the volumes V_j = m_j / rho_j, divided once per particle, not per pair.
  // Slip walls: the vector sum takes the soil neighbours, a scalar pass the walls.
  const bool volumes = std::is_same_v<K, WendlandC2<2>>;
  if (volumes) {
    volume_.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t j = 0; j < n; ++j) volume_[j] = m[j] / rho[j];
  }
  const double* V = volume_.data();
#endif
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) {
      drho[i] = 0;
      continue;
    }
    double g[D][D] = {};
    bool summed = false;
#if defined(__AVX2__)
    // 2D, Wendland C2: four neighbours at a time (see momentum_with); slip walls are left to
    // the scalar pass below.
    if constexpr (std::is_same_v<K, WendlandC2<2>>) {
      if (volumes) {
        using simd::broadcast;
        const __m256d xi0 = broadcast(x[2 * i]), xi1 = broadcast(x[2 * i + 1]),
                      vi0 = broadcast(v[2 * i]), vi1 = broadcast(v[2 * i + 1]);
        __m256d g00 = _mm256_setzero_pd(), g01 = g00, g10 = g00, g11 = g00;
        auto group = [&](auto walls_out, const std::uint32_t* j) __attribute__((always_inline)) {
          const auto [dx0, dx1, r2, vj0, vj1] = simd::pairs(x, v, j, xi0, xi1);
          const __m256d f_j = simd::fluid(kind, j);  // a no-slip wall lends v = 0
          const __m256d F = kernel.gradient_factor(_mm256_sqrt_pd(r2));
          __m256d VF = simd::gather(V, j) * F;
          if constexpr (decltype(walls_out)::value) VF *= f_j;
          const __m256d dv0 = (vi0 - f_j * vj0) * VF, dv1 = (vi1 - f_j * vj1) * VF;
          g00 -= dv0 * dx0;
          g01 -= dv0 * dx1;
          g10 -= dv1 * dx0;
          g11 -= dv1 * dx1;
        };
        if (slip)
          simd::for_groups(nl.begin(i), nl.size(i), i, [&](const std::uint32_t* j) {
            group(std::true_type{}, j);
          });
        else
          simd::for_groups(nl.begin(i), nl.size(i), i, [&](const std::uint32_t* j) {
            group(std::false_type{}, j);
          });
        g[0][0] = simd::sum(g00);
        g[0][D - 1] = simd::sum(g01);
        g[D - 1][0] = simd::sum(g10);
        g[D - 1][D - 1] = simd::sum(g11);
        summed = true;
      }
    }
#endif
    auto add_pair = [&](const std::uint32_t j) {
      double dx[D];
      double r2 = 0;
      for (int d = 0; d < D; ++d) {
        dx[d] = x[D * i + d] - x[D * j + d];
        r2 += dx[d] * dx[d];
      }
      const double VF = m[j] / rho[j] * kernel.gradient_factor(std::sqrt(r2));
      const bool wall_j = kind[j] == Kind::wall;
      double dv[D];
      relative_velocity<D>(v, v_wall, mirror, image, i, j, wall_j, slip, dv);
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b) g[a][b] -= VF * dv[a] * dx[b];
    };
    if (!summed) {
      for (const std::uint32_t* it = nl.begin(i); it != nl.end(i); ++it) add_pair(*it);
    } else if (slip) {
      // The slip-wall neighbours the vector sum left out.
      for (const std::uint32_t* it = nl.begin(i); it != nl.end(i); ++it)
        if (kind[*it] == Kind::wall) add_pair(*it);
    }
    double* Gi = G + 9 * i;
    for (int c = 0; c < 9; ++c) Gi[c] = 0;
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) {
        double s = 0;
        if (L) {
          // (grad v)^{ab} = sum_c g^{ac} L^{bc}: the correction acts on the kernel gradient.
          for (int c = 0; c < D; ++c) s += g[a][c] * L[9 * i + 3 * b + c];
        } else {
          s = g[a][b];
        }
        Gi[3 * a + b] = s;
      }
    double div = 0;
    for (int d = 0; d < D; ++d) div += Gi[4 * d];
    drho[i] = -rho[i] * div;
  }
}

void SoilModule::configuration_rates(ParticleSet& ps, const NeighbourList& nl) {
  flow_neighbours_ = &nl;  // the flow of update_configuration runs on this step's positions
  with_kernel(env_, [&](const auto& k) {
    geometry_pass(ps, nl, k);
    velocity_gradient_with(ps, nl, k);
  });
}

template <class K>
void SoilModule::extrapolate_walls(ParticleSet& ps, const NeighbourList& nl, const K& kernel) {
  constexpr int D = K::dimension;
  const std::size_t n = ps.n_active();
  const double* x = ps.data(Field::position);
  const double* rho = ps.data(Field::density);
  double* s = ps.data(Field::stress);
  double* p = ps.data(Field::pressure);
  const double* mirror = ps.data(Field::wall_mirror);
  const std::int32_t* kind = ps.kind();
  const double* gravity = env_.gravity.data();
  const bool slip = wall_ != Wall::no_slip;
#pragma omp parallel for schedule(dynamic, 512)
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::wall) {
      if (kind[i] == Kind::fluid) p[i] = -(s[6 * i] + s[6 * i + 1] + s[6 * i + 2]) / 3.0;
      continue;
    }
    // A wall particle's list holds its soil neighbours only. Shepard extrapolation of the soil
    // stress plus the weight of the soil between, Delta = -rho_j g . x_wj (Adami et al. 2012 for
    // the mean stress): in full on the vertical stress, where equilibrium fixes its gradient,
    // and on the horizontal normal stresses in the ratio sigma_h / sigma_v of the neighbours
    // (so a K0 state continues into the wall as a K0 state). Walls do not pull: tensile normal
    // stresses are cut to zero.
    constexpr int up = D - 1;
    double sum_w = 0, sum_s[6] = {0, 0, 0, 0, 0, 0}, sum_g = 0;
    for (const std::uint32_t* it = nl.begin(i); it != nl.end(i); ++it) {
      const std::uint32_t j = *it;
      double r2 = 0, gx = 0;
      for (int d = 0; d < D; ++d) {
        const double dx = x[D * i + d] - x[D * j + d];
        r2 += dx * dx;
        gx += gravity[d] * dx;
      }
      const double w = kernel.w(std::sqrt(r2));
      sum_w += w;
      sum_g -= w * rho[j] * gx;
      for (int c = 0; c < 6; ++c) sum_s[c] += w * s[6 * j + c];
    }
    const double inv = sum_w > 0 ? 1.0 / sum_w : 0.0;
    for (int c = 0; c < 6; ++c) s[6 * i + c] = sum_s[c] * inv;
    const double delta = sum_g * inv, sv = s[6 * i + up];
    for (int c = 0; c < 3; ++c) {
      const double ratio = c == up ? 1.0 : sv < 0 ? std::clamp(s[6 * i + c] / sv, 0.0, 1.0) : 1.0;
      s[6 * i + c] = std::min(s[6 * i + c] + ratio * delta, 0.0);
    }
    if (slip) {
      // Mirror the stress, sigma -> M sigma M^T with the wall particle's mirror M: the shear
      // traction on the wall vanishes (free slip; the friction law adds its own traction).
      double t[3][3], out[3][3];
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) t[a][b] = s[6 * i + voigt[a][b]];
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
          double sum = 0;
          for (int c = 0; c < 3; ++c)
            for (int e = 0; e < 3; ++e)
              sum += mirror_ab(mirror, i, a, c) * t[c][e] * mirror_ab(mirror, i, e, b);
          out[a][b] = sum;
        }
      for (int a = 0; a < 3; ++a)
        for (int b = a; b < 3; ++b) s[6 * i + voigt[a][b]] = out[a][b];
    }
    p[i] = -(s[6 * i] + s[6 * i + 1] + s[6 * i + 2]) / 3.0;
  }
}

void SoilModule::compute_artificial_stress(ParticleSet& ps) {
  const std::size_t n = ps.n_active();
  const int dim = ps.dim();
  const double* s = ps.data(Field::stress);
  const double* rho = ps.data(Field::density);
  double* R = ps.data(Field::artificial_stress);
  const double eps = as_epsilon_;
  has_artificial_stress_.resize(n);
  unsigned char* has = has_artificial_stress_.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const double* si = s + 6 * i;
    double* Ri = R + 6 * i;
    const double f = -eps / (rho[i] * rho[i]);
    for (int c = 0; c < 6; ++c) Ri[c] = 0;
    if (dim == 2) {
      // In-plane principal stresses of [[xx, xy], [xy, yy]] (Gray et al. 2001, eq. 4.5-4.7)
      // without the angle: with tan 2 theta = 2 xy / (xx - yy), cos 2 theta = (xx - yy) / (2 rad)
      // and sin 2 theta = xy / rad, so c^2 = (1 + cos 2 theta) / 2, s^2 = (1 - cos 2 theta) / 2,
      // c s = sin 2 theta / 2, and sigma_1,2 = (xx + yy) / 2 +- rad.
      const double xx = si[0], yy = si[1], xy = si[3];
      const double half_diff = 0.5 * (xx - yy);
      const double rad = std::sqrt(half_diff * half_diff + xy * xy);
      const double cos2 = rad > 0 ? half_diff / rad : 1.0, sin2 = rad > 0 ? xy / rad : 0.0;
      const double cc = 0.5 * (1.0 + cos2), ss = 0.5 * (1.0 - cos2), cs = 0.5 * sin2;
      const double mean = 0.5 * (xx + yy);
      const double s1 = mean + rad, s2 = mean - rad;
      const double r1 = s1 > 0 ? f * s1 : 0.0, r2 = s2 > 0 ? f * s2 : 0.0;
      Ri[0] = cc * r1 + ss * r2;
      Ri[1] = ss * r1 + cc * r2;
      Ri[3] = cs * (r1 - r2);
      Ri[2] = si[2] > 0 ? f * si[2] : 0.0;
    } else {
      Eigen::Matrix3d t;
      t << si[0], si[3], si[5], si[3], si[1], si[4], si[5], si[4], si[2];
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(t);
      Eigen::Vector3d r = es.eigenvalues();
      for (int k = 0; k < 3; ++k) r(k) = r(k) > 0 ? f * r(k) : 0.0;
      const Eigen::Matrix3d Rm = es.eigenvectors() * r.asDiagonal() * es.eigenvectors().transpose();
      for (int a = 0; a < 3; ++a)
        for (int b = a; b < 3; ++b) Ri[voigt[a][b]] = Rm(a, b);
    }
    has[i] = 0;
    for (int c = 0; c < 6; ++c) has[i] |= Ri[c] != 0.0;
  }
}

void SoilModule::prepare(ParticleSet& ps, const NeighbourList& nl) {
  with_kernel(env_, [&](const auto& k) {
    // The first force evaluation of a run comes before any configuration pass.
    if (!geometry_fresh_) geometry_pass(ps, nl, k);
    extrapolate_walls(ps, nl, k);
  });
  if (artificial_stress_) compute_artificial_stress(ps);
}

#if defined(__AVX2__)
namespace {
/// f_ij^eta = (W_ij / W(dp))^eta of a group of four pairs, lane by lane as in the scalar loop,
/// 0 where neither particle carries artificial stress. Kept out of line: most groups have no
/// artificial stress, and the group body stays small enough to be inlined.
template <class K>
[[gnu::noinline]] __m256d artificial_stress_factor(const K& kernel, __m256d r, bool r_i,
                                                   const unsigned char* has_r,
                                                   const std::uint32_t* j, double inv_w_dp,
                                                   double eta) {
  alignas(32) double rl[4], fl[4];
  _mm256_store_pd(rl, r);
  for (int l = 0; l < 4; ++l) {
    const double f = kernel.w(rl[l]) * inv_w_dp;
    fl[l] = (r_i || has_r[j[l]]) && f > 0 ? std::exp(eta * std::log(f)) : 0.0;
  }
  return _mm256_load_pd(fl);
}
}  // namespace
#endif

template <class K>
void SoilModule::momentum_with(ParticleSet& ps, const NeighbourList& nl, const K& kernel) {
  constexpr int D = K::dimension;
  const std::size_t n = ps.n_active();
  const double* x = ps.data(Field::position);
  const double* v = ps.data(Field::velocity);
  const double* m = ps.data(Field::mass);
  const double* rho = ps.data(Field::density);
  const double* s = ps.data(Field::stress);
  const double* R = artificial_stress_ ? ps.data(Field::artificial_stress) : nullptr;
  const unsigned char* has_r = artificial_stress_ ? has_artificial_stress_.data() : nullptr;
  const double* L = kernel_correction_ ? ps.data(Field::kernel_correction) : nullptr;
  const double* mirror = ps.data(Field::wall_mirror);
  const double* v_wall = wall_ != Wall::no_slip ? ps.data(Field::wall_velocity) : nullptr;
  const unsigned char* image = wall_ != Wall::no_slip ? has_image_.data() : nullptr;
  double* acc = ps.data(Field::acceleration);
  const std::int32_t* kind = ps.kind();
  const double h = env_.h;
  const double eta2 = 0.01 * h * h;
  // One material: alpha_pi c_p for every pair. Several: alpha_pi (c_i + c_j) / 2, with c_i for
  // a wall neighbour, and the stress term (sigma_i + sigma_j) / (rho_i rho_j) (Colagrossi &
  // Landrini 2003), which, unlike sigma_i / rho_i^2 + sigma_j / rho_j^2, exerts no force of a
  // uniform stress across a jump in density (the interface of two materials, and the walls,
  // which keep the density of material 0). The vectorised sums serve one material only.
  const bool multi = materials_.size() > 1;
  const double alpha_pi = alpha_pi_, alpha_c = alpha_pi_ * c_p_, beta = beta_pi_;
  const double inv_w_dp = 1.0 / w_dp_, as_eta = as_eta_;
  const bool slip = wall_ != Wall::no_slip, friction = wall_ == Wall::friction;
  const bool rough = rough_;
  const double* eps_p = rough ? ps.data(Field::plastic_strain) : nullptr;
  const double area = D == 2 ? env_.dp : env_.dp * env_.dp;  // a particle's wall contact
  const double dt = dt_, xi_l = xi_l_, c_d = c_d_;
  const std::int32_t* material = ps.material();
  const SoilMaterial* table = materials_.data();
  const double* gravity = env_.gravity.data();
  const double* surcharge = surface_pressure_ > 0 ? surcharge_acc_.data() : nullptr;
  double mu_max = 0;
#if defined(__AVX2__)
  // The 2D sums below read, per neighbour, sigma_j / rho_j^2 (xx, yy, xy) and rho_j as one
  // record of four doubles: one load per neighbour instead of four, and the division by
  // rho_j^2 once per particle instead of once per pair (the same products as the scalar loop).
  // Slip and rough walls: the vector sums take the soil neighbours only (walls masked out), and
  // a scalar pass adds the wall neighbours with their own relative velocity and wall reaction.
  const bool records = std::is_same_v<K, WendlandC2<2>> && !L && !multi;
  const bool walls_apart = slip || rough;
  if (records) {
    pair_record_.resize(4 * n);
    double* rec = pair_record_.data();
#pragma omp parallel for schedule(static)
    for (std::size_t j = 0; j < n; ++j) {
      const double inv_rho_j2 = 1.0 / (rho[j] * rho[j]);
      rec[4 * j] = s[6 * j] * inv_rho_j2;
      rec[4 * j + 1] = s[6 * j + 1] * inv_rho_j2;
      rec[4 * j + 2] = s[6 * j + 3] * inv_rho_j2;
      rec[4 * j + 3] = rho[j];
    }
  }
  const double* rec = pair_record_.data();
#endif

  // Local damping against the unbalanced force, component by component (Cundall 1987), and
  // viscous damping, on the acceleration a of soil particle i.
  auto damp = [&](const std::size_t i, double* a) {
    for (int d = 0; d < D; ++d) {
      const double vd = v[D * i + d];
      const double net = std::abs(a[d] + gravity[d]);
      a[d] -= xi_l * net * (vd > 0 ? 1.0 : vd < 0 ? -1.0 : 0.0) + c_d * vd;
    }
  };
  // One pair's term of the sums (the scalar form of the vector sums below): the acceleration of
  // soil particle i by neighbour j into f, with Si = sigma_i / rho_i^2 and Ri = R_i; returns the
  // pair's viscous mu (<= 0) for the time step.
  auto pair_force = [&](const std::size_t i, const std::uint32_t j, const double* Si,
                        const double* Ri, double* f) __attribute__((always_inline)) {
    const double rho_i = rho[i];
    double dx[D];
    double r2 = 0;
    for (int d = 0; d < D; ++d) {
      dx[d] = x[D * i + d] - x[D * j + d];
      r2 += dx[d] * dx[d];
    }
    const double r = std::sqrt(r2);
    const double F = kernel.gradient_factor(r);
    const bool wall_j = kind[j] == Kind::wall;
    // Kernel gradient, corrected with (L_i + L_j)/2 (L_i at a wall).
    double grad[D];
    if (L) {
      for (int a2 = 0; a2 < D; ++a2) {
        double g = 0;
        for (int b = 0; b < D; ++b) {
          const double Lab = wall_j ? L[9 * i + 3 * a2 + b]
                                    : 0.5 * (L[9 * i + 3 * a2 + b] + L[9 * j + 3 * a2 + b]);
          g += Lab * dx[b];
        }
        grad[a2] = F * g;
      }
    } else {
      for (int d = 0; d < D; ++d) grad[d] = F * dx[d];
    }
    const double rho_j = rho[j], m_j = m[j];
    double dv[D], vx = 0;
    relative_velocity<D>(v, v_wall, mirror, image, i, j, wall_j, slip, dv);
    for (int d = 0; d < D; ++d) vx += dv[d] * dx[d];
    const double mu = vx < 0 ? h * vx / (r2 + eta2) : 0.0;
    const double alpha_cij =
        multi
            ? alpha_pi * (table[material[i]].c_p +
                          (wall_j ? 0.0 : 0.5 * (table[material[j]].c_p - table[material[i]].c_p)))
            : alpha_c;
    const double pi_ij = (-alpha_cij * mu + beta * mu * mu) * 2.0 / (rho_i + rho_j);
    const double inv_rho_j2 = 1.0 / (rho_j * rho_j), inv_rho_ij = 1.0 / (rho_i * rho_j);
    const bool with_r = R && (has_r[i] || has_r[j]);
    double f_eta = 0;
    if (with_r) {
      const double fw = kernel.w(r) * inv_w_dp;
      f_eta = fw > 0 ? std::exp(as_eta * std::log(fw)) : 0.0;
    }
    double T[6];
    for (int c = 0; c < 6; ++c) {
      T[c] =
          (multi ? (s[6 * i + c] + s[6 * j + c]) * inv_rho_ij : Si[c] + s[6 * j + c] * inv_rho_j2) -
          (c < 3 ? pi_ij : 0.0);
      if (with_r) T[c] += f_eta * (Ri[c] + R[6 * j + c]);
    }
    for (int a2 = 0; a2 < D; ++a2) {
      double t = 0;
      for (int b = 0; b < D; ++b) t += T[voigt[a2][b]] * grad[b];
      f[a2] = m_j * t;
    }
    return mu;
  };

#pragma omp parallel for schedule(dynamic, 256) reduction(max : mu_max)
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) {
      for (int d = 0; d < D; ++d) acc[D * i + d] = 0;
      continue;
    }
    const double rho_i = rho[i];
    const double inv_rho_i2 = 1.0 / (rho_i * rho_i);
    double Si[6], Ri[6] = {0, 0, 0, 0, 0, 0};
    for (int c = 0; c < 6; ++c) Si[c] = s[6 * i + c] * inv_rho_i2;
    if (R)
      for (int c = 0; c < 6; ++c) Ri[c] = R[6 * i + c];
    double a[D] = {}, aw[D] = {}, at[D] = {}, mu_i = 0;
    bool summed = false;
#if defined(__AVX2__)
    // 2D, Wendland C2, plain kernel gradient, one material: the same sums four
    // neighbours at a time (slip and rough walls left to the scalar pass below) (sph/pair_simd.h; the last group is filled up with i itself, whose
    // terms vanish since x_ii = 0).
    if constexpr (std::is_same_v<K, WendlandC2<2>>) {
      if (records) {
        using simd::broadcast;
        const __m256d xi0 = broadcast(x[2 * i]), xi1 = broadcast(x[2 * i + 1]),
                      vi0 = broadcast(v[2 * i]), vi1 = broadcast(v[2 * i + 1]),
                      rho_iv = broadcast(rho_i), zero = _mm256_setzero_pd(),
                      hv = broadcast(h), eta2v = broadcast(eta2), alpha_cv = broadcast(alpha_c),
                      betav = broadcast(beta), S0 = broadcast(Si[0]), S1 = broadcast(Si[1]),
                      S3 = broadcast(Si[3]), R0 = broadcast(Ri[0]), R1 = broadcast(Ri[1]),
                      R3 = broadcast(Ri[3]);
        const bool r_i = R && has_r[i];
        __m256d a0 = zero, a1 = zero, mu4 = zero;
        auto group = [&](auto walls_out, const std::uint32_t* j) __attribute__((always_inline)) {
          constexpr bool out = decltype(walls_out)::value;
          const auto [dx0, dx1, r2, vj0, vj1] = simd::pairs(x, v, j, xi0, xi1);
          // A no-slip wall lends v = 0 (relative_velocity): mask its velocity out.
          const __m256d f_j = simd::fluid(kind, j);
          const __m256d r = _mm256_sqrt_pd(r2);
          // Walls apart: a wall neighbour's gradient factor is masked to zero here.
          __m256d F = kernel.gradient_factor(r);
          if constexpr (out) F *= f_j;
          __m256d Sj[4];  // sigma_j / rho_j^2 (xx, yy, xy), rho_j
          simd::gather4(rec, j, Sj);
          const __m256d rho_j = Sj[3], m_j = simd::gather(m, j);
          const __m256d dv0 = vi0 - f_j * vj0, dv1 = vi1 - f_j * vj1;
          const __m256d vx = dv0 * dx0 + dv1 * dx1;
          const __m256d mu =
              _mm256_and_pd(_mm256_cmp_pd(vx, zero, _CMP_LT_OQ), hv * vx / (r2 + eta2v));
          const __m256d pi_ij = (betav * mu * mu - alpha_cv * mu) * broadcast(2.0) / (rho_iv + rho_j);
          if constexpr (out)
            mu4 = _mm256_max_pd(mu4, zero - f_j * mu);
          else
            mu4 = _mm256_max_pd(mu4, zero - mu);
          __m256d T0 = S0 + Sj[0] - pi_ij;
          __m256d T1 = S1 + Sj[1] - pi_ij;
          __m256d T3 = S3 + Sj[2];
          if (R && (r_i || has_r[j[0]] || has_r[j[1]] || has_r[j[2]] || has_r[j[3]])) {
            const __m256d f_eta = artificial_stress_factor(kernel, r, r_i, has_r, j, inv_w_dp, as_eta);
            T0 += f_eta * (R0 + simd::gather(R, 6, 0, j));
            T1 += f_eta * (R1 + simd::gather(R, 6, 1, j));
            T3 += f_eta * (R3 + simd::gather(R, 6, 3, j));
          }
          const __m256d g0 = F * dx0, g1 = F * dx1;
          a0 += m_j * (T0 * g0 + T3 * g1);
          a1 += m_j * (T3 * g0 + T1 * g1);
        };
        if (walls_apart)
          simd::for_groups(nl.begin(i), nl.size(i), i,
                           [&](const std::uint32_t* j) __attribute__((always_inline)) {
                             group(std::true_type{}, j);
                           });
        else
          simd::for_groups(nl.begin(i), nl.size(i), i,
                           [&](const std::uint32_t* j) __attribute__((always_inline)) {
                             group(std::false_type{}, j);
                           });
        a[0] = simd::sum(a0);
        a[1] = simd::sum(a1);
        mu_i = simd::max(mu4);
        summed = true;
      }
    }
#endif
    auto pair_term = [&](const std::uint32_t j, double* f) __attribute__((always_inline)) {
      return pair_force(i, j, Si, Ri, f);
    };
    // The wall reaction's normal part P_j f and tangential part f - P_j f, for the rough
    // wall's floor.
    auto add_wall_reaction = [&](const std::uint32_t j, const double* f) {
      for (int d = 0; d < D; ++d) {
        double fn = 0;
        for (int b = 0; b < D; ++b) fn += normal_projector_ab(mirror, j, d, b) * f[b];
        aw[d] += fn;
        at[d] += f[d] - fn;
      }
    };
    if (!summed) {
      for (const std::uint32_t* it = nl.begin(i); it != nl.end(i); ++it) {
        double f[D];
        mu_i = std::max(mu_i, -pair_term(*it, f));
        for (int d = 0; d < D; ++d) a[d] += f[d];
        if (rough && kind[*it] == Kind::wall) add_wall_reaction(*it, f);
      }
    } else if (walls_apart) {
      // The wall neighbours the vector sums left out.
      for (const std::uint32_t* it = nl.begin(i); it != nl.end(i); ++it) {
        if (kind[*it] != Kind::wall) continue;
        double f[D];
        mu_i = std::max(mu_i, -pair_term(*it, f));
        for (int d = 0; d < D; ++d) a[d] += f[d];
        if (rough) add_wall_reaction(*it, f);
      }
    }
    if (rough) {
      // The slip along the walls: the velocity less its part along the normal wall reaction.
      double an2 = 0;
      for (int d = 0; d < D; ++d) an2 += aw[d] * aw[d];
      const double an = std::sqrt(an2);
      double vt[D] = {}, vt_norm = 0;
      if (an2 > 0) {
        double vn = 0, vt2 = 0;
        for (int d = 0; d < D; ++d) vn += v[D * i + d] * aw[d] / an;
        for (int d = 0; d < D; ++d) {
          vt[d] = v[D * i + d] - vn * aw[d] / an;
          vt2 += vt[d] * vt[d];
        }
        vt_norm = std::sqrt(vt2);
      }
      if (vt_norm > 0 && table[material[i]].law.model() != SoilLaw::Model::elastic) {
        // A rough wall holds a sliding particle with at least the strength of its material:
        // the tangential wall reaction against the slip is raised to c' A / m_i + tan(phi') a_n
        // (A the particle's contact with the wall) where the stress alone transmits less, as
        // in a thin sheet whose stress the kernel cannot resolve. The raise stops the
        // tangential motion within the step at most.
        const materials::Strength& strength = table[material[i]].law.strength();
        const double e = eps_p[i];
        const double limit = strength.cohesion(e) * area / m[i] + strength.tan_friction(e) * an;
        double resist = 0;  // the wall's tangential reaction against the slip, as it stands
        for (int d = 0; d < D; ++d) resist -= at[d] * vt[d] / vt_norm;
        double raise = limit - resist;
        if (dt > 0) raise = std::min(raise, vt_norm / dt - resist);
        if (raise > 0)
          for (int d = 0; d < D; ++d) a[d] -= raise * vt[d] / vt_norm;
      }
    }
    if (surcharge)
      for (int d = 0; d < D; ++d) a[d] += surcharge[D * i + d];
    // With friction walls the damping waits for the friction (below).
    if (!friction) damp(i, a);
    for (int d = 0; d < D; ++d) acc[D * i + d] = a[d];
    mu_max = std::max(mu_max, mu_i);
  }
  mu_max_ = mu_max;
  if (!friction) return;

  // Coulomb friction of the friction walls, per wall particle (docs/design.md, "Friction
  // walls"). Wall particle w pushes its soil neighbours i with the normal force
  // N_w = sum_i m_i (P_w f_iw) . u_w (f_iw the pair's acceleration of i, u_w the unit vector
  // towards its image), cut to compression and relaxed over t_N (sph.soil.wall_friction_time).
  // The whole tangential reaction of w obeys Coulomb's law: its pair forces' tangential part
  // F_t,w = sum_i m_i (I - P_w) f_iw, which a mirrored wall leaves where the shear stress varies
  // near it, is replaced by R_w, the force that would stop the slip of its neighbours at the
  // next half step (stick), v*_w = sum_i w_i (I - P_w) (v_i + dt (a_i + g)) / sum_i w_i with
  // w_i = W_iw m_i / rho_i, cut to |R_w| <= tan(delta) N_w (slip). The difference R_w - F_t,w
  // is shared out to the neighbours in proportion to w_i, and the damping follows.
  wall_friction_.assign(D * n, 0.0);
  wall_share_.assign(n, 0.0);
  double* T = wall_friction_.data();
  double* share = wall_share_.data();
  const double* wall_img = ps.data(Field::wall_image);
  double* normal_force = ps.data(Field::wall_normal_force);
  // Implicit relaxation over the step: N~ += dt / (t_N + dt) (N - N~); t_N = 0 gives N~ = N.
  const double relax = friction_time_ > 0 ? dt / (friction_time_ + dt) : 1.0;
#pragma omp parallel for schedule(dynamic, 512)
  for (std::size_t w = 0; w < n; ++w) {
    if (kind[w] != Kind::wall) continue;
    if (!image[w]) {
      normal_force[w] = 0;
      continue;
    }
    double u[D], u2 = 0;
    for (int d = 0; d < D; ++d) {
      u[d] = wall_img[D * w + d] - x[D * w + d];
      u2 += u[d] * u[d];
    }
    if (u2 <= 0) continue;
    for (int d = 0; d < D; ++d) u[d] /= std::sqrt(u2);
    double push = 0, tangential[D] = {}, slide[D] = {}, sum_w = 0, sum_w2m = 0, sum_tan = 0;
    for (const std::uint32_t* it = nl.begin(w); it != nl.end(w); ++it) {
      const std::uint32_t i = *it;
      if (kind[i] != Kind::fluid) continue;
      double r2 = 0;
      for (int d = 0; d < D; ++d) {
        const double dx = x[D * i + d] - x[D * w + d];
        r2 += dx * dx;
      }
      const double inv_rho_i2 = 1.0 / (rho[i] * rho[i]);
      double Si[6], Ri[6] = {0, 0, 0, 0, 0, 0};
      for (int c = 0; c < 6; ++c) Si[c] = s[6 * i + c] * inv_rho_i2;
      if (R)
        for (int c = 0; c < 6; ++c) Ri[c] = R[6 * i + c];
      double f[D], trial[D];
      pair_force(i, static_cast<std::uint32_t>(w), Si, Ri, f);
      const double wi = kernel.w(std::sqrt(r2)) * m[i] / rho[i];
      for (int d = 0; d < D; ++d) trial[d] = v[D * i + d] + dt * (acc[D * i + d] + gravity[d]);
      for (int d = 0; d < D; ++d) {
        double pf = 0, pv = 0;
        for (int b = 0; b < D; ++b) {
          pf += normal_projector_ab(mirror, w, d, b) * f[b];
          pv += normal_projector_ab(mirror, w, d, b) * trial[b];
        }
        push += m[i] * pf * u[d];
        tangential[d] += m[i] * (f[d] - pf);
        slide[d] += wi * (trial[d] - pv);
      }
      sum_w += wi;
      sum_w2m += wi * wi / m[i];
      sum_tan += wi * table[material[i]].tan_delta;
    }
    normal_force[w] += relax * (std::max(push, 0.0) - normal_force[w]);
    if (sum_w <= 0) continue;
    // A force R shared out by w_i changes the mean slip by R dt sum_i w_i^2 / m_i / S^2.
    const double stop = dt > 0 ? sum_w * sum_w / (dt * sum_w2m) : 0.0;
    double stick[D], stick2 = 0;
    for (int d = 0; d < D; ++d) {
      stick[d] = tangential[d] - stop * slide[d] / sum_w;
      stick2 += stick[d] * stick[d];
    }
    const double limit = sum_tan / sum_w * normal_force[w], stick_norm = std::sqrt(stick2);
    const double scale = stick_norm > limit ? limit / stick_norm : 1.0;
    for (int d = 0; d < D; ++d) T[D * w + d] = scale * stick[d] - tangential[d];
    share[w] = sum_w;
  }
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) continue;
    double a[D];
    for (int d = 0; d < D; ++d) a[d] = acc[D * i + d];
    const double vi = m[i] / rho[i];
    for (const std::uint32_t* it = nl.begin(i); it != nl.end(i); ++it) {
      const std::uint32_t w = *it;
      if (kind[w] != Kind::wall || share[w] <= 0) continue;
      double r2 = 0;
      for (int d = 0; d < D; ++d) {
        const double dx = x[D * i + d] - x[D * w + d];
        r2 += dx * dx;
      }
      const double part = kernel.w(std::sqrt(r2)) * vi / (share[w] * m[i]);
      for (int d = 0; d < D; ++d) a[d] += part * T[D * w + d];
    }
    damp(i, a);
    for (int d = 0; d < D; ++d) acc[D * i + d] = a[d];
  }
}

void SoilModule::interact(ParticleSet& ps, const NeighbourList& nl) {
  if (surface_pressure_ > 0) compute_surcharge(ps, nl);
  with_kernel(env_, [&](const auto& k) { momentum_with(ps, nl, k); });
  geometry_fresh_ = false;
}

}  // namespace geohazard::sph

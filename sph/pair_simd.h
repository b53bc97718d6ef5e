#pragma once
/// AVX2 building blocks of the 2D pair loops: a particle's neighbours four at a time.
///
/// The compiler's own vectorisation of a pair loop gathers every field of every neighbour with
/// one scalar load per lane, after moving each index from a vector register to an integer one,
/// and runs the last n mod 8 neighbours through a scalar remainder loop. Here the indices are
/// read as integers once per group, a 2D vector field (position, velocity) comes in with one
/// 16-byte load per neighbour and two unpacks, and the last group of a list is filled up with
/// the particle itself, whose pair terms vanish (x_ii = 0, v_ii = 0), so there is no remainder
/// loop. Lane l of a group is the neighbour list[k + l]; sums over a list are taken lane-wise
/// and added up in one fixed order at the end, so results do not depend on the thread count.

#if defined(__AVX2__)
#include <immintrin.h>

#include <cstddef>
#include <cstdint>

#include "sph/particles.h"

namespace geohazard::sph::simd {

/// The four indices of group k of a list of n entries (k < n), filled up with self past n.
struct Group {
  Group() = default;
  Group(const std::uint32_t* list, std::size_t k, std::size_t n, std::uint32_t self) {
    for (int l = 0; l < 4; ++l) j[l] = k + l < n ? list[k + l] : self;
  }
  std::uint32_t j[4];
};

/// Calls body(j) on each group of four indices of the list of n entries of particle self.
/// The body has one call site, so that the compiler inlines it.
template <class Body>
inline void for_groups(const std::uint32_t* list, std::size_t n, std::size_t self, Body&& body) {
  Group last;
  for (std::size_t k = 0; k < n; k += 4) {
    const std::uint32_t* j = list + k;
    if (k + 4 > n) {
      last = Group(list, k, n, static_cast<std::uint32_t>(self));
      j = last.j;
    }
    body(j);
  }
}

inline __m256d broadcast(double a) { return _mm256_set1_pd(a); }

/// Components 0 and 1 of the 2D vector field a (two doubles per particle) at four particles.
inline void gather2(const double* a, const std::uint32_t* j, __m256d& c0, __m256d& c1) {
  const __m256d p02 = _mm256_insertf128_pd(
      _mm256_castpd128_pd256(_mm_loadu_pd(a + 2 * std::size_t(j[0]))),
      _mm_loadu_pd(a + 2 * std::size_t(j[2])), 1);
  const __m256d p13 = _mm256_insertf128_pd(
      _mm256_castpd128_pd256(_mm_loadu_pd(a + 2 * std::size_t(j[1]))),
      _mm_loadu_pd(a + 2 * std::size_t(j[3])), 1);
  c0 = _mm256_unpacklo_pd(p02, p13);  // a_0 of j0, j1 | j2, j3
  c1 = _mm256_unpackhi_pd(p02, p13);  // a_1 of j0, j1 | j2, j3
}

/// The geometry of a group seen from the particle at (xi0, xi1): x_ij = x_i - x_j, |x_ij|^2, and
/// the neighbours' velocities v_j (from the 2D field v).
struct Pairs {
  __m256d dx0, dx1, r2, vj0, vj1;
};
inline Pairs pairs(const double* x, const double* v, const std::uint32_t* j, __m256d xi0,
                   __m256d xi1) {
  Pairs p;
  __m256d xj0, xj1;
  gather2(x, j, xj0, xj1);
  gather2(v, j, p.vj0, p.vj1);
  p.dx0 = xi0 - xj0;
  p.dx1 = xi1 - xj1;
  p.r2 = p.dx0 * p.dx0 + p.dx1 * p.dx1;
  return p;
}

/// The scalar field a at four particles.
inline __m256d gather(const double* a, const std::uint32_t* j) {
  return _mm256_setr_pd(a[j[0]], a[j[1]], a[j[2]], a[j[3]]);
}

/// Component c of a field with `stride` components per particle, at four particles.
inline __m256d gather(const double* a, std::size_t stride, std::size_t c, const std::uint32_t* j) {
  return _mm256_setr_pd(a[stride * j[0] + c], a[stride * j[1] + c], a[stride * j[2] + c],
                        a[stride * j[3] + c]);
}

/// The four components of a record field (four doubles per particle) at four particles: one
/// 32-byte load per particle and a 4x4 transpose. c[k] holds component k of j[0..3].
inline void gather4(const double* a, const std::uint32_t* j, __m256d c[4]) {
  const __m256d r0 = _mm256_loadu_pd(a + 4 * std::size_t(j[0]));
  const __m256d r1 = _mm256_loadu_pd(a + 4 * std::size_t(j[1]));
  const __m256d r2 = _mm256_loadu_pd(a + 4 * std::size_t(j[2]));
  const __m256d r3 = _mm256_loadu_pd(a + 4 * std::size_t(j[3]));
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1);  // a0 a1 | c0 c1
  const __m256d t1 = _mm256_unpackhi_pd(r0, r1);  // b0 b1 | d0 d1
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3);  // a2 a3 | c2 c3
  const __m256d t3 = _mm256_unpackhi_pd(r2, r3);  // b2 b3 | d2 d3
  c[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
  c[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
  c[2] = _mm256_permute2f128_pd(t0, t2, 0x31);
  c[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
}

/// 1 where the particle is fluid, 0 elsewhere.
inline __m256d fluid(const std::int32_t* kind, const std::uint32_t* j) {
  const __m128i k = _mm_setr_epi32(kind[j[0]], kind[j[1]], kind[j[2]], kind[j[3]]);
  const __m128i is_fluid = _mm_cmpeq_epi32(k, _mm_set1_epi32(Kind::fluid));
  return _mm256_and_pd(_mm256_castsi256_pd(_mm256_cvtepi32_epi64(is_fluid)), broadcast(1.0));
}

/// (l0 + l2) + (l1 + l3).
inline double sum(__m256d v) {
  const __m128d s = _mm_add_pd(_mm256_castpd256_pd128(v), _mm256_extractf128_pd(v, 1));
  return _mm_cvtsd_f64(_mm_add_sd(s, _mm_unpackhi_pd(s, s)));
}

inline double max(__m256d v) {
  const __m128d s = _mm_max_pd(_mm256_castpd256_pd128(v), _mm256_extractf128_pd(v, 1));
  return _mm_cvtsd_f64(_mm_max_sd(s, _mm_unpackhi_pd(s, s)));
}

}  // namespace geohazard::sph::simd
#endif

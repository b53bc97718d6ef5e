#pragma once
/// The material law and geometry of the transport module's flow (sph/transport_flow.cc,
/// sph/transport_unsaturated.cc): heights along the scene's gravity, the buoyancy and the
/// conductivity of the water at a concentration.
#include <cmath>
#include <cstddef>

#include "sph/module.h"
#include "sph/particles.h"
#include "sph/wall_boxes.h"

namespace geohazard::sph {

struct FlowLaw {
  double up[2];  ///< the upward unit vector: z = x . up
  double beta;   ///< rho_s / rho_0 - 1
  double K0, mu0, mus;
  FlowLaw(const Environment& env, double rho_ratio, double k0, double m0, double ms)
      : beta(rho_ratio - 1), K0(k0), mu0(m0), mus(ms) {
    const double g = std::hypot(env.gravity[0], env.gravity[1]);
    up[0] = g > 0 ? -env.gravity[0] / g : 0.0;
    up[1] = g > 0 ? -env.gravity[1] / g : 1.0;
  }
  double z(const double* p) const { return p[0] * up[0] + p[1] * up[1]; }
  double rho_r(double c) const { return beta * c; }
  double kappa(double c) const { return K0 * mu0 / (mu0 + (mus - mu0) * c); }
  /// z of wall particle j's surface point, midway between it and its image.
  double surface_z(const double* x, const double* image, std::size_t j) const {
    const double b[2] = {0.5 * (x[2 * j] + image[2 * j]), 0.5 * (x[2 * j + 1] + image[2 * j + 1])};
    return z(b);
  }
  /// The head on the surface (at height zs) of a wall in a head or sea box.
  double surface_head(const WallBox& box, double zs) const {
    return box.word == "head" ? box.value : zs + (beta + 1) * (box.value - zs);
  }
};

/// The particle data the flow reads, with its law.
struct FlowFields {
  const double* x;      ///< positions [m]
  const double* image;  ///< the walls' images [m]
  const double* c;      ///< concentrations [-]
  FlowLaw law;
  FlowFields(const ParticleSet& ps, const FlowLaw& l)
      : x(ps.data(Field::position)),
        image(ps.data(Field::wall_image)),
        c(ps.data(Field::concentration)),
        law(l) {}
  /// z of particle i, and of wall particle j's image.
  double z(std::size_t i) const { return law.z(&x[2 * i]); }
  double image_z(std::size_t j) const { return law.z(&image[2 * j]); }
  /// z of wall particle j's surface point.
  double surface_z(std::size_t j) const { return law.surface_z(x, image, j); }
};

}  // namespace geohazard::sph

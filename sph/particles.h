#pragma once
/// Structure-of-arrays particle storage. Position, velocity, mass, density, kind, material and id
/// always exist; every other field is allocated only when a module of the scene requires it, so a
/// water scene carries no stress tensor.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace geohazard::sph {

/// Every particle field the SPH stage knows. Vector fields have `dim` components, tensors six
/// (xx, yy, zz, xy, yz, xz: full 3D symmetric, so plane strain keeps sigma_zz).
enum class Field : int {
  position,        ///< x [m]
  velocity,        ///< v [m/s]
  mass,            ///< m [kg] (2D: per metre of thickness, kg/m)
  density,         ///< rho [kg/m3]
  pressure,        ///< p [Pa]
  acceleration,    ///< dv/dt [m/s2], rate of the last force evaluation
  density_rate,    ///< drho/dt [kg/m3/s], rate of the last configuration pass
  wall_velocity,   ///< velocity a wall particle lends its fluid neighbours (no-slip water walls:
                   ///< the extrapolated fluid velocity mirrored; free-slip soil walls: the
                   ///< soil velocity at the wall image, reflected) [m/s]
  stress,          ///< effective stress sigma' [Pa], tension positive, 6 components
  plastic_strain,  ///< accumulated deviatoric plastic strain eps_p [-]
  volumetric_plastic_strain,  ///< accumulated volumetric plastic strain eps_p,v [-]
  separation_strain,          ///< open volumetric strain of the soil skeleton from tension and apex
                              ///< returns, closed first by a later compression [-]
  velocity_gradient,  ///< dv_a/dx_b [1/s], 9 components row-major, of the last configuration pass
  kernel_correction,  ///< kernel-gradient correction matrix L_i [-], 9 components row-major
  artificial_stress,  ///< artificial stress R_i [m2/s2] (Gray et al. 2001), 6 components
  wall_mirror,        ///< the orthogonal reflection M a wall particle's image is taken with, 6
                      ///< components (symmetric): diag(+-1) behind tank faces, I - 2 n n^T behind a
                      ///< wall line, -I behind a corner [-]
  wall_image,         ///< mirror image of a wall particle in the wall behind which it lies [m]
  initial_position,   ///< where the particle was at t = 0 [m], for the runout (sph/runout.h)
  pore_pressure,      ///< pore pressure u carried by a soil particle [Pa], compression positive
                      ///< (then Field::stress is the total stress sigma' - u I)
  concentration,      ///< solute concentration c relative to the scene's reference c_0 [-]
  darcy_flux,         ///< Darcy flux q of the pore water through a fixed porous medium [m/s]
  head,               ///< freshwater head h = p / (rho_0 g) + z of that water [m]
  wall_normal_force,  ///< normal force of a friction wall particle on its soil neighbours that its
                      ///< friction takes, relaxed with sph.soil.wall_friction_time [N/m in 2D, N]
  water_content,      ///< volumetric water content theta of a fixed unsaturated medium [-]
  saturation,         ///< degree of saturation S of that medium's pores [-]
  count
};

/// Particle kinds: what a particle is, independent of its material.
enum Kind : std::int32_t { fluid = 0, wall = 1, removed = -1 };

struct FieldInfo {
  const char* name;   ///< output name, without unit
  const char* unit;   ///< SI unit
  int components;     ///< 0: dim components; otherwise the fixed count
  bool checkpointed;  ///< part of the state that a restart needs
  bool sorted;        ///< permuted with the particles on a cell re-sort (rates are not: they are
                      ///< rewritten before they are next read)
};

const FieldInfo& field_info(Field f);
/// Field by output name ("pressure"); Field::count when unknown.
Field field_by_name(const std::string& name);

class ParticleSet {
 public:
  explicit ParticleSet(int dim = 2);

  int dim() const { return dim_; }
  std::size_t size() const { return n_; }
  /// Particles in [0, n_active()) take part in the computation; removed ones sort behind them.
  std::size_t n_active() const { return n_active_; }
  void set_n_active(std::size_t n) { n_active_ = n; }

  /// Allocates a field (zero-filled) if it is not there yet.
  void require(Field f);
  bool has(Field f) const { return allocated_[static_cast<int>(f)]; }
  int components(Field f) const;
  double* data(Field f) { return real_[static_cast<int>(f)].data(); }
  const double* data(Field f) const { return real_[static_cast<int>(f)].data(); }
  std::vector<double>& vector(Field f) { return real_[static_cast<int>(f)]; }
  const std::vector<double>& vector(Field f) const { return real_[static_cast<int>(f)]; }

  std::int32_t* kind() { return kind_.data(); }
  const std::int32_t* kind() const { return kind_.data(); }
  std::int32_t* material() { return material_.data(); }
  const std::int32_t* material() const { return material_.data(); }
  std::int32_t* id() { return id_.data(); }
  const std::int32_t* id() const { return id_.data(); }
  std::vector<std::int32_t>& kind_vector() { return kind_; }
  std::vector<std::int32_t>& material_vector() { return material_; }
  std::vector<std::int32_t>& id_vector() { return id_; }
  const std::vector<std::int32_t>& kind_vector() const { return kind_; }
  const std::vector<std::int32_t>& material_vector() const { return material_; }
  const std::vector<std::int32_t>& id_vector() const { return id_; }

  /// Resizes every allocated field to n particles (new entries zero).
  void resize(std::size_t n);
  /// Appends one particle at x (dim values) and returns its index; other fields zero.
  std::size_t add(const double* x, std::int32_t kind, std::int32_t material, double mass,
                  double density);
  /// Reorders the sorted fields so that new index k holds old particle order[k].
  void permute(const std::vector<std::uint32_t>& order);
  /// The allocated fields, in declaration order.
  std::vector<Field> allocated_fields() const;
  /// Bytes held by the particle arrays (for the memory-per-particle figure).
  std::size_t bytes() const;

 private:
  int dim_;
  std::size_t n_ = 0, n_active_ = 0;
  std::array<std::vector<double>, static_cast<int>(Field::count)> real_;
  std::array<bool, static_cast<int>(Field::count)> allocated_{};
  std::vector<std::int32_t> kind_, material_, id_;
  std::vector<double> scratch_;
  std::vector<std::int32_t> scratch_int_;
};

}  // namespace geohazard::sph

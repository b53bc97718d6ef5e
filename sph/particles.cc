#include "sph/particles.h"

#include <algorithm>
#include <stdexcept>

namespace geohazard::sph {

namespace {
constexpr std::array<FieldInfo, static_cast<int>(Field::count)> g_fields = {{
    {"position", "m", 0, true, true},
    {"velocity", "m/s", 0, true, true},
    {"mass", "kg", 1, true, true},
    {"density", "kg/m3", 1, true, true},
    {"pressure", "Pa", 1, false, true},
    {"acceleration", "m/s2", 0, true, false},
    {"density_rate", "kg/m3/s", 1, false, false},
    {"wall_velocity", "m/s", 0, false, false},
    {"stress", "Pa", 6, true, true},
    {"plastic_strain", "-", 1, true, true},
    {"volumetric_plastic_strain", "-", 1, true, true},
    {"separation_strain", "-", 1, true, true},
    {"velocity_gradient", "1/s", 9, false, false},
    {"kernel_correction", "-", 9, false, false},
    {"artificial_stress", "m2/s2", 6, false, false},
    {"wall_mirror", "-", 6, true, true},
    {"wall_image", "m", 0, true, true},
    {"initial_position", "m", 0, true, true},
    {"pore_pressure", "Pa", 1, true, true},
    {"concentration", "-", 1, true, true},
    {"darcy_flux", "m/s", 0, true, true},
    {"head", "m", 1, true, true},
    {"wall_normal_force", "N", 1, true, true},
    {"water_content", "-", 1, true, true},
    {"saturation", "-", 1, false, true},
}};
}  // namespace

const FieldInfo& field_info(Field f) { return g_fields[static_cast<int>(f)]; }

Field field_by_name(const std::string& name) {
  for (int f = 0; f < static_cast<int>(Field::count); ++f)
    if (name == g_fields[f].name) return static_cast<Field>(f);
  return Field::count;
}

ParticleSet::ParticleSet(int dim) : dim_(dim) {
  if (dim != 2 && dim != 3) throw std::invalid_argument("ParticleSet: dim must be 2 or 3");
  for (Field f : {Field::position, Field::velocity, Field::mass, Field::density}) require(f);
}

int ParticleSet::components(Field f) const {
  const int c = field_info(f).components;
  return c == 0 ? dim_ : c;
}

void ParticleSet::require(Field f) {
  const int k = static_cast<int>(f);
  if (allocated_[k]) return;
  allocated_[k] = true;
  real_[k].assign(n_ * components(f), 0.0);
}

void ParticleSet::resize(std::size_t n) {
  for (int k = 0; k < static_cast<int>(Field::count); ++k)
    if (allocated_[k]) real_[k].resize(n * components(static_cast<Field>(k)), 0.0);
  kind_.resize(n, Kind::fluid);
  material_.resize(n, 0);
  id_.resize(n, 0);
  n_ = n;
  n_active_ = std::min(n_active_, n);
}

std::size_t ParticleSet::add(const double* x, std::int32_t kind, std::int32_t material,
                             double mass, double density) {
  const std::size_t i = n_;
  resize(n_ + 1);
  for (int d = 0; d < dim_; ++d) data(Field::position)[dim_ * i + d] = x[d];
  data(Field::mass)[i] = mass;
  data(Field::density)[i] = density;
  kind_[i] = kind;
  material_[i] = material;
  id_[i] = static_cast<std::int32_t>(i);
  n_active_ = n_;
  return i;
}

void ParticleSet::permute(const std::vector<std::uint32_t>& order) {
  const std::size_t n = order.size();
  for (int k = 0; k < static_cast<int>(Field::count); ++k) {
    if (!allocated_[k] || !g_fields[k].sorted) continue;
    const int nc = components(static_cast<Field>(k));
    scratch_.resize(n * nc);
    const double* src = real_[k].data();
    double* dst = scratch_.data();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < nc; ++c) dst[i * nc + c] = src[order[i] * nc + c];
    real_[k].swap(scratch_);
  }
  for (auto* v : {&kind_, &material_, &id_}) {
    scratch_int_.resize(n);
    const std::int32_t* src = v->data();
    std::int32_t* dst = scratch_int_.data();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) dst[i] = src[order[i]];
    v->swap(scratch_int_);
  }
}

std::vector<Field> ParticleSet::allocated_fields() const {
  std::vector<Field> out;
  for (int k = 0; k < static_cast<int>(Field::count); ++k)
    if (allocated_[k]) out.push_back(static_cast<Field>(k));
  return out;
}

std::size_t ParticleSet::bytes() const {
  std::size_t b = 0;
  for (int k = 0; k < static_cast<int>(Field::count); ++k) b += real_[k].capacity() * sizeof(double);
  b += (kind_.capacity() + material_.capacity() + id_.capacity()) * sizeof(std::int32_t);
  b += scratch_.capacity() * sizeof(double) + scratch_int_.capacity() * sizeof(std::int32_t);
  return b;
}

}  // namespace geohazard::sph

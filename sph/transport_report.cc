// The transport module's report, summary.csv columns and memory (sph/transport.h).
#include <cmath>
#include <limits>
#include <sstream>

#include "sph/transport.h"

namespace geohazard::sph {

std::size_t TransportModule::bytes() const {
  return sizeof(double) *
             (disperse_.size() + advect_.size() + grad_.size() + rel_.size() +
              inverse_moment_.size() + storage_.size() + image_weight_.size() + mirror_.size() +
              c0_.size() + c1_.size() + rate_.size() + gradient_.size() + cD_.size() + cA_.size() +
              wall_c_.size() + image_c_.size() + store_diag_.size() + store_rhs_.size() +
              factored_store_.size() + kr_.size() + storage_start_.size() + store_a_.size() +
              store_b_.size() + file_c_.size()) +
         sizeof(std::uint32_t) *
             (first_.size() + other_.size() + image_first_.size() + image_other_.size()) +
         sizeof(double) * (conduct_.size() + carry_.size() + isotropic_.size() + volume_.size() +
                           head_.size() + source_.size() + source_c_.size()) +
         sizeof(std::int32_t) * (wall_box_.size() + head_box_.size() + pair_box_.size()) +
         crosses_.size();
}

nlohmann::json TransportModule::report() const {
  // A box's value, or its time series as [t, value] points.
  auto value = [](const WallBox& w) {
    return w.series.empty() ? nlohmann::json(w.value) : nlohmann::json(w.series);
  };
  nlohmann::json boxes = nlohmann::json::array();
  for (const WallBox& b : wall_boxes_)
    boxes.push_back({{"box", {b.lo[0], b.lo[1], b.hi[0], b.hi[1]}},
                     {"kind", b.word},
                     {"concentration", value(b)}});
  nlohmann::json r = {
      {"model",
       "advection-dispersion with linear sorption and first-order decay in a fixed "
       "porous medium"},
      {"porosity n", n_},
      {"longitudinal dispersivity alpha_L [m]", alpha_L_},
      {"transverse dispersivity alpha_T [m]", alpha_T_},
      {"molecular diffusion D* [m2/s]", D_star_},
      {"retardation R_d", retardation_},
      {"decay rate lambda [1/s]", lambda_},
      {"flow", flow_ == Flow::darcy ? "darcy" : "uniform"},
      {"boundaries", boxes},
      {"dispersion weight",
       "positive affine-mapped weight with a lattice-fitted quadratic "
       "factor (sph/dispersion_weight.h)"},
      {"dispersion weight: smallest eigenvalue of Q", weight_.smallest_eigenvalue()},
      {"pairs with D_L / D_T above 100 (clamped)", clamped_pairs_},
      {"sub-steps per step (last, most)", {last_substeps_, most_substeps_}},
      {"solute balance",
       {{"in", balance_.in},
        {"out", balance_.out},
        {"decayed", balance_.decayed},
        {"exchanged with impermeable walls", balance_.walls}}}};
  if (flow_ == Flow::uniform) {
    r["darcy flux q [m/s]"] = {q_uniform_[0], q_uniform_[1]};
  } else {
    nlohmann::json heads = nlohmann::json::array();
    for (const auto& b : head_boxes_)
      heads.push_back({{"box", {b.lo[0], b.lo[1], b.hi[0], b.hi[1]}}, {b.word, value(b)}});
    r["hydraulic conductivity K_0 [m/s]"] = K0_;
    r["specific storage S_s [1/m]"] = Ss_;
    r["density rho_0, rho_s [kg/m3]"] = {rho_f_, rho_s_};
    r["viscosity mu_0, mu_s [Pa s]"] = {mu0_, mu_s_};
    r["heads"] = heads;
    r["flow solves, factorizations"] = {flow_solves_, factorizations_};
    if (unsaturated_) {
      const materials::Retention& k = retention_;
      r["retention"] = {
          {"law", k.law == materials::RetentionLaw::gardner ? "gardner" : "van_genuchten"},
          {"g_a [1/m]", k.g_a},
          {"g_n", k.g_n},
          {"g_l", k.g_l},
          {"residual saturation", k.s_res},
          {"k_rel_min", k.k_rel_min}};
      r["Picard iterations (last, most)"] = {last_picard_, most_picard_};
      r["hydraulic sub-steps per step (most)"] = most_flow_substeps_;
      r["water balance"] = {{"in", water_balance_.in},
                            {"out", water_balance_.out},
                            {"exchanged with impermeable walls", water_balance_.walls}};
    }
  }
  return r;
}

std::vector<std::string> TransportModule::summary_columns() const {
  std::ostringstream cp;
  cp << plume_c_;
  const std::string at = " (c >= " + cp.str() + ")";
  return {"solute in the medium / c_0 [m3/m]", "plume area" + at + " [m2]",
          "plume x min" + at + " [m]",         "plume x max" + at + " [m]",
          "plume y min" + at + " [m]",         "plume y max" + at + " [m]"};
}

void TransportModule::summary_values(const ParticleSet& ps, std::vector<double>& row) const {
  const std::size_t n = ps.n_active();
  const std::int32_t* kind = ps.kind();
  const double* x = ps.data(Field::position);
  const double* c = ps.data(Field::concentration);
  const double* m = ps.data(Field::mass);
  const double* rho = ps.data(Field::density);
  const double* theta = unsaturated_ ? ps.data(Field::water_content) : nullptr;
  // Serial sums in particle order: the figures do not depend on the thread count.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double solute = 0, area = 0, lo[2] = {nan, nan}, hi[2] = {nan, nan};
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) continue;
    const double V = m[i] / rho[i];
    solute += V * (theta ? theta[i] + rho_b_ * K_d_ : n_ * retardation_) * c[i];
    if (!(c[i] >= plume_c_)) continue;
    area += V;
    for (int d = 0; d < 2; ++d) {
      lo[d] = std::isnan(lo[d]) ? x[2 * i + d] : std::min(lo[d], x[2 * i + d]);
      hi[d] = std::isnan(hi[d]) ? x[2 * i + d] : std::max(hi[d], x[2 * i + d]);
    }
  }
  row.insert(row.end(), {solute, area, lo[0], hi[0], lo[1], hi[1]});
}

}  // namespace geohazard::sph

// The scene keys of a retention law (sph/retention_keys.h).
#include "sph/retention_keys.h"

#include "core/error.h"

namespace geohazard::sph {

void declare_retention(core::ParameterSchema& s, const std::string& section,
                       const std::string& use) {
  s.add_selection(section, "retention", "none", "none|van_genuchten|gardner", use);
  s.add_real(section, "g_a", 1, 1e-6, 1e6, "1/m",
             "retention: van Genuchten's (PLAXIS) g_a, the inverse of the air-entry head, or "
             "Gardner's alpha");
  s.add_real(section, "g_n", 2, 1, 20, "-",
             "retention: van Genuchten's pore-size distribution exponent g_n (> 1)");
  s.add_real(section, "g_l", 0.5, -10, 10, "-",
             "retention: van Genuchten-Mualem pore connectivity g_l");
  s.add_real(section, "residual_saturation", 0, 0, 0.99, "-",
             "retention: residual saturation S_res (S = S_res + (1 - S_res) S_e)");
  s.add_real(section, "k_rel_min", 1e-4, 1e-12, 1, "-",
             "retention: the least relative conductivity k_rel (a dry soil still conducts)");
}

bool read_retention(const core::Parameters& prm, const std::string& sec,
                    materials::Retention& law) {
  const std::string retention = prm.text(sec + ".retention");
  if (retention == "none") return false;
  law.law = retention == "gardner" ? materials::RetentionLaw::gardner
                                   : materials::RetentionLaw::van_genuchten;
  law.g_a = prm.real(sec + ".g_a");
  law.g_n = prm.real(sec + ".g_n");
  law.g_l = prm.real(sec + ".g_l");
  law.s_res = prm.real(sec + ".residual_saturation");
  law.k_rel_min = prm.real(sec + ".k_rel_min");
  if (law.law == materials::RetentionLaw::van_genuchten && law.g_n <= 1)
    throw core::InputError(prm.source_file(), sec + ".g_n",
                           "van Genuchten's n must exceed 1 (the retention curve needs (n - 1) / n "
                           "> 0)");
  return true;
}

}  // namespace geohazard::sph

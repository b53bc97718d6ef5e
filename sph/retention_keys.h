#pragma once
/// The scene keys of a retention law (materials/retention.h), shared by every module whose pore
/// water may be unsaturated (the soil's materials, the transport's medium): `retention`
/// (none | van_genuchten | gardner), g_a, g_n, g_l, residual_saturation and k_rel_min.
#include <string>

#include "core/parameters.h"
#include "materials/retention.h"

namespace geohazard::sph {

/// Declares the keys in section; use is the `retention` key's description (what the law does
/// in that module).
void declare_retention(core::ParameterSchema& schema, const std::string& section,
                       const std::string& use);
/// The law of section's keys; false (and law untouched) with retention = none. Throws
/// InputError for a van Genuchten g_n of 1 or less.
bool read_retention(const core::Parameters& prm, const std::string& section,
                    materials::Retention& law);

}  // namespace geohazard::sph

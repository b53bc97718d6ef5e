#include "pipelines/hand_off.h"

#include <filesystem>

#include "core/error.h"
#include "core/hash.h"
#include "core/hdf5_file.h"

namespace geohazard::pipelines {

nlohmann::ordered_json state_keys(const core::Parameters& prm, const std::string& stage,
                                  const std::string& mesh_file) {
  const auto under = [](const std::string& path, const char* section) {
    const std::string s = std::string(section) + ".";
    return path.compare(0, s.size(), s) == 0;
  };
  nlohmann::ordered_json keys;
  for (const auto& [path, value] : prm.values())
    if (under(path, "fem")) keys[path] = value;
  keys["fem.mesh sha256"] = core::sha256_file(mesh_file);
  if (stage == "fem") return keys;
  for (const auto& [path, value] : prm.values())
    if (under(path, "coupling")) keys[path] = value;
  for (const char* path : {"sph.dimension", "sph.dp", "sph.soil.materials", "geometry.tank"})
    keys[path] = prm.text(path);
  return keys;
}

std::string rerun_state_file(const std::string& output_dir, const std::string& from) {
  return output_dir + (from == "coupling" ? "/fem/fem_state.h5" : "/coupling/particles_t0.h5");
}

void check_rerun_state(const std::string& state_file, const nlohmann::ordered_json& now,
                       const std::string& from) {
  const std::string earlier = from == "coupling" ? "fem" : "coupling";
  const std::string again = from == "coupling" ? "run the scene without --from"
                                               : "rerun with --from coupling or without --from";
  if (!std::filesystem::is_regular_file(state_file))
    throw core::InputError(state_file, "--from " + from,
                           "the saved state of the " + earlier +
                               " stage is not there: " + again);
  const core::Hdf5Reader in(state_file);
  if (!in.has_attribute("scene keys"))
    throw core::InputError(state_file, "--from " + from,
                           "the state holds no record of the scene keys it was made from "
                           "(written by an older geohazard): " + again);
  nlohmann::json saved;
  try {
    saved = nlohmann::json::parse(in.text_attribute("scene keys"));
  } catch (const nlohmann::json::exception&) {
    throw core::InputError(state_file, "scene keys", "the record of the scene keys is broken: " +
                                                         again);
  }
  const auto differs = [&](const std::string& key, const std::string& then,
                           const std::string& value) {
    const std::string what = key == "fem.mesh sha256"
                                 ? "the mesh file's content differs from the one the state was "
                                   "made from (SHA-256 " + then + ", now " + value + ")"
                                 : "is '" + value + "' in the scene, but the state was made with '" +
                                       then + "'";
    throw core::InputError(state_file, key,
                           what + ": the " + earlier + " stage's state no longer matches the "
                           "scene; " + again);
  };
  for (const auto& [key, value] : now.items()) {
    const std::string v = value.get<std::string>();
    if (!saved.contains(key)) differs(key, "(no such key)", v);
    if (!core::same_setting(saved[key].get<std::string>(), v)) differs(key, saved[key].get<std::string>(), v);
  }
  for (const auto& [key, value] : saved.items())
    if (!now.contains(key)) differs(key, value.get<std::string>(), "(no such key)");
}

}  // namespace geohazard::pipelines

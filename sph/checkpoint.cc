#include "sph/checkpoint.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "core/error.h"
#include "core/hdf5_file.h"

namespace geohazard::sph {

namespace {
std::string dataset(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix + "." + name;
}
}  // namespace

void write_checkpoint(const std::string& path, const ParticleSet& ps, const LoopState& loop,
                      const std::string& scene_name) {
  write_checkpoint(path, {{"", &ps}}, loop, scene_name);
}

LoopState read_checkpoint(const std::string& path, ParticleSet& ps) {
  return read_checkpoint(path, {{"", &ps}});
}

void write_checkpoint(const std::string& path,
                      const std::vector<std::pair<std::string, const ParticleSet*>>& bodies,
                      const LoopState& loop, const std::string& scene_name) {
  const ParticleSet& ps = *bodies.front().second;
  core::Hdf5Writer out(path);
  out.attribute("format", std::string("geohazard-sph-checkpoint-1"));
  out.attribute("scene", scene_name);
  out.attribute("dim", static_cast<std::int64_t>(ps.dim()));
  out.attribute("n_particles", static_cast<std::int64_t>(ps.size()));
  out.attribute("n_active", static_cast<std::int64_t>(ps.n_active()));
  out.attribute("time", loop.time);
  out.attribute("step", loop.step);
  out.attribute("dt", loop.dt);
  out.attribute("initial_dt", loop.initial_dt);
  out.attribute("n_visual", loop.n_visual);
  out.attribute("next_visual", loop.next_visual);
  out.attribute("next_summary", loop.next_summary);
  out.attribute("next_probe", loop.next_probe);
  out.attribute("n_removed", loop.n_removed);
  out.attribute("n_put_back", loop.n_put_back);
  for (const auto& [prefix, set] : bodies) {
    if (!prefix.empty()) {
      out.attribute(dataset(prefix, "n_particles"), static_cast<std::int64_t>(set->size()));
      out.attribute(dataset(prefix, "n_active"), static_cast<std::int64_t>(set->n_active()));
    }
    for (Field f : set->allocated_fields())
      if (field_info(f).checkpointed) out.write(dataset(prefix, field_info(f).name), set->vector(f));
    out.write(dataset(prefix, "kind"), set->kind_vector());
    out.write(dataset(prefix, "material"), set->material_vector());
    out.write(dataset(prefix, "id"), set->id_vector());
  }
  out.close();
}

LoopState read_checkpoint(const std::string& path,
                          const std::vector<std::pair<std::string, ParticleSet*>>& bodies) {
  const char* const expected = "geohazard-sph-checkpoint-1";
  core::Hdf5Reader in(path);
  // An HDF5 file of another program lacks the attribute: say what the file is not rather than
  // which attribute is missing.
  std::string format;
  try {
    format = in.text_attribute("format");
  } catch (const core::InputError&) {
    format = "";
  }
  if (format != expected)
    throw core::InputError(path, "", "not a geohazard SPH checkpoint (format attribute '" + format +
                                         "', expected '" + expected + "')");
  const std::int64_t dim = in.int_attribute("dim");
  for (const auto& [prefix, ps] : bodies) {
    if (dim != ps->dim())
      throw core::InputError(path, "dim", "the checkpoint is " + std::to_string(dim) +
                                              "D, the scene " + std::to_string(ps->dim()) + "D");
    if (!prefix.empty() && !in.has(dataset(prefix, "kind")))
      throw core::InputError(path, prefix,
                             "the scene's body '" + prefix + "' is not in the checkpoint");
    const std::size_t n =
        static_cast<std::size_t>(in.int_attribute(dataset(prefix, "n_particles")));
    ps->resize(n);
    for (Field f : ps->allocated_fields()) {
      if (!field_info(f).checkpointed) continue;
      const std::string name = dataset(prefix, field_info(f).name);
      if (!in.has(name))
        throw core::InputError(path, name,
                               "field needed by the scene's modules is not in the checkpoint");
      auto data = in.read_real(name);
      if (data.size() != n * ps->components(f))
        throw core::InputError(path, name, "field has the wrong size");
      ps->vector(f) = std::move(data);
    }
    ps->kind_vector() = in.read_int(dataset(prefix, "kind"));
    ps->material_vector() = in.read_int(dataset(prefix, "material"));
    ps->id_vector() = in.read_int(dataset(prefix, "id"));
    if (ps->kind_vector().size() != n || ps->id_vector().size() != n)
      throw core::InputError(path, dataset(prefix, "kind"),
                             "particle arrays have inconsistent sizes");
    ps->set_n_active(static_cast<std::size_t>(in.int_attribute(dataset(prefix, "n_active"))));
  }
  LoopState loop;
  loop.time = in.real_attribute("time");
  loop.step = in.int_attribute("step");
  loop.dt = in.real_attribute("dt");
  loop.initial_dt = in.real_attribute("initial_dt");
  loop.n_visual = in.int_attribute("n_visual");
  loop.next_visual = in.real_attribute("next_visual");
  loop.next_summary = in.real_attribute("next_summary");
  loop.next_probe = in.real_attribute("next_probe");
  loop.n_removed = in.int_attribute("n_removed");
  // Checkpoints written before the wall guard hold no count.
  loop.n_put_back = in.has_attribute("n_put_back") ? in.int_attribute("n_put_back") : 0;
  return loop;
}

namespace {
/// The step of a file named checkpoint_NNNNNNNN.h5, or -1.
long long checkpoint_step(const std::string& file_name) {
  long long step = -1;
  char tail = 0;
  if (std::sscanf(file_name.c_str(), "checkpoint_%lld.h%c", &step, &tail) != 2 || tail != '5' ||
      file_name.size() != std::string("checkpoint_.h5").size() + 8)
    return -1;
  return step;
}
}  // namespace

std::vector<std::string> earlier_checkpoints(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  const long long step = checkpoint_step(p.filename().string());
  std::vector<std::pair<long long, std::string>> found;
  std::error_code ec;
  if (step >= 0)
    for (const auto& e : fs::directory_iterator(p.has_parent_path() ? p.parent_path() : ".", ec)) {
      const long long s = checkpoint_step(e.path().filename().string());
      if (s >= 0 && s < step) found.emplace_back(s, e.path().string());
    }
  std::sort(found.rbegin(), found.rend());
  std::vector<std::string> out;
  for (auto& f : found) out.push_back(std::move(f.second));
  return out;
}

}  // namespace geohazard::sph

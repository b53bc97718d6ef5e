#include "pipelines/scene.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/clock.h"
#include "core/cpu_check.h"
#include "core/error.h"
#include "core/files.h"
#include "core/hash.h"
#include "core/log.h"
#include "core/progress.h"
#include "coupling/at_rest.h"
#include "coupling/coupling_stage.h"
#include "fem_init/fem_stage.h"
#include "pipelines/hand_off.h"
#include "pipelines/paraview_state.h"
#include "pipelines/plot_script.h"
#include "sph/module.h"
#include "sph/soil.h"
#include "sph/sph_stage.h"

namespace fs = std::filesystem;

namespace geohazard::pipelines {

const char* git_revision();  // generated at build time (cmake/git_revision.cmake)

core::ParameterSchema scene_schema() {
  core::ParameterSchema s;
  s.add_text("scene", "name", "", "name of the scene; empty takes the file name without extension");
  s.add_multiple_selection("scene", "stages", "sph", "fem|coupling|sph",
                           "stages of the scene, in order: fem (initial state), coupling (SPH "
                           "particles seeded in the FEM state, written to coupling/), sph");
  sph::SphStage::declare_parameters(s);
  fem_init::FemStage::declare_parameters(s);
  coupling::CouplingStage::declare_parameters(s);
  return s;
}

Scene::Scene(const std::string& file, const std::vector<std::string>& overrides)
    : prm_(core::read_scene(scene_schema(), file, overrides)) {
  if (prm_.text("scene.name").empty()) prm_.set("scene.name", fs::path(file).stem().string());
  // The name is the folder of the run's output under the output root: one path component.
  if (const std::string name = prm_.text("scene.name");
      name.find_first_of("/\\") != std::string::npos || name == "." || name == "..")
    throw core::InputError(file, "scene.name",
                           "'" + name +
                               "' must be one folder name (no '/' or '\\', not '.' or "
                               "'..'): it names the output folder out/<name>");
  const auto st = stages();
  if (st.empty()) throw core::InputError(file, "scene.stages", "the scene names no stage");
  const auto has = [&](const char* stage) { return std::find(st.begin(), st.end(), stage) != st.end(); };
  const std::vector<std::string> order = {"fem", "coupling", "sph"};
  for (std::size_t k = 1; k < st.size(); ++k)
    if (std::find(order.begin(), order.end(), st[k]) <
        std::find(order.begin(), order.end(), st[k - 1]))
      throw core::InputError(file, "scene.stages", "stages run in the order fem, coupling, sph");
  if (has("coupling") && !has("fem"))
    throw core::InputError(file, "scene.stages",
                           "the coupling stage maps the state of the fem stage: list fem before it");
  if (has("fem") && has("sph") && !has("coupling"))
    throw core::InputError(file, "scene.stages",
                           "fem and sph need the coupling stage between them (scene.stages = "
                           "fem, coupling, sph), which seeds the particles in the FEM state");
  if (has("fem")) fem_ = std::make_unique<fem_init::FemStage>(prm_);
  if (has("coupling")) coupling_ = std::make_unique<coupling::CouplingStage>(prm_);
  if (prm_.real("coupling.at_rest_time") > 0 && !(has("coupling") && has("sph")))
    throw core::InputError(file, "coupling.at_rest_time",
                           "the at-rest check runs the mapped state in SPH: it needs the stages "
                           "fem, coupling, sph");
  if (has("sph") && has("coupling")) {
    // Built after the coupling has written its particle file; the keys are checked now.
    sph_after_coupling_ = true;
    if (!prm_.text("geometry.particle_file").empty())
      throw core::InputError(file, "geometry.particle_file",
                             "with the coupling stage the particles come from its file: leave "
                             "this key empty");
    const auto modules = prm_.list("sph.modules");
    if (std::find(modules.begin(), modules.end(), "soil") == modules.end() ||
        prm_.text("sph.soil.initial_stress") != "file")
      throw core::InputError(file, "sph.soil.initial_stress",
                             "with the coupling stage the soil starts from the mapped stress: set "
                             "sph.modules = soil and sph.soil.initial_stress = file");
    // The particle file fills the first body (sph/bodies.cc); free water beside the mapped soil
    // (a pond, a reservoir) is a water body from the geometry's sources.
    if (modules.front() != "soil")
      throw core::InputError(file, "sph.modules",
                             "with the coupling stage the soil body takes the mapped particles "
                             "and comes first: sph.modules = soil" +
                                 std::string(modules.size() > 1 ? ", ..." : ""));
    sph::SoilModule::check_pore_pressure_keys(prm_);
    carried_laws_ = coupling_->carry_laws(prm_, scene_schema());
  } else if (has("sph")) {
    sph_ = std::make_unique<sph::SphStage>(prm_);
  }
  if (sph_ && fem_init::mpi_size() > 1)
    throw core::InputError(file, "scene.stages", "the sph stage runs on one MPI process only");
  check_overrides(overrides);
}

void Scene::check_overrides(const std::vector<std::string>& overrides) const {
  // A --set of a stage the scene does not run is an error; one of a module it does not hold, or
  // of a section no stage reads, has no effect, which a warning says.
  const auto st = stages();
  for (const auto& o : overrides) {
    const auto parts = core::split_trimmed(o.substr(0, o.find('=')), '\n');
    const std::string path = parts.empty() ? std::string() : parts.front();
    if (uses(path)) continue;
    for (const char* stage : {"fem", "coupling", "sph"}) {
      const std::string prefix = std::string(stage) + ".";
      if (path.compare(0, prefix.size(), prefix) == 0 &&
          std::find(st.begin(), st.end(), stage) == st.end())
        throw core::InputError("--set " + o + ": the scene has no " + stage +
                               " stage (scene.stages = " + prm_.text("scene.stages") + ")");
    }
    core::Log::warning("--set " + o + ": the scene does not use this key (scene.stages = " +
                       prm_.text("scene.stages") + ", sph.modules = " + prm_.text("sph.modules") +
                       "); it has no effect");
  }
}

Scene::~Scene() = default;

std::string Scene::name() const { return prm_.text("scene.name"); }
std::vector<std::string> Scene::stages() const { return prm_.list("scene.stages"); }

std::string Scene::describe() const {
  std::ostringstream out;
  out << "scene " << name() << " (" << prm_.source_file() << ")\n  sections:";
  for (const auto& s : used_sections()) out << ' ' << s;
  out << '\n';
  if (fem_) out << fem_->describe();
  if (coupling_) {
    out << "stage coupling\n  moving:";
    for (const auto& m : prm_.list("coupling.moving")) out << ' ' << m;
    out << "\n  particles: on the lattice of dp = " << prm_.text("sph.dp")
        << " m, written to coupling/particles_t0.h5\n";
  }
  if (sph_after_coupling_) {
    out << "stage sph\n  modules: soil, from the coupling's particles";
    const auto modules = prm_.list("sph.modules");
    for (std::size_t k = 1; k < modules.size(); ++k)
      out << "; " << modules[k] << ", from geometry.fluid and fluid_polygons";
    out << '\n';
  }
  if (sph_) {
    out << "stage sph\n  modules:";
    for (const auto& m : sph_->modules()) out << ' ' << m;
    const auto& ps = sph_->particles();
    std::size_t n_fluid = 0, n_wall = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      n_fluid += ps.kind()[i] == sph::Kind::fluid;
      n_wall += ps.kind()[i] == sph::Kind::wall;
    }
    out << "\n  particles: " << n_fluid << " fluid, " << n_wall << " wall ("
        << sph_->environment().dim << "D, dp = " << sph_->environment().dp << " m)\n  fields:";
    for (const auto& f : sph_->fields()) out << "\n    " << f;
    out << '\n';
  }
  return out.str();
}

bool Scene::uses(const std::string& path) const {
  auto under = [&](const std::string& section) {
    return path.compare(0, section.size() + 1, section + ".") == 0;
  };
  if (under("scene")) return true;
  if (under("fem")) return fem_ != nullptr;
  if (under("coupling")) return coupling_ != nullptr;
  if (!sph_ && !sph_after_coupling_) return false;
  if (!under("sph")) return under("geometry") || under("output") || under("probes");
  const auto registered = core::split_trimmed(sph::module_names(), '|');
  for (const auto& m : registered)
    if (under("sph." + m)) {
      const auto used = prm_.list("sph.modules");
      return std::find(used.begin(), used.end(), m) != used.end();
    }
  return true;
}

std::vector<std::string> Scene::used_sections() const {
  std::vector<std::string> out;
  // In declaration order, then the sections of named materials, which only the values hold.
  const core::ParameterSchema schema = scene_schema();
  for (const auto& e : schema.entries())
    if (uses(e.path()) && std::find(out.begin(), out.end(), e.section) == out.end())
      out.push_back(e.section);
  for (const auto& [path, value] : prm_.values()) {
    const std::string section = path.substr(0, path.rfind('.'));
    if (uses(path) && std::find(out.begin(), out.end(), section) == out.end())
      out.push_back(section);
  }
  return out;
}

namespace {
/// Removes the named entries of an earlier run's output.
void clear_previous_output(const std::string& dir, const std::vector<std::string>& entries) {
  for (const auto& entry : entries) {
    std::error_code ec;
    fs::remove_all(fs::path(dir) / entry, ec);
  }
}

using core::seconds_since;

/// A file of the run in run.json: its path (relative to the output directory when under it)
/// and its SHA-256, as `sha256sum` prints it.
nlohmann::ordered_json file_record(const std::string& path, const std::string& dir) {
  const fs::path rel = fs::path(path).lexically_normal().lexically_relative(fs::path(dir).lexically_normal());
  const bool inside = !rel.empty() && *rel.begin() != "..";
  return {{"file", inside ? rel.string() : path}, {"sha256", core::sha256_file(path)}};
}

/// The record of a stage that a rerun (--from) did not run again: the record of the run.json
/// that wrote its state, when there is one, marked as reused.
nlohmann::ordered_json reused_record(const nlohmann::ordered_json& previous, const std::string& stage,
                                     const std::string& state_file, const std::string& dir) {
  nlohmann::ordered_json r;
  r["status"] = "reused";
  r["state"] = file_record(state_file, dir);
  if (previous.contains("stages") && previous["stages"].contains(stage)) {
    const auto& earlier = previous["stages"][stage];
    // Reused in the last run too: the record of the run that computed it.
    const char* inner = "record of the run that wrote it";
    r[inner] = earlier.value("status", "") == "reused" && earlier.contains(inner) ? earlier[inner]
                                                                                 : earlier;
  }
  return r;
}
}  // namespace

int Scene::check_at_rest(const std::string& dir, nlohmann::ordered_json& record) {
  const double time = prm_.real("coupling.at_rest_time");
  if (time <= 0) return core::exit_ok;
  const coupling::AtRestResult r =
      coupling::check_at_rest(prm_, coupling_->particles(), dir + "/coupling/at_rest", time,
                              prm_.real("coupling.at_rest_damping"));
  const double limit = prm_.real("coupling.at_rest_limit");
  const bool passed = r.stress_drift <= limit;
  nlohmann::ordered_json rest = r.record();
  rest["limit"] = limit;
  rest["passed"] = passed;
  record["at rest"] = rest;
  std::ostringstream m;
  m << "coupling: after " << time << " s at rest the stress drifted by " << 100 * r.stress_drift
    << " % of the local total vertical stress (limit " << 100 * limit << " %) at particle "
    << r.particle << " (" << r.x << ", " << r.y << " m); largest speed " << r.speed_ratio
    << " sqrt(g H), largest displacement " << r.max_displacement << " m; median drift "
    << 100 * r.median_drift << " %";
  if (r.effective_drift > r.stress_drift * (1 + 1e-9))
    m << "; " << 100 * r.effective_drift << " % of the local effective vertical stress";
  if (r.water_speed_ratio > 0) m << "; largest water speed " << r.water_speed_ratio << " sqrt(g H)";
  if (passed) {
    core::Log::info(m.str());
    return core::exit_ok;
  }
  core::Log::warning(m.str());
  if (!prm_.boolean("coupling.require_at_rest")) return core::exit_ok;
  std::cerr << "error: the mapped state is not at rest (coupling.require_at_rest): the runout "
               "does not start\n";
  return core::exit_numerical;
}

int Scene::run(const RunOptions& options) {
  const std::string dir = options.output_dir.empty() ? "out/" + name() : options.output_dir;
  const bool restart = !options.restart_file.empty();
  const std::string& from = options.from;
  if (restart && sph_after_coupling_)
    throw core::InputError(options.restart_file, "--restart",
                           "a scene with the coupling stage cannot be restarted yet (its SPH "
                           "stage starts from the coupling's particle file); --from sph reruns "
                           "the runout from that file");
  if (restart && !sph_)
    throw core::InputError(options.restart_file, "--restart",
                           "a checkpoint continues an SPH run: the scene has no sph stage "
                           "(scene.stages = " +
                               prm_.text("scene.stages") + ")");
  if (restart && !fs::is_regular_file(options.restart_file))
    throw core::InputError(options.restart_file, "--restart", "checkpoint file not found");
  if (!from.empty()) {
    if (from != "coupling" && from != "sph")
      throw core::InputError(prm_.source_file(), "--from",
                             "'" + from + "' is not a stage to rerun from (coupling or sph)");
    if (from == "coupling" ? !coupling_ : !sph_after_coupling_)
      throw core::InputError(prm_.source_file(), "scene.stages",
                             "--from " + from + " reruns the scene from the saved state of the "
                             "stage before it: the scene needs the stages " +
                                 std::string(from == "coupling" ? "fem, coupling" : "fem, coupling, sph"));
    check_rerun_state(rerun_state_file(dir, from),
                      state_keys(prm_, from == "coupling" ? "fem" : "coupling", fem_->mesh_file()),
                      from);
  }
  // What each saved state is made from, written into it for a later --from.
  if (fem_ && from.empty()) fem_->set_state_keys(state_keys(prm_, "fem", fem_->mesh_file()).dump());
  if (coupling_ && from != "sph")
    coupling_->set_state_keys(state_keys(prm_, "coupling", fem_->mesh_file()).dump());
  core::check_output_directory(dir, options.overwrite, restart || !from.empty());
  if (restart && sph_) sph_->restore(options.restart_file);
  if (options.threads > 0) omp_set_num_threads(options.threads);
  // The run.json of the run whose state a rerun starts from: its records of the stages reused.
  nlohmann::ordered_json previous;
  if (!from.empty()) {
    std::ifstream in(dir + "/run.json");
    previous = nlohmann::ordered_json::parse(in, nullptr, false);
    if (previous.is_discarded()) previous = nlohmann::ordered_json::object();
  }
  // MPI runs (fem stage only): every rank has checked the directory before rank 0 creates it.
  const bool root = fem_init::mpi_rank() == 0;
  fem_init::mpi_barrier();
  if (root) {
    core::create_output_directory(dir);
    if (options.overwrite && !restart && from.empty())
      clear_previous_output(dir, {"fem", "coupling", "sph", "state", "run.json",
                                  "paraview_state.py"});
    if (!from.empty()) {
      // The later stages' files of the last run are replaced; the earlier ones are kept.
      const std::vector<std::string> later =
          from == "coupling" ? std::vector<std::string>{"coupling", "sph", "state"}
                             : std::vector<std::string>{"sph", "state"};
      clear_previous_output(dir, later);
      core::Log::info("rerun from the " + from + " stage: " + dir + "/" +
                      (from == "coupling" ? "fem" : "fem and coupling") +
                      " kept, the files of the later stages replaced");
    }
  }
  fem_init::mpi_barrier();
  core::install_interrupt_handlers();

  nlohmann::ordered_json manifest;
  manifest["scene"] = name();
  manifest["scene_file"] = prm_.source_file();
  manifest["git_revision"] = git_revision();
  {
    char features[256];
    core::missing_cpu_features(core::build_cpu_features, 0u, features, sizeof features);
    manifest["instruction set"] = features;  // what the build may use (GEOHAZARD_ARCH)
  }
  manifest["threads"] = omp_get_max_threads();
  manifest["scene_file sha256"] = core::sha256_file(prm_.source_file());
  // The checkpoint read: the one named, or the earlier one a damaged checkpoint gave way to.
  const std::string restart_file = restart && sph_ ? sph_->restored_from() : options.restart_file;
  manifest["restart_from"] = restart_file;
  if (!from.empty()) manifest["rerun from"] = from;
  // Only the sections the scene uses: a water scene lists no FEM or soil keys.
  manifest["parameters"] =
      nlohmann::json::parse(prm_.to_json([this](const std::string& p) { return uses(p); }));
  int status = core::exit_ok;
  const auto t0 = std::chrono::steady_clock::now();
  if (fem_ && !from.empty()) {
    manifest["stages"]["fem"] =
        reused_record(previous, "fem", rerun_state_file(dir, "coupling"), dir);
  } else if (fem_) {
    try {
      const auto t = std::chrono::steady_clock::now();
      nlohmann::ordered_json record = fem_->run(dir);
      record["inputs"] = {file_record(fem_->mesh_file(), dir)};
      if (root) {
        nlohmann::ordered_json outputs = {file_record(dir + "/fem/fem_state.h5", dir), "fem/fem.pvd"};
        for (const char* f : {"fem/factor_of_safety.csv", "fem/phreatic_line.csv"})
          if (fs::exists(fs::path(dir) / f)) outputs.push_back(f);
        record["outputs"] = outputs;
      }
      record["wall time [s]"] = seconds_since(t);
      manifest["stages"]["fem"] = record;
    } catch (const core::NumericalError& e) {
      manifest["stages"]["fem"] = {{"status", "numerical failure"}, {"diagnostic", e.what()}};
      status = core::exit_numerical;
      core::Log::warning(e.what());
    } catch (const core::Interrupted& e) {
      manifest["stages"]["fem"] = {{"status", "interrupted"}, {"diagnostic", e.what()}};
      status = 128 + core::interrupt_signal();
      core::Log::warning(e.what());
    }
  }
  if (coupling_ && status == core::exit_ok) {
    const auto t = std::chrono::steady_clock::now();
    for (const auto& line : carried_laws_) core::Log::info(line);
    if (from == "sph") {
      coupling_->restore(dir);
      manifest["stages"]["coupling"] =
          reused_record(previous, "coupling", rerun_state_file(dir, "sph"), dir);
      core::Log::info("coupling: the mapped particles and the record of their at-rest check are "
                      "the last run's (--from sph)");
    } else {
      nlohmann::ordered_json& record = manifest["stages"]["coupling"];
      record = coupling_->run(dir);
      record["inputs"] = {file_record(dir + "/fem/fem_state.h5", dir)};
      record["outputs"] = {file_record(coupling::CouplingStage::particle_file(dir), dir),
                           "coupling/particles_t0.vtp", "coupling/ground.csv"};
    }
    if (sph_after_coupling_) {
      prm_.set("geometry.particle_file", coupling::CouplingStage::particle_file(dir));
      if (coupling_->trigger_strength_factor() > 0) {
        std::ostringstream f;
        f.precision(17);
        f << coupling_->trigger_strength_factor();
        prm_.set("sph.soil.strength_factor", f.str());
      }
      const std::string ground = coupling_->wall_lines();
      if (!ground.empty()) {
        const std::string& given = prm_.text("geometry.wall_lines");
        prm_.set("geometry.wall_lines", given.empty() ? ground : given + "; " + ground);
      }
      if (from != "sph") status = check_at_rest(dir, manifest["stages"]["coupling"]);
      if (core::interrupt_requested()) status = 128 + core::interrupt_signal();
    }
    if (from != "sph") manifest["stages"]["coupling"]["wall time [s]"] = seconds_since(t);
  }
  if (sph_after_coupling_ && status == core::exit_ok) sph_ = std::make_unique<sph::SphStage>(prm_);
  std::string runout_line;
  if (sph_ && status == core::exit_ok) {
    sph_->set_progress(options.progress);
    nlohmann::ordered_json stage;
    const auto t = std::chrono::steady_clock::now();
    nlohmann::ordered_json inputs = nlohmann::ordered_json::array();
    if (!prm_.text("geometry.particle_file").empty())
      inputs.push_back(file_record(prm_.text("geometry.particle_file"), dir));
    if (restart) inputs.push_back(file_record(restart_file, dir));
    stage["inputs"] = inputs;
    try {
      const sph::StageResult r = sph_->run(dir, restart_file);
      runout_line = r.runout;
      stage["status"] = r.termination;
      stage["steps"] = r.steps;
      stage["time [s]"] = r.time;
      stage["wall time setup [s]"] = r.setup_seconds;
      stage["wall time loop [s]"] = r.wall_seconds;
      stage["wall time output [s]"] = r.output_seconds;
      stage["fluid particles"] = r.n_fluid;
      stage["wall particles"] = r.n_wall;
      stage["particle-steps per second"] = r.particle_steps_per_second;
      stage["force evaluations per step"] = r.force_evaluations_per_step;
      stage["neighbour passes per step"] = r.neighbour_passes_per_step;
      stage["bytes per particle"] = r.bytes_per_particle;
      stage["dt first/min/max [s]"] = {r.initial_dt, r.min_dt, r.max_dt};
      if (r.termination == "interrupted") status = 128 + core::interrupt_signal();
    } catch (const core::NumericalError& e) {
      stage["status"] = "numerical failure";
      stage["diagnostic"] = e.what();
      status = core::exit_numerical;
      core::Log::warning(e.what());
    }
    stage["report"] = sph_->report();
    nlohmann::ordered_json outputs = nlohmann::ordered_json::array();
    for (const char* f : {"/sph/summary.csv", "/sph/deposit_profile.csv"})
      if (fs::exists(dir + f)) outputs.push_back(file_record(dir + f, dir));
    for (std::size_t k = 0; k < sph_->n_bodies(); ++k)
      outputs.push_back("sph/" + (sph_->n_bodies() == 1 ? std::string("sph") : sph_->body_name(k)) +
                        ".pvd");
    stage["outputs"] = outputs;
    stage["wall time [s]"] = seconds_since(t);
    manifest["stages"]["sph"] = stage;
  }
  manifest["wall time [s]"] = seconds_since(t0);
  manifest["warnings"] = core::Log::warnings();
  if (!root) return status;
  // The ParaView state that opens every stage's files together.
  std::vector<StateSource> sources;
  if (fs::exists(dir + "/fem/fem.pvd"))
    sources.push_back({"fem/fem.pvd", "fem", "mean_effective_stress [Pa]", false, true});
  if (fs::exists(dir + "/coupling/particles_t0.vtp"))
    sources.push_back({"coupling/particles_t0.vtp", "coupling particles", "", true, false});
  if (sph_) {
    const auto fields = prm_.list("output.fields");
    const bool velocity = std::find(fields.begin(), fields.end(), "velocity") != fields.end();
    double peak_speed = 0;  // summary.csv's max velocity over the run: one scale for every frame
    for (const auto& row : sph_->summary().rows()) peak_speed = std::max(peak_speed, row[5]);
    for (std::size_t k = 0; k < sph_->n_bodies(); ++k) {
      const std::string series = sph_->n_bodies() == 1 ? "sph" : sph_->body_name(k);
      if (fs::exists(dir + "/sph/" + series + ".pvd"))
        sources.push_back({"sph/" + series + ".pvd", sph_->n_bodies() == 1 ? series : "sph " + series,
                           velocity ? "velocity [m/s]" : "", true, true, peak_speed});
    }
  }
  if (!sources.empty()) {
    core::write_file_atomically(dir + "/paraview_state.py", paraview_state(dir, name(), sources));
    manifest["paraview state"] = "paraview_state.py";
  }
  core::write_file_atomically(dir + "/run.json", manifest.dump(2) + "\n");
  // The last lines: the factor of safety, the runout, where the files are.
  if (status == core::exit_ok && manifest.contains("stages") && manifest["stages"].contains("fem")) {
    const auto& fem = manifest["stages"]["fem"];
    const auto& record = fem.contains("record of the run that wrote it")
                             ? fem["record of the run that wrote it"]
                             : fem;
    if (record.contains("strength reduction")) {
      const auto& f = record["strength reduction"];
      std::ostringstream m;
      m << "factor of safety " << f.value("factor of safety", 0.0)
        << (f.value("bracketed", false) ? "" : " (not bracketed)") << " (stable at F = "
        << f.value("stable factor", 0.0) << ", fails at F = " << f.value("failed factor", 0.0)
        << "; fem/factor_of_safety.csv)";
      core::Log::info(m.str());
    }
  }
  if (status == core::exit_ok && !runout_line.empty()) {
    core::Log::info(runout_line);
    if (options.plots) run_plot_script("plot_run.py", dir);
  }
  if (status == core::exit_ok && fem_)
    core::Log::info("ParaView files: " + (fs::absolute(dir) / "fem" / "fem.pvd").string());
  if (status == core::exit_ok && sph_) {
    // One body: sph/sph.pvd; several: one series per body, named by it.
    std::string files;
    for (std::size_t k = 0; k < sph_->n_bodies(); ++k) {
      const std::string series = sph_->n_bodies() == 1 ? "sph" : sph_->body_name(k);
      files += (k ? ", " : "") + (fs::absolute(dir) / "sph" / (series + ".pvd")).string();
    }
    core::Log::info("ParaView files: " + files);
  } else if (status == core::exit_numerical)
    std::cerr << "error: numerical failure; see " << dir << "/run.json\n";
  return status;
}

}  // namespace geohazard::pipelines

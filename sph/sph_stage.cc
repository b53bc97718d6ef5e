#include "sph/sph_stage.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/clock.h"
#include "core/error.h"
#include "core/files.h"
#include "core/log.h"
#include "core/progress.h"
#include "core/vtk_writer.h"
#include "sph/interaction.h"
#include "sph/probes.h"
#include "sph/runout.h"
#include "sph/stability.h"

namespace fs = std::filesystem;

namespace geohazard::sph {

namespace {
using Clock = std::chrono::steady_clock;
using core::seconds_since;

const char* const visual_field_options =
    "velocity|pressure|density|mass|acceleration|density_rate|stress|plastic_strain|"
    "volumetric_plastic_strain|separation_strain|pore_pressure|concentration|darcy_flux|head|"
    "water_content|saturation|id|kind|material";

std::string field_label(Field f) {
  return std::string(field_info(f).name) + " [" + field_info(f).unit + "]";
}
}  // namespace

void SphStage::declare_parameters(core::ParameterSchema& s) {
  s.add_integer("sph", "dimension", 2, 2, 3, "spatial dimension of the SPH model");
  s.add_real("sph", "dp", 0.02, 1e-6, 1e3, "m", "initial particle spacing Delta x");
  s.add_real("sph", "h_over_dp", 1.414, 0.5, 4, "-",
             "smoothing length h / Delta x (kernel support is 2h)");
  s.add_selection("sph", "kernel", "wendland_c2", "wendland_c2|cubic_spline", "smoothing kernel");
  s.add_multiple_selection("sph", "modules", "water", module_names(),
                           "physics modules of the scene: each makes one body (a particle set "
                           "named by its module) holding the sources of its materials "
                           "(geometry.fluid_materials, geometry.polygon_materials); the particle "
                           "file fills the first");
  s.add_text("sph", "interactions", "all",
             "interactions between the bodies: all (every pair of modules that has one: " +
                 interaction_names() + "), none, or a list of pairs a:b");
  s.add_real("sph", "end_time", 1, 0, 1e9, "s", "simulated time at which the run ends");
  s.add_real("sph", "cfl", 0.2, 0, 1, "-", "CFL coefficient C_CFL of the adaptive time step");
  s.add_real("sph", "gravity", 9.81, 0, 1e3, "m/s2",
             "gravitational acceleration g, acting along minus the vertical (last) axis");
  s.add_integer("sph", "max_steps", 0, 0, 2000000000, "stop after this many steps; 0: no limit");
  s.add_real("sph", "stop_kinetic_fraction", 0, 0, 1, "-",
             "the run ends (status 'at rest') when the kinetic energy of a summary row "
             "(output.summary_interval) falls below this fraction of the largest one so far, "
             "e.g. 0.01 for a runout that has come to rest; that of the runout bodies (the "
             "soil) when the scene has them, so that the waves of a water body beside them do "
             "not hold the run open; 0: run to end_time");
  s.add_integer("sph", "min_particles_per_thread", 2000, 1, 100000000,
                "use no more threads than particles / this (small scenes run faster on fewer)");
  s.add_real("sph", "dt_collapse_ratio", 1e-3, 0, 1, "-",
             "warn when dt falls below this fraction of the first time step");

  s.add_real("output", "visual_interval", 0.05, 0, 1e9, "s",
             "simulated time between visual (.vtp) files; 0 writes only the first and last");
  s.add_multiple_selection("output", "fields", "velocity,pressure,density,id",
                           visual_field_options,
                           "particle fields written to the visual files (each must be carried "
                           "by the scene's modules)");
  s.add_bool("output", "walls", false, "write wall particles into the visual files too");
  s.add_real("output", "summary_interval", 0.01, 0, 1e9, "s",
             "simulated time between rows of summary.csv; 0 writes every step");
  s.add_integer("output", "deposit_thickness", 2, 1, 1000,
                "summary.csv: the deposit front is the furthest x where the moving particles "
                "stand at least this many particles thick (columns of width dp), beside the "
                "front of the furthest particle");
  s.add_integer("output", "checkpoint_steps", 0, 0, 2000000000,
                "steps between HDF5 checkpoints; 0: none by step count");
  s.add_real("output", "checkpoint_wall_seconds", 600, 0, 1e9, "s",
             "wall-clock time between HDF5 checkpoints; 0: none by wall time");
  s.add_integer("output", "checkpoints_kept", 2, 1, 1000000, "newest checkpoints kept on disk");
  declare_geometry_parameters(s);
  Probes::declare_parameters(s);
  declare_module_parameters(s);
}

Environment read_environment(const core::Parameters& prm) {
  Environment env;
  env.dim = static_cast<int>(prm.integer("sph.dimension"));
  env.dp = prm.real("sph.dp");
  env.h = prm.real("sph.h_over_dp") * env.dp;
  env.kernel = kernel_type(prm.text("sph.kernel"));
  env.gravity = {0, 0, 0};
  env.gravity[env.dim - 1] = -prm.real("sph.gravity");
  if (prm.has("geometry.particle_file")) env.particle_file = prm.text("geometry.particle_file");
  return env;
}

SphStage::SphStage(const core::Parameters& prm) : prm_(prm) {
  const std::string& file = prm.source_file();
  scene_name_ = prm.text("scene.name");
  env_ = read_environment(prm);
  end_time_ = prm.real("sph.end_time");
  cfl_ = prm.real("sph.cfl");
  if (!(cfl_ > 0)) throw core::InputError(file, "sph.cfl", "must be larger than 0 (got 0)");
  if (!(end_time_ > 0)) throw core::InputError(file, "sph.end_time", "must be larger than 0");
  max_steps_ = prm.integer("sph.max_steps");
  stop_kinetic_fraction_ = prm.real("sph.stop_kinetic_fraction");
  dt_collapse_ratio_ = prm.real("sph.dt_collapse_ratio");
  min_per_thread_ = prm.integer("sph.min_particles_per_thread");

  const double support = 2.0 * env_.h;
  geometry_ = read_geometry(prm, env_.dim, env_.dp, support);
  // The cell grid (cells of the kernel support over the domain) must fit before anything is
  // filled: a small dp in a large domain is refused with the sizes, not by the allocator.
  {
    double cells = 1;
    std::ostringstream extent;
    for (int d = 0; d < env_.dim; ++d) {
      const double length = geometry_.domain.upper[d] - geometry_.domain.lower[d];
      cells *= std::max(1.0, std::ceil(length / support));
      extent << (d ? " x " : "") << length;
    }
    const double limit = double(1u << 30);
    if (cells > limit) {
      std::ostringstream m;
      m << "the neighbour-search grid of the domain (" << extent.str() << " m, the tank plus "
        << "geometry.open_margin) in cells of the kernel support 2h = " << support
        << " m would have " << cells << " cells, more than " << limit
        << ": a larger dp or a smaller domain";
      throw core::InputError(file, "sph.dp", m.str());
    }
  }

  check_particle_memory();

  const auto names = prm.list("sph.modules");
  if (names.empty()) throw core::InputError(file, "sph.modules", "at least one module is needed");
  fill_bodies(names);
  speed_limit_ = 1e300;
  for (const auto& b : bodies_) speed_limit_ = std::min(speed_limit_, b.module->speed_limit());

  setup_interactions();

  visual_interval_ = prm.real("output.visual_interval");
  summary_interval_ = prm.real("output.summary_interval");
  checkpoint_steps_ = prm.integer("output.checkpoint_steps");
  checkpoints_kept_ = prm.integer("output.checkpoints_kept");
  checkpoint_wall_seconds_ = prm.real("output.checkpoint_wall_seconds");
  visual_walls_ = prm.boolean("output.walls");
  deposit_thickness_ = prm.integer("output.deposit_thickness");
  visual_ids_ = visual_kinds_ = false;
  for (const auto& f : prm.list("output.fields")) {
    if (f == "id") { visual_ids_ = true; continue; }
    if (f == "kind" || f == "material") { visual_kinds_ = true; continue; }
    const Field field = field_by_name(f);
    bool carried = false;
    for (const auto& b : bodies_) carried = carried || b.particles.has(field);
    if (!carried)
      throw core::InputError(file, "output.fields",
                             "field '" + f + "' is not carried by this scene's modules");
    visual_fields_.push_back(field);
  }
  // The probes sample one body: probes.body, or the first.
  const std::string probe_body = prm.text("probes.body");
  if (!probe_body.empty()) {
    probe_body_ = bodies_.size();
    for (std::size_t k = 0; k < bodies_.size(); ++k)
      if (bodies_[k].name == probe_body) probe_body_ = k;
    if (probe_body_ == bodies_.size())
      throw core::InputError(file, "probes.body", "no body '" + probe_body + "' in the scene");
  }
  probes_ = std::make_unique<Probes>(prm, env_, geometry_, bodies_[probe_body_].particles);
  probe_interval_ = probes_->interval();

  for (auto& b : bodies_)
    b.grid.setup(env_.dim, geometry_.domain.lower, geometry_.domain.upper, support);
  wall_guard_ = std::make_unique<WallGuard>(geometry_, env_.dp);
}

SphStage::~SphStage() = default;

void SphStage::observe(std::vector<double> times, Observer observer) {
  std::sort(times.begin(), times.end());
  observe_times_ = std::move(times);
  observer_ = std::move(observer);
}

void SphStage::notify_observer() {
  const double eps = 1e-12 * std::max(1.0, end_time_);
  for (; next_observation_ < observe_times_.size() &&
         loop_.time + eps >= observe_times_[next_observation_];
       ++next_observation_)
    observer_(observe_times_[next_observation_], bodies_.front().particles);
}

void SphStage::restore(const std::string& checkpoint_file) {
  std::vector<std::pair<std::string, ParticleSet*>> sets;
  for (auto& b : bodies_) sets.emplace_back(sets.empty() ? "" : b.name, &b.particles);
  try {
    loop_ = read_checkpoint(checkpoint_file, sets);
    restored_from_ = checkpoint_file;
  } catch (const core::InputError& damaged) {
    // A damaged checkpoint (cut short by a crash, or failing its checksums): the run continues
    // from the newest earlier one of the same series that reads, with a warning naming both.
    for (const std::string& earlier : earlier_checkpoints(checkpoint_file)) {
      try {
        loop_ = read_checkpoint(earlier, sets);
      } catch (const core::InputError&) {
        continue;
      }
      restored_from_ = earlier;
      core::Log::warning("checkpoint " + checkpoint_file + " cannot be used (" + damaged.what() +
                         "); the run continues from the one before it, " + earlier);
      break;
    }
    if (restored_from_.empty()) throw;
  }
  restored_ = true;
}

std::vector<std::string> SphStage::modules() const {
  std::vector<std::string> out;
  for (const auto& b : bodies_) out.emplace_back(b.module->name());
  return out;
}

std::vector<std::string> SphStage::fields() const {
  std::vector<std::string> out;
  for (const auto& b : bodies_)
    for (Field f : b.particles.allocated_fields())
      if (std::find(out.begin(), out.end(), field_label(f)) == out.end())
        out.push_back(field_label(f));
  out.emplace_back("kind, material, id");
  return out;
}

std::size_t SphStage::sort_and_search() {
  std::size_t removed = 0;
  for (auto& b : bodies_) {
    // A body that stands still keeps its order and its lists from the first search.
    if (!b.module->moves() && b.neighbours.builds() > 0) continue;
    const double t0 = omp_get_wtime();
    removed += b.grid.sort(b.particles);
    const double t1 = omp_get_wtime();
    b.neighbours.build(b.particles, b.grid, 2.0 * env_.h);
    phase_seconds_[1] += t1 - t0;
    phase_seconds_[2] += omp_get_wtime() - t1;
  }
  const double t1 = omp_get_wtime();
  for (auto& q : pairs_) {
    const Body &a = bodies_[q.a], &b = bodies_[q.b];
    q.lists.ab.build_cross(a.particles, b.particles, b.grid, 2.0 * env_.h);
    q.lists.ba.build_cross(b.particles, a.particles, a.grid, 2.0 * env_.h);
  }
  phase_seconds_[2] += omp_get_wtime() - t1;
  return removed;
}

void SphStage::compute_forces() {
  for (auto& b : bodies_) b.module->prepare(b.particles, b.neighbours);
  for (auto& q : pairs_) q.interaction->prepare(bodies_[q.a].particles, bodies_[q.b].particles, q.lists);
  for (auto& b : bodies_) b.module->interact(b.particles, b.neighbours);
  for (auto& q : pairs_) q.interaction->interact(bodies_[q.a].particles, bodies_[q.b].particles, q.lists);
  // Body force on every moving particle.
  const int dim = env_.dim;
  const auto g = env_.gravity;
  for (auto& b : bodies_) {
    if (!b.module->moves()) continue;
    const std::size_t n = b.particles.n_active();
    double* a = b.particles.data(Field::acceleration);
    const std::int32_t* kind = b.particles.kind();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      if (kind[i] == Kind::fluid)
        for (int d = 0; d < dim; ++d) a[dim * i + d] += g[d];
  }
}

double SphStage::compute_time_step() {
  double dt = 1e300;
  for (const auto& b : bodies_) dt = std::min(dt, b.module->stable_time_step(b.particles));
  for (const auto& q : pairs_) dt = std::min(dt, q.interaction->stable_time_step());
  const int dim = env_.dim;
  double a2max = 0;
  for (const auto& b : bodies_) {
    const std::size_t n = b.particles.n_active();
    const double* a = b.particles.data(Field::acceleration);
    const std::int32_t* kind = b.particles.kind();
#pragma omp parallel for schedule(static) reduction(max : a2max)
    for (std::size_t i = 0; i < n; ++i) {
      if (kind[i] != Kind::fluid) continue;
      double a2 = 0;
      for (int d = 0; d < dim; ++d) a2 += a[dim * i + d] * a[dim * i + d];
      a2max = std::max(a2max, a2);
    }
  }
  if (a2max > 0) dt = std::min(dt, std::sqrt(env_.h / std::sqrt(a2max)));  // body-force limit
  return cfl_ * dt;
}

void SphStage::advance(double dt) {
  // Velocity Verlet with the density drifted beside the positions: kick v by dt/2 with the
  // forces of the last step, drift x with v(n+1/2), advance rho with the continuity rate of
  // (x(n+1), v(n+1/2)), evaluate the forces at (x(n+1), rho(n+1)) and kick v by dt/2 again.
  // Updating rho with the new velocity makes the acoustic (rho, v) coupling symplectic-Euler
  // like, stable for c_0 dt / h below about 2; kicking rho and v from one state is not.
  const int dim = env_.dim;
  const double half = 0.5 * dt;
  const double t_start = omp_get_wtime();
  auto kick = [&] {
    for (auto& b : bodies_) {
      if (!b.module->moves()) continue;
      const std::size_t n = b.particles.n_active();
      double* v = b.particles.data(Field::velocity);
      const double* a = b.particles.data(Field::acceleration);
      const std::int32_t* kind = b.particles.kind();
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        if (kind[i] == Kind::fluid)
          for (int d = 0; d < dim; ++d) v[dim * i + d] += half * a[dim * i + d];
    }
  };
  kick();
  for (auto& b : bodies_) {
    if (!b.module->moves()) continue;
    const std::size_t n = b.particles.n_active();
    double* x = b.particles.data(Field::position);
    const double* v = b.particles.data(Field::velocity);
    const std::int32_t* kind = b.particles.kind();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      if (kind[i] == Kind::fluid)
        for (int d = 0; d < dim; ++d) x[dim * i + d] += dt * v[dim * i + d];
  }
  std::size_t put_back = 0;
  for (auto& b : bodies_)
    if (b.module->moves()) put_back += wall_guard_->apply(b.particles);
  loop_.n_put_back += static_cast<std::int64_t>(put_back);
  put_backs_.add(put_back, loop_.step + 1, loop_.time + dt);
  double t = omp_get_wtime();
  phase_seconds_[0] += t - t_start;
  const std::size_t removed = sort_and_search();
  loop_.n_removed += static_cast<std::int64_t>(removed);
  removals_.add(removed, loop_.step + 1, loop_.time + dt);
  t = omp_get_wtime();
  for (auto& b : bodies_) b.module->set_time(loop_.time);
  for (auto& b : bodies_) b.module->configuration_rates(b.particles, b.neighbours);
  for (auto& q : pairs_)
    q.interaction->configuration_rates(bodies_[q.a].particles, bodies_[q.b].particles, q.lists);
  for (auto& b : bodies_) b.module->update_configuration(b.particles, dt);
  phase_seconds_[3] += omp_get_wtime() - t;
  t = omp_get_wtime();
  compute_forces();
  phase_seconds_[4] += omp_get_wtime() - t;
  t = omp_get_wtime();
  kick();
  phase_seconds_[0] += omp_get_wtime() - t;
  loop_.time += dt;
  loop_.step += 1;
}

void SphStage::watch(long step) {
  std::string message;
  for (const auto& b : bodies_) {
    const auto bad = check_stability(b.particles, speed_limit_);
    if (!bad) continue;
    message = describe(*bad, b.particles, step, loop_.time);
    if (bodies_.size() > 1) message = "body " + b.name + ": " + message;
    break;
  }
  if (message.empty()) return;
  try {
    write_checkpoint_file();
    report_events();
    write_visual();
    summary_.flush();
    probes_->flush();
  } catch (const std::exception& e) {
    core::Log::warning(std::string("could not write the last checkpoint: ") + e.what());
  }
  throw core::NumericalError(message + "; last state written to " + output_dir_);
}

void SphStage::setup_output(const std::string& output_dir, bool restart) {
  output_dir_ = output_dir;
  fs::create_directories(output_dir_ + "/sph");
  fs::create_directories(output_dir_ + "/state");
  // In 2D the energy is per metre of thickness.
  std::vector<std::string> columns = {
      "time [s]", "step", "dt [s]", env_.dim == 2 ? "kinetic energy [J/m]" : "kinetic energy [J]",
      "front position [m]", "max velocity [m/s]", "particles", "deposit front [m]",
      env_.dim == 2 ? "mass beyond deposit front [kg/m]" : "mass beyond deposit front [kg]"};
  if (Runout::applies(moving_sets())) {
    for (const char* c : {"deposit rear [m]", "runout +x from the toe [m]",
                          "runout -x from the toe [m]"})
      columns.emplace_back(c);
    columns.emplace_back(env_.dim == 2 ? "moved volume (|u| > dp) [m3/m]" : "moved volume (|u| > dp) [m3]");
    columns.emplace_back(env_.dim == 2 ? "mass outside the initial body [kg/m]"
                                       : "mass outside the initial body [kg]");
    // The runout's own energy: free water beside it (a reservoir's waves) may go on moving
    // long after the soil has stopped.
    columns.emplace_back(env_.dim == 2 ? "kinetic energy of the runout bodies [J/m]"
                                       : "kinetic energy of the runout bodies [J]");
    stop_energy_column_ = columns.size() - 1;
  }
  // The modules' own columns, each named after its body where the scene has several.
  for (const auto& b : bodies_)
    for (const std::string& c : b.module->summary_columns())
      columns.push_back(bodies_.size() > 1 ? b.name + ": " + c : c);
  summary_ = core::TimeSeries(output_dir_ + "/sph/summary.csv", columns);
  probes_->open(output_dir_ + "/sph");
  if (restart) {
    summary_.resume(loop_.time);
    probes_->resume(loop_.time);
    for (const auto& row : summary_.rows())
      peak_kinetic_ = std::max(peak_kinetic_, row[stop_energy_column_]);
  }
}

void SphStage::write_visual() {
  const auto t0 = Clock::now();
  for (std::size_t k = 0; k < bodies_.size(); ++k) write_visual_body(k);
  ++loop_.n_visual;
  output_seconds_ += seconds_since(t0);
}

void SphStage::write_visual_body(std::size_t k) {
  const ParticleSet& ps = bodies_[k].particles;
  const int dim = env_.dim;
  const std::size_t n = ps.n_active();
  // Visual files hold the fluid (and optionally the walls) in id order, so that files at
  // different times line up particle by particle.
  std::vector<std::uint32_t> sel;
  sel.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (ps.kind()[i] == Kind::fluid || (visual_walls_ && ps.kind()[i] == Kind::wall))
      sel.push_back(static_cast<std::uint32_t>(i));
  std::sort(sel.begin(), sel.end(),
            [&](std::uint32_t a, std::uint32_t b) { return ps.id()[a] < ps.id()[b]; });
  // Fields are read through the selection: no staging copies of the particle arrays. A body
  // writes the requested fields it carries.
  std::vector<core::PointField> out;
  for (Field f : visual_fields_)
    if (ps.has(f)) out.push_back({field_label(f), ps.components(f), ps.data(f), nullptr});
  if (visual_ids_) out.push_back({"id [-]", 1, nullptr, ps.id()});
  if (visual_kinds_) {
    out.push_back({"kind [-]", 1, nullptr, ps.kind()});
    out.push_back({"material [-]", 1, nullptr, ps.material()});
  }
  // One body: sph/particles_NNNNNN.vtp and sph/sph.pvd; several: one series per body.
  const std::string stem = bodies_.size() == 1 ? "particles" : bodies_[k].name;
  const std::string series = bodies_.size() == 1 ? "sph" : bodies_[k].name;
  char name[128];
  std::snprintf(name, sizeof name, "%s_%06lld.vtp", stem.c_str(),
                static_cast<long long>(loop_.n_visual));
  core::write_vtp(output_dir_ + "/sph/" + name, dim, sel.size(), ps.data(Field::position), out,
                  sel.data());

  core::PvdCollection pvd;
  pvd.read(output_dir_ + "/sph/" + series + ".pvd");
  pvd.truncate_after(loop_.time - 1e-15);
  pvd.add(loop_.time, name);
  pvd.write(output_dir_ + "/sph/" + series + ".pvd");
}

void SphStage::write_summary_row() {
  const int dim = env_.dim;
  // Fixed-order sums so that the figures do not depend on the thread count.
  double ke = 0, ke_runout = 0, front = -1e300, vmax2 = 0;
  std::size_t count = 0;
  // The deposit front: a thin sheet of single particles running ahead of the body is not the
  // runout (sph/runout.h).
  const std::vector<const ParticleSet*> sets = moving_sets();
  const Runout runout(geometry_.domain.lower[0], geometry_.domain.upper[0], env_.dp,
                      static_cast<int>(deposit_thickness_));
  const double deposit = runout.deposit_front(sets);
  for (const auto& b : bodies_) {
    const std::size_t n = b.particles.n_active();
    const double* x = b.particles.data(Field::position);
    const double* v = b.particles.data(Field::velocity);
    const double* m = b.particles.data(Field::mass);
    const std::int32_t* kind = b.particles.kind();
    double ke_body = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (kind[i] != Kind::fluid) continue;
      double v2 = 0;
      for (int d = 0; d < dim; ++d) v2 += v[dim * i + d] * v[dim * i + d];
      ke_body += 0.5 * m[i] * v2;
      front = std::max(front, x[dim * i]);
      vmax2 = std::max(vmax2, v2);
      ++count;
    }
    ke += ke_body;
    if (b.particles.has(Field::initial_position)) ke_runout += ke_body;
  }
  double beyond = 0;
  for (const auto& b : bodies_) {
    const std::size_t n = b.particles.n_active();
    const double* x = b.particles.data(Field::position);
    const double* m = b.particles.data(Field::mass);
    const std::int32_t* kind = b.particles.kind();
    for (std::size_t i = 0; i < n; ++i)
      if (kind[i] == Kind::fluid && !(x[dim * i] <= deposit)) beyond += m[i];
  }
  std::vector<double> row = {loop_.time, static_cast<double>(loop_.step), loop_.dt, ke, front,
                             std::sqrt(vmax2), static_cast<double>(count), deposit, beyond};
  if (Runout::applies(sets)) {
    const RunoutMeasures r = runout.measure(sets);
    row.insert(row.end(),
               {r.rear, r.runout_plus, r.runout_minus, r.moved_volume, r.mass_outside, ke_runout});
  }
  for (const auto& b : bodies_) b.module->summary_values(b.particles, row);
  summary_.add_row(row);
}

std::vector<const ParticleSet*> SphStage::moving_sets() const {
  std::vector<const ParticleSet*> sets;
  for (const auto& b : bodies_) sets.push_back(&b.particles);
  return sets;
}

std::string SphStage::runout_report() const {
  const std::vector<const ParticleSet*> sets = moving_sets();
  if (!Runout::applies(sets) || summary_.n_rows() == 0) return "";
  const Runout runout(geometry_.domain.lower[0], geometry_.domain.upper[0], env_.dp,
                      static_cast<int>(deposit_thickness_));
  core::write_file_atomically(output_dir_ + "/sph/deposit_profile.csv",
                              runout.deposit_profile_csv(sets));
  const RunoutMeasures r = runout.measure(sets);
  std::ostringstream m;
  m.precision(4);
  m << "runout from the toe: " << r.runout_plus << " m in +x, " << r.runout_minus
    << " m in -x (deposit at least " << deposit_thickness_ << " particles thick); moved volume "
    << r.moved_volume << (env_.dim == 2 ? " m3/m" : " m3") << "; "
    << (r.mass > 0 ? 100 * r.mass_outside / r.mass : 0.0)
    << " % of the mass outside the initial body (sph/summary.csv, sph/deposit_profile.csv)";
  return m.str();
}

void SphStage::write_checkpoint_file() {
  const auto t0 = Clock::now();
  char name[64];
  std::snprintf(name, sizeof name, "checkpoint_%08lld.h5", static_cast<long long>(loop_.step));
  const std::string path = output_dir_ + "/state/" + name;
  std::vector<std::pair<std::string, const ParticleSet*>> sets;
  for (const auto& b : bodies_) sets.emplace_back(sets.empty() ? "" : b.name, &b.particles);
  write_checkpoint(path, sets, loop_, scene_name_);
  if (checkpoints_written_.empty() || checkpoints_written_.back() != path)
    checkpoints_written_.push_back(path);
  while (static_cast<long>(checkpoints_written_.size()) > checkpoints_kept_) {
    std::error_code ec;
    fs::remove(checkpoints_written_.front(), ec);
    checkpoints_written_.erase(checkpoints_written_.begin());
  }
  // Summary and probes go to disk with each checkpoint, so they always reach at least its time.
  summary_.flush();
  probes_->flush();
  output_seconds_ += seconds_since(t0);
}

void SphStage::report_events() {
  auto report = [&](EventTally& tally, const std::string& what, std::int64_t total,
                    const std::string& why) {
    if (tally.pending == 0) return;
    std::ostringstream m;
    m << "steps " << tally.first_step << "-" << loop_.step << ", t = " << tally.first_time << "-"
      << loop_.time << " s: " << tally.pending << " particle(s) " << what << " (" << total
      << " in all); " << why;
    core::Log::warning(m.str());
    warnings_.push_back(m.str());
    tally.pending = 0;
  };
  report(removals_, "left the domain box and were removed", loop_.n_removed,
         "the domain is the tank plus geometry.open_margin past its open faces");
  report(put_backs_, "went more than dp/4 behind a wall surface and were put back to dp/4",
         loop_.n_put_back,
         "a particle whose pressure no longer holds it off the wall (squeezed between a body "
         "and the wall, or in tension) would otherwise pass through the wall band");
}

void SphStage::write_outputs(bool force) {
  const double eps = 1e-12 * std::max(1.0, end_time_);
  // The next output time past the current one: next + k interval with the least k that passes
  // it, in one step (a step much longer than the interval, as in groundwater flow over years
  // with the wall probes' 0.01 s, would otherwise take one addition per interval).
  auto advance = [&](double& next, double interval) {
    if (interval <= 0) {
      next = 1e300;
      return;
    }
    if (next > loop_.time + eps) return;
    const double k = std::floor((loop_.time + eps - next) / interval) + 1;
    next += k * interval;
    while (next <= loop_.time + eps) next += interval;  // the rounding of k interval
  };
  if (force || loop_.time + eps >= loop_.next_summary) {
    if (!summary_.active() || summary_.n_rows() == 0 || summary_.rows().back()[1] != loop_.step)
      write_summary_row();
    advance(loop_.next_summary, summary_interval_);
    if (summary_interval_ == 0) loop_.next_summary = loop_.time;
  }
  if (!probes_->empty() && (force || loop_.time + eps >= loop_.next_probe)) {
    const auto t0 = Clock::now();
    probes_->sample(loop_.time, bodies_[probe_body_].particles, bodies_[probe_body_].grid);
    output_seconds_ += seconds_since(t0);
    advance(loop_.next_probe, probe_interval_);
    if (probe_interval_ == 0) loop_.next_probe = loop_.time;
  }
  if (loop_.time + eps >= loop_.next_visual || force) {
    report_events();
    write_visual();
    advance(loop_.next_visual, visual_interval_);
    const auto t0 = Clock::now();
    summary_.flush();
    probes_->flush();
    output_seconds_ += seconds_since(t0);
  }
}

StageResult SphStage::run(const std::string& output_dir, const std::string& restart_file) {
  const auto t_setup = Clock::now();
  StageResult result;
  if (!restart_file.empty() && !restored_) restore(restart_file);
  const bool restart = restored_;
  if (restart) {
    sort_and_search();  // the saved order is already cell-sorted: this rebuilds cells and lists
  } else {
    for (auto& b : bodies_) {
      b.module->initialize(b.particles);
      if (b.particles.has(Field::initial_position))
        std::copy_n(b.particles.data(Field::position), env_.dim * b.particles.size(),
                    b.particles.data(Field::initial_position));
    }
    for (auto& q : pairs_) q.interaction->initialize(bodies_[q.a].particles, bodies_[q.b].particles);
    for (auto& b : bodies_) b.module->set_time(0);
    sort_and_search();
    compute_forces();
    loop_ = LoopState{};
    loop_.dt = compute_time_step();
    loop_.initial_dt = loop_.dt;
  }
  setup_output(output_dir, restart);
  if (!restart) write_outputs(true);
  next_observation_ = 0;
  const double eps = 1e-12 * std::max(1.0, end_time_);
  while (next_observation_ < observe_times_.size() &&
         observe_times_[next_observation_] + eps < loop_.time)
    ++next_observation_;
  if (observer_) notify_observer();
  result.setup_seconds = seconds_since(t_setup);

  // Small scenes run on fewer threads: below a few thousand particles per thread the parallel
  // regions of a step cost more than they share out. Results do not depend on the count.
  const int requested_threads = omp_get_max_threads();
  std::size_t n_all = 0;
  for (const auto& b : bodies_) n_all += b.particles.size();
  threads_used_ = std::max(1, std::min(requested_threads,
                                       static_cast<int>(n_all / min_per_thread_)));
  omp_set_num_threads(threads_used_);
  core::Progress progress("sph", 0, end_time_);
  progress.set_enabled(progress_);
  const auto t_loop = Clock::now();
  last_checkpoint_wall_ = 0;
  result.initial_dt = loop_.initial_dt;
  result.min_dt = result.max_dt = loop_.dt;
  const long first_step = loop_.step;
  while (loop_.time + eps < end_time_) {
    if (core::interrupt_requested()) {
      result.termination = "interrupted";
      break;
    }
    if (max_steps_ > 0 && loop_.step >= max_steps_) {
      result.termination = "max_steps";
      break;
    }
    // The last step lands on the end time.
    const double dt = std::min(loop_.dt, end_time_ - loop_.time);
    loop_.dt = dt;
    advance(dt);
    watch(loop_.step);
    loop_.dt = compute_time_step();
    result.min_dt = std::min(result.min_dt, dt);
    result.max_dt = std::max(result.max_dt, dt);
    if (!dt_warned_ && loop_.time < end_time_ && loop_.dt < dt_collapse_ratio_ * loop_.initial_dt) {
      std::ostringstream m;
      m << "step " << loop_.step << ", t = " << loop_.time << " s: dt = " << loop_.dt
        << " s fell below " << dt_collapse_ratio_ << " of the first time step "
        << loop_.initial_dt << " s (fast particles or large accelerations)";
      core::Log::warning(m.str());
      warnings_.push_back(m.str());
      dt_warned_ = true;
    }
    const std::size_t rows = summary_.n_rows();
    write_outputs(false);
    if (observer_) notify_observer();
    if (stop_kinetic_fraction_ > 0 && summary_.n_rows() > rows) {
      const double kinetic = summary_.rows().back()[stop_energy_column_];
      peak_kinetic_ = std::max(peak_kinetic_, kinetic);
      if (peak_kinetic_ > 0 && kinetic < stop_kinetic_fraction_ * peak_kinetic_) {
        result.termination = "at rest";
        std::ostringstream m;
        m << "sph: at rest at t = " << loop_.time << " s (step " << loop_.step << "): the "
          << (stop_energy_column_ == 3 ? "" : "runout bodies' ") << "kinetic energy " << kinetic << " fell below " << stop_kinetic_fraction_
          << " of its peak " << peak_kinetic_ << " (sph.stop_kinetic_fraction)";
        core::Log::info(m.str());
        break;
      }
    }
    const double wall = seconds_since(t_loop);
    if ((checkpoint_steps_ > 0 && loop_.step % checkpoint_steps_ == 0) ||
        (checkpoint_wall_seconds_ > 0 && wall - last_checkpoint_wall_ >= checkpoint_wall_seconds_)) {
      write_checkpoint_file();
      last_checkpoint_wall_ = wall;
    }
    progress.update(loop_.time, loop_.step, loop_.dt, bodies_.front().particles.n_active());
  }
  progress.finish();
  write_outputs(true);
  if (result.termination == "interrupted" || checkpoint_steps_ > 0 || checkpoint_wall_seconds_ > 0)
    write_checkpoint_file();
  summary_.flush();
  probes_->flush();
  result.runout = runout_report();

  omp_set_num_threads(requested_threads);
  result.wall_seconds = seconds_since(t_loop);
  result.output_seconds = output_seconds_;
  result.steps = loop_.step - first_step;
  result.time = loop_.time;
  for (const auto& b : bodies_)
    for (std::size_t i = 0; i < b.particles.size(); ++i) {
      result.n_fluid += b.particles.kind()[i] == Kind::fluid;
      result.n_wall += b.particles.kind()[i] == Kind::wall;
    }
  const double compute = std::max(result.wall_seconds - result.output_seconds, 1e-12);
  result.particle_steps_per_second =
      double(result.steps) * double(result.n_fluid + result.n_wall) / compute;
  std::size_t bytes = 0;
  for (const auto& b : bodies_)
    bytes += b.particles.bytes() + b.grid.bytes() + b.neighbours.bytes() + b.module->bytes();
  for (const auto& q : pairs_) bytes += q.lists.ab.bytes() + q.lists.ba.bytes();
  result.bytes_per_particle = double(bytes) / double(std::max<std::size_t>(n_all, 1));
  return result;
}

nlohmann::json SphStage::report() const {
  nlohmann::json modules = nlohmann::json::object();
  for (const auto& b : bodies_) modules[b.module->name()] = b.module->report();
  nlohmann::json out = {{"modules", modules},
          {"fields", fields()},
          {"kernel", prm_.text("sph.kernel")},
          {"dp [m]", env_.dp},
          {"h [m]", env_.h},
          {"cfl", cfl_},
          {"time integration", "velocity Verlet, density drifted with the positions: one continuity and one momentum pass per step"},
          {"threads used", threads_used_},
          {"particles removed", loop_.n_removed},
          {"particles put back on a wall surface", loop_.n_put_back},
          {"loop phases [s]",
           {{"integration", phase_seconds_[0]},
            {"cell sort", phase_seconds_[1]},
            {"neighbour lists", phase_seconds_[2]},
            {"configuration pass (continuity)", phase_seconds_[3]},
            {"force pass (walls, momentum)", phase_seconds_[4]}}},
          {"warnings", warnings_}};
  if (bodies_.size() > 1) {
    nlohmann::json bodies = nlohmann::json::object();
    for (const auto& b : bodies_) {
      std::size_t n_moving = 0;
      for (std::size_t i = 0; i < b.particles.size(); ++i)
        n_moving += b.particles.kind()[i] == Kind::fluid;
      bodies[b.name] = {{"module", b.module->name()}, {"moving particles", n_moving}};
    }
    out["bodies"] = bodies;
    nlohmann::json pairs = nlohmann::json::object();
    for (const auto& q : pairs_)
      pairs[bodies_[q.a].name + ":" + bodies_[q.b].name] = q.interaction->report();
    out["interactions"] = pairs;
  }
  return out;
}

}  // namespace geohazard::sph

#include "sph/sph_stage.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/error.h"
#include "core/files.h"
#include "core/log.h"
#include "core/progress.h"
#include "core/vtk_writer.h"
#include "sph/probes.h"
#include "sph/stability.h"

namespace fs = std::filesystem;

namespace geohazard::sph {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

const char* const visual_field_options =
    "velocity|pressure|density|mass|acceleration|density_rate|stress|plastic_strain|"
    "volumetric_plastic_strain|id|kind|material";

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
                           "physics modules of the scene");
  s.add_real("sph", "end_time", 1, 0, 1e9, "s", "simulated time at which the run ends");
  s.add_real("sph", "cfl", 0.2, 0, 1, "-", "CFL coefficient C_CFL of the adaptive time step");
  s.add_real("sph", "gravity", 9.81, 0, 1e3, "m/s2",
             "gravitational acceleration g, acting along minus the vertical (last) axis");
  s.add_integer("sph", "max_steps", 0, 0, 2000000000, "stop after this many steps; 0: no limit");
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
  dt_collapse_ratio_ = prm.real("sph.dt_collapse_ratio");
  min_per_thread_ = prm.integer("sph.min_particles_per_thread");

  const double support = 2.0 * env_.h;
  geometry_ = read_geometry(prm, env_.dim, env_.dp, support);

  const auto names = prm.list("sph.modules");
  if (names.empty()) throw core::InputError(file, "sph.modules", "at least one module is needed");
  // The fluid depth fixes the water's sound speed, so the geometry is filled before the modules
  // are built; the fill needs only the rest density.
  const bool soil = std::find(names.begin(), names.end(), "soil") != names.end();
  if (soil && names.size() > 1)
    throw core::InputError(file, "sph.modules", "the soil module runs alone (no water with it yet)");
  const auto table = module_materials(names.front(), prm);
  std::vector<std::string> material_names;
  std::vector<double> densities;
  for (const auto& [name, rho] : table) {
    material_names.push_back(name);
    densities.push_back(rho);
  }
  assign_source_materials(geometry_, material_names);
  particles_ = ParticleSet(env_.dim);
  particles_.require(Field::pressure);
  env_.reference_depth =
      fill_particles(geometry_, env_.dp, densities, -env_.gravity[env_.dim - 1], particles_);
  for (const auto& n : names) modules_.push_back(create_module(n, prm, env_));
  for (const auto& m : modules_)
    for (Field f : m->fields()) particles_.require(f);
  if (particles_.has(Field::wall_mirror) || particles_.has(Field::wall_image))
    fill_wall_fields(geometry_, particles_);
  speed_limit_ = 1e300;
  for (const auto& m : modules_) speed_limit_ = std::min(speed_limit_, m->speed_limit());
  // Every moving particle's material must be in its module's table (particle files carry one).
  const Module& module = *modules_.front();
  const int n_materials = module.n_materials();
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const int material = particles_.material()[i];
    if (particles_.kind()[i] != Kind::fluid || material < n_materials) continue;
    std::ostringstream m;
    m << "particle " << particles_.id()[i] << " has material " << material << ", but the "
      << module.name() << " module has " << n_materials << " material"
      << (n_materials == 1 ? " (index 0)" : "s (indices 0 to " + std::to_string(n_materials - 1) + ")");
    throw core::InputError(geometry_.file.path.empty() ? file : geometry_.file.path,
                           "material", m.str());
  }

  std::size_t n_fluid = 0;
  for (std::size_t i = 0; i < particles_.size(); ++i) n_fluid += particles_.kind()[i] == Kind::fluid;
  if (n_fluid == 0) {
    std::ostringstream m;
    m << "the fluid blocks hold no particle at dp = " << env_.dp << " m (empty fluid region)";
    throw core::InputError(file, "geometry.fluid", m.str());
  }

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
    if (!particles_.has(field))
      throw core::InputError(file, "output.fields",
                             "field '" + f + "' is not carried by this scene's modules");
    visual_fields_.push_back(field);
  }
  probes_ = std::make_unique<Probes>(prm, env_, geometry_, particles_);
  probe_interval_ = probes_->interval();

  grid_.setup(env_.dim, geometry_.domain.lower, geometry_.domain.upper, support);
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
    observer_(observe_times_[next_observation_], particles_);
}

void SphStage::restore(const std::string& checkpoint_file) {
  loop_ = read_checkpoint(checkpoint_file, particles_);
  restored_ = true;
}

std::vector<std::string> SphStage::modules() const {
  std::vector<std::string> out;
  for (const auto& m : modules_) out.emplace_back(m->name());
  return out;
}

std::vector<std::string> SphStage::fields() const {
  std::vector<std::string> out;
  for (Field f : particles_.allocated_fields()) out.push_back(field_label(f));
  out.emplace_back("kind, material, id");
  return out;
}

std::size_t SphStage::sort_and_search() {
  const double t0 = omp_get_wtime();
  const std::size_t removed = grid_.sort(particles_);
  const double t1 = omp_get_wtime();
  neighbours_.build(particles_, grid_, 2.0 * env_.h);
  phase_seconds_[1] += t1 - t0;
  phase_seconds_[2] += omp_get_wtime() - t1;
  return removed;
}

void SphStage::compute_forces() {
  for (auto& m : modules_) m->prepare(particles_, neighbours_);
  for (auto& m : modules_) m->interact(particles_, neighbours_);
  // Body force on every moving particle.
  const int dim = env_.dim;
  const std::size_t n = particles_.n_active();
  double* a = particles_.data(Field::acceleration);
  const std::int32_t* kind = particles_.kind();
  const auto g = env_.gravity;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    if (kind[i] == Kind::fluid)
      for (int d = 0; d < dim; ++d) a[dim * i + d] += g[d];
}

double SphStage::compute_time_step() {
  double dt = 1e300;
  for (const auto& m : modules_) dt = std::min(dt, m->stable_time_step(particles_));
  const int dim = env_.dim;
  const std::size_t n = particles_.n_active();
  const double* a = particles_.data(Field::acceleration);
  const std::int32_t* kind = particles_.kind();
  double a2max = 0;
#pragma omp parallel for schedule(static) reduction(max : a2max)
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) continue;
    double a2 = 0;
    for (int d = 0; d < dim; ++d) a2 += a[dim * i + d] * a[dim * i + d];
    a2max = std::max(a2max, a2);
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
    const std::size_t n = particles_.n_active();
    double* v = particles_.data(Field::velocity);
    const double* a = particles_.data(Field::acceleration);
    const std::int32_t* kind = particles_.kind();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      if (kind[i] == Kind::fluid)
        for (int d = 0; d < dim; ++d) v[dim * i + d] += half * a[dim * i + d];
  };
  kick();
  {
    const std::size_t n = particles_.n_active();
    double* x = particles_.data(Field::position);
    const double* v = particles_.data(Field::velocity);
    const std::int32_t* kind = particles_.kind();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      if (kind[i] == Kind::fluid)
        for (int d = 0; d < dim; ++d) x[dim * i + d] += dt * v[dim * i + d];
  }
  double t = omp_get_wtime();
  phase_seconds_[0] += t - t_start;
  const std::size_t removed = sort_and_search();
  if (removed > 0) {
    loop_.n_removed += static_cast<std::int64_t>(removed);
    if (removed_pending_ == 0) {
      removed_first_step_ = loop_.step + 1;
      removed_first_time_ = loop_.time + dt;
    }
    removed_pending_ += static_cast<std::int64_t>(removed);
  }
  t = omp_get_wtime();
  for (auto& m : modules_) m->configuration_rates(particles_, neighbours_);
  for (auto& m : modules_) m->update_configuration(particles_, dt);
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
  const auto bad = check_stability(particles_, speed_limit_);
  if (!bad) return;
  const std::string message = describe(*bad, particles_, step, loop_.time);
  try {
    write_checkpoint_file();
    report_removals();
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
  summary_ = core::TimeSeries(output_dir_ + "/sph/summary.csv",
                              {"time [s]", "step", "dt [s]",
                               env_.dim == 2 ? "kinetic energy [J/m]" : "kinetic energy [J]",
                               "front position [m]", "max velocity [m/s]", "particles",
                               "deposit front [m]",
                               env_.dim == 2 ? "mass beyond deposit front [kg/m]"
                                             : "mass beyond deposit front [kg]"});
  probes_->open(output_dir_ + "/sph");
  if (restart) {
    summary_.resume(loop_.time);
    probes_->resume(loop_.time);
  }
}

void SphStage::write_visual() {
  const auto t0 = Clock::now();
  const int dim = env_.dim;
  const std::size_t n = particles_.n_active();
  // Visual files hold the fluid (and optionally the walls) in id order, so that files at
  // different times line up particle by particle.
  std::vector<std::uint32_t> sel;
  sel.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (particles_.kind()[i] == Kind::fluid || (visual_walls_ && particles_.kind()[i] == Kind::wall))
      sel.push_back(static_cast<std::uint32_t>(i));
  std::sort(sel.begin(), sel.end(),
            [&](std::uint32_t a, std::uint32_t b) { return particles_.id()[a] < particles_.id()[b]; });
  // Fields are read through the selection: no staging copies of the particle arrays.
  std::vector<core::PointField> out;
  for (Field f : visual_fields_)
    out.push_back({field_label(f), particles_.components(f), particles_.data(f), nullptr});
  if (visual_ids_) out.push_back({"id [-]", 1, nullptr, particles_.id()});
  if (visual_kinds_) {
    out.push_back({"kind [-]", 1, nullptr, particles_.kind()});
    out.push_back({"material [-]", 1, nullptr, particles_.material()});
  }
  char name[64];
  std::snprintf(name, sizeof name, "particles_%06lld.vtp", static_cast<long long>(loop_.n_visual));
  core::write_vtp(output_dir_ + "/sph/" + name, dim, sel.size(), particles_.data(Field::position),
                  out, sel.data());

  core::PvdCollection pvd;
  pvd.read(output_dir_ + "/sph/sph.pvd");
  pvd.truncate_after(loop_.time - 1e-15);
  pvd.add(loop_.time, name);
  pvd.write(output_dir_ + "/sph/sph.pvd");
  ++loop_.n_visual;
  output_seconds_ += seconds_since(t0);
}

void SphStage::write_summary_row() {
  const int dim = env_.dim;
  const std::size_t n = particles_.n_active();
  const double* x = particles_.data(Field::position);
  const double* v = particles_.data(Field::velocity);
  const double* m = particles_.data(Field::mass);
  const std::int32_t* kind = particles_.kind();
  // Fixed-order sums so that the figures do not depend on the thread count.
  double ke = 0, front = -1e300, vmax2 = 0;
  std::size_t count = 0;
  // Moving particles per column of width dp along x, for the deposit front: a thin sheet of
  // single particles running ahead of the body is not the runout.
  const double x0 = geometry_.domain.lower[0], dp = env_.dp;
  const std::size_t n_columns = static_cast<std::size_t>((geometry_.domain.upper[0] - x0) / dp) + 2;
  column_count_.assign(n_columns, 0);
  column_front_.assign(n_columns, -1e300);
  auto column = [&](double xi) {
    const double c = std::floor((xi - x0) / dp);
    return static_cast<std::size_t>(std::clamp(c, 0.0, double(column_count_.size() - 1)));
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) continue;
    double v2 = 0;
    for (int d = 0; d < dim; ++d) v2 += v[dim * i + d] * v[dim * i + d];
    ke += 0.5 * m[i] * v2;
    front = std::max(front, x[dim * i]);
    vmax2 = std::max(vmax2, v2);
    const std::size_t c = column(x[dim * i]);
    ++column_count_[c];
    column_front_[c] = std::max(column_front_[c], x[dim * i]);
    ++count;
  }
  // The deposit front: the furthest particle of the furthest column holding at least
  // deposit_thickness particles (the same convention as the front position: a particle
  // centre). In 3D a column spans the domain's whole width, so the count is a thickness only
  // in 2D.
  double deposit = std::nan("");
  for (std::size_t c = column_count_.size(); c-- > 0;)
    if (column_count_[c] >= static_cast<std::size_t>(deposit_thickness_)) {
      deposit = column_front_[c];
      break;
    }
  double beyond = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (kind[i] == Kind::fluid && !(x[dim * i] <= deposit)) beyond += m[i];
  summary_.add_row({loop_.time, static_cast<double>(loop_.step), loop_.dt, ke, front,
                    std::sqrt(vmax2), static_cast<double>(count), deposit, beyond});
}

void SphStage::write_checkpoint_file() {
  const auto t0 = Clock::now();
  char name[64];
  std::snprintf(name, sizeof name, "checkpoint_%08lld.h5", static_cast<long long>(loop_.step));
  const std::string path = output_dir_ + "/state/" + name;
  write_checkpoint(path, particles_, loop_, scene_name_);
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

void SphStage::report_removals() {
  if (removed_pending_ == 0) return;
  std::ostringstream m;
  m << "steps " << removed_first_step_ << "-" << loop_.step << ", t = " << removed_first_time_
    << "-" << loop_.time << " s: " << removed_pending_
    << " particle(s) left the domain box and were removed (" << loop_.n_removed
    << " in all); the domain is the tank plus geometry.open_margin past its open faces";
  core::Log::warning(m.str());
  warnings_.push_back(m.str());
  removed_pending_ = 0;
}

void SphStage::write_outputs(bool force) {
  const double eps = 1e-12 * std::max(1.0, end_time_);
  if (force || loop_.time + eps >= loop_.next_summary) {
    if (!summary_.active() || summary_.n_rows() == 0 || summary_.rows().back()[1] != loop_.step)
      write_summary_row();
    while (loop_.next_summary <= loop_.time + eps)
      loop_.next_summary += summary_interval_ > 0 ? summary_interval_ : 1e300;
    if (summary_interval_ == 0) loop_.next_summary = loop_.time;
  }
  if (!probes_->empty() && (force || loop_.time + eps >= loop_.next_probe)) {
    const auto t0 = Clock::now();
    probes_->sample(loop_.time, particles_, grid_);
    output_seconds_ += seconds_since(t0);
    while (loop_.next_probe <= loop_.time + eps)
      loop_.next_probe += probe_interval_ > 0 ? probe_interval_ : 1e300;
    if (probe_interval_ == 0) loop_.next_probe = loop_.time;
  }
  if (loop_.time + eps >= loop_.next_visual || force) {
    report_removals();
    write_visual();
    while (loop_.next_visual <= loop_.time + eps)
      loop_.next_visual += visual_interval_ > 0 ? visual_interval_ : 1e300;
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
    for (auto& m : modules_) m->initialize(particles_);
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
  threads_used_ = std::max(1, std::min(requested_threads,
                                       static_cast<int>(particles_.size() / min_per_thread_)));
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
    if (!dt_warned_ && loop_.dt < dt_collapse_ratio_ * loop_.initial_dt) {
      std::ostringstream m;
      m << "step " << loop_.step << ", t = " << loop_.time << " s: dt = " << loop_.dt
        << " s fell below " << dt_collapse_ratio_ << " of the first time step "
        << loop_.initial_dt << " s (fast particles or large accelerations)";
      core::Log::warning(m.str());
      warnings_.push_back(m.str());
      dt_warned_ = true;
    }
    write_outputs(false);
    if (observer_) notify_observer();
    const double wall = seconds_since(t_loop);
    if ((checkpoint_steps_ > 0 && loop_.step % checkpoint_steps_ == 0) ||
        (checkpoint_wall_seconds_ > 0 && wall - last_checkpoint_wall_ >= checkpoint_wall_seconds_)) {
      write_checkpoint_file();
      last_checkpoint_wall_ = wall;
    }
    progress.update(loop_.time, loop_.step, loop_.dt, particles_.n_active());
  }
  progress.finish();
  write_outputs(true);
  if (result.termination == "interrupted" || checkpoint_steps_ > 0 || checkpoint_wall_seconds_ > 0)
    write_checkpoint_file();
  summary_.flush();
  probes_->flush();

  omp_set_num_threads(requested_threads);
  result.wall_seconds = seconds_since(t_loop);
  result.output_seconds = output_seconds_;
  result.steps = loop_.step - first_step;
  result.time = loop_.time;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    result.n_fluid += particles_.kind()[i] == Kind::fluid;
    result.n_wall += particles_.kind()[i] == Kind::wall;
  }
  const double compute = std::max(result.wall_seconds - result.output_seconds, 1e-12);
  result.particle_steps_per_second =
      double(result.steps) * double(result.n_fluid + result.n_wall) / compute;
  std::size_t bytes = particles_.bytes() + grid_.bytes() + neighbours_.bytes();
  for (const auto& m : modules_) bytes += m->bytes();
  result.bytes_per_particle = double(bytes) / double(std::max<std::size_t>(particles_.size(), 1));
  return result;
}

nlohmann::json SphStage::report() const {
  nlohmann::json modules = nlohmann::json::object();
  for (const auto& m : modules_) modules[m->name()] = m->report();
  return {{"modules", modules},
          {"fields", fields()},
          {"kernel", prm_.text("sph.kernel")},
          {"dp [m]", env_.dp},
          {"h [m]", env_.h},
          {"cfl", cfl_},
          {"time integration", "velocity Verlet, density drifted with the positions: one continuity and one momentum pass per step"},
          {"threads used", threads_used_},
          {"particles removed", loop_.n_removed},
          {"loop phases [s]",
           {{"integration", phase_seconds_[0]},
            {"cell sort", phase_seconds_[1]},
            {"neighbour lists", phase_seconds_[2]},
            {"configuration pass (continuity)", phase_seconds_[3]},
            {"force pass (walls, momentum)", phase_seconds_[4]}}},
          {"warnings", warnings_}};
}

}  // namespace geohazard::sph

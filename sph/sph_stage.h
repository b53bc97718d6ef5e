#pragma once
/// The SPH stage: builds the particles of a scene, composes its physics modules and carries the
/// state through time with the symplectic leapfrog (kick-drift-kick, one force evaluation per
/// step) under an adaptive time step, writing visual files, summaries, probes and checkpoints.

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/parameters.h"
#include "core/time_series.h"
#include "sph/cell_grid.h"
#include "sph/checkpoint.h"
#include "sph/geometry.h"
#include "sph/interaction.h"
#include "sph/module.h"
#include "sph/neighbour_list.h"
#include "sph/particles.h"
#include "sph/wall_guard.h"

namespace geohazard::sph {

class Probes;

/// Figures of a finished (or stopped) run.
struct StageResult {
  long steps = 0;            ///< steps taken in this run (after a restart: since the restart)
  double time = 0;           ///< simulated time reached [s]
  double wall_seconds = 0;   ///< wall time of the time loop [s]
  double setup_seconds = 0;  ///< wall time of the set-up [s]
  double output_seconds = 0; ///< wall time spent writing files inside the loop [s]
  std::size_t n_fluid = 0, n_wall = 0;
  double particle_steps_per_second = 0;  ///< all particles (fluid and wall) x steps / loop time
  int force_evaluations_per_step = 1;   ///< momentum passes per step
  int neighbour_passes_per_step = 3;    ///< list build, continuity pass, momentum pass
  double bytes_per_particle = 0;
  double initial_dt = 0, min_dt = 0, max_dt = 0;  ///< [s]
  std::string termination = "end_time";          ///< end_time, max_steps, interrupted
  /// The runout line of the end of the run (sph/runout.h), empty when no body carries initial
  /// positions; sph/deposit_profile.csv is written with it.
  std::string runout;
};

class SphStage {
 public:
  /// Declares the keys of sph.*, geometry.*, output.*, probes.* and of every module.
  static void declare_parameters(core::ParameterSchema& schema);

  /// Reads and checks the scene, builds the particles; throws InputError.
  explicit SphStage(const core::Parameters& prm);
  ~SphStage();

  /// Runs to the end time, writing into output_dir (created beforehand by the caller);
  /// restart_file continues from a checkpoint. Throws NumericalError on blow-up (after a last
  /// checkpoint and visual file).
  StageResult run(const std::string& output_dir, const std::string& restart_file = "");

  /// Reads a checkpoint into the stage so that the next run() continues from it; called before
  /// the output directory is touched, so a broken checkpoint leaves nothing behind. Throws
  /// InputError naming the file.
  /// A damaged checkpoint of a series (state/checkpoint_NNNNNNNN.h5) gives way to the newest
  /// earlier one that reads, with a warning naming both.
  void restore(const std::string& checkpoint_file);
  /// The checkpoint restore() read (empty before).
  const std::string& restored_from() const { return restored_from_; }

  std::vector<std::string> modules() const;
  std::vector<std::string> fields() const;
  /// The particles of the first body (the only one of a one-module scene).
  const ParticleSet& particles() const { return bodies_.front().particles; }
  /// Bodies: one per module of sph.modules, named by its module, in that order.
  std::size_t n_bodies() const { return bodies_.size(); }
  const std::string& body_name(std::size_t k) const { return bodies_[k].name; }
  const ParticleSet& particles(std::size_t k) const { return bodies_[k].particles; }
  const Module& module(std::size_t k) const { return *bodies_[k].module; }
  const Environment& environment() const { return env_; }
  const TankGeometry& geometry() const { return geometry_; }
  const core::TimeSeries& summary() const { return summary_; }
  /// Resolved module settings, warnings and figures for run.json.
  nlohmann::json report() const;
  /// Turns the progress line off (verification drivers run many small cases).
  void set_progress(bool on) { progress_ = on; }

  /// Receives the particles (of the first body; the others through particles(k)) at a
  /// requested time [s] of the run; must not change them.
  using Observer = std::function<void(double time, const ParticleSet& particles)>;
  /// Makes run() call observer once for each of times [s], with that time and the
  /// state after the first step that reaches it (less than one step later; the rule of the
  /// visual files, so the state is the one they hold). Lets a driver measure intermediate
  /// states of one run without reading files back or stopping it, which would change the step
  /// sequence. Times already passed when run() starts (a restart) are skipped.
  void observe(std::vector<double> times, Observer observer);
  /// The time the run has reached [s] (an observer's state is at this time).
  double time() const { return loop_.time; }

 private:
  void setup_output(const std::string& output_dir, bool restart);
  void compute_forces();
  /// Re-sorts the particles by cell and rebuilds the neighbour lists; returns newly removed.
  std::size_t sort_and_search();
  double compute_time_step();
  void advance(double dt);
  void watch(long step);
  void write_outputs(bool force);
  /// One warning each for the particles removed and those put back on a wall surface since
  /// the last visual file, with the running totals (a flood of one line per step is what a
  /// user cannot read).
  void report_events();
  void write_visual();
  void write_visual_body(std::size_t k);
  void write_summary_row();
  /// Every body's particle set, in body order.
  std::vector<const ParticleSet*> moving_sets() const;
  /// Writes sph/deposit_profile.csv and returns the runout line (StageResult::runout).
  std::string runout_report() const;
  void write_checkpoint_file();
  /// Calls the observer for every requested time the loop has reached.
  void notify_observer();

  const core::Parameters& prm_;
  std::string scene_name_;
  Environment env_;
  TankGeometry geometry_;
  /// A body: a particle set of its own (its moving particles and its copy of the walls) with
  /// its module, cell grid and neighbour lists (docs/design.md, "SPH bodies").
  struct Body {
    std::string name;
    ParticleSet particles;
    CellGrid grid;
    NeighbourList neighbours;
    std::unique_ptr<Module> module;
  };
  std::vector<Body> bodies_;
  /// An interaction between bodies a and b, with its cross lists.
  struct Pair {
    std::size_t a, b;
    std::unique_ptr<Interaction> interaction;
    CrossLists lists;
  };
  std::vector<Pair> pairs_;
  std::size_t probe_body_ = 0;  ///< the body the probes sample
  /// Fills the bodies from the geometry: one body fills directly; several share one fill of
  /// every source (materials of all modules in one table) that is split by material
  /// (sph/bodies.cc).
  void fill_bodies(const std::vector<std::string>& names);
  /// Refuses (InputError on sph.dp) sources whose particles cannot fit in the machine's memory
  /// even at a floor of bytes per particle, before anything is filled (sph/bodies.cc).
  void check_particle_memory() const;
  /// Creates the interactions of sph.interactions (all: every pair whose modules have one) and
  /// allocates the fields they need (sph/bodies.cc, as fill_bodies).
  void setup_interactions();
  std::unique_ptr<Probes> probes_;
  LoopState loop_;
  double end_time_, cfl_;
  long max_steps_;
  /// sph.stop_kinetic_fraction: the run ends when the kinetic energy of a summary row (of the
  /// runout bodies, stop_energy_column_) falls below this fraction of the largest one so far
  /// (0: off) [-].
  double stop_kinetic_fraction_ = 0;
  double peak_kinetic_ = 0;  ///< largest kinetic energy of the summary rows [J/m or J]
  /// The summary column whose kinetic energy sph.stop_kinetic_fraction watches: that of the
  /// runout bodies (those that carry initial positions, the soil) when there are any, else
  /// that of all bodies (column 3); set with the columns.
  std::size_t stop_energy_column_ = 3;
  double dt_collapse_ratio_;
  double speed_limit_ = 0;
  bool progress_ = true;
  bool dt_warned_ = false;
  bool restored_ = false;
  std::string restored_from_;
  int threads_used_ = 1;
  long min_per_thread_ = 2000;

  // Output settings and state.
  std::string output_dir_;
  double visual_interval_, summary_interval_, probe_interval_;
  long checkpoint_steps_, checkpoints_kept_;
  double checkpoint_wall_seconds_;
  std::vector<Field> visual_fields_;
  bool visual_ids_ = true, visual_kinds_ = false, visual_walls_ = false;
  long deposit_thickness_ = 2;             ///< particles, for the deposit front of summary.csv
  core::TimeSeries summary_;
  std::vector<std::string> checkpoints_written_;
  double output_seconds_ = 0;
  double phase_seconds_[5] = {0, 0, 0, 0, 0};  ///< integration, sort, lists, config., forces [s]
  double last_checkpoint_wall_ = 0;
  nlohmann::json warnings_ = nlohmann::json::array();
  /// Events of the loop counted between two reports (report_events), one warning each.
  struct EventTally {
    std::int64_t pending = 0;  ///< since the last report
    long first_step = 0;       ///< first step of those
    double first_time = 0;     ///< its time [s]
    void add(std::size_t n, long step, double time) {
      if (n == 0) return;
      if (pending == 0) {
        first_step = step;
        first_time = time;
      }
      pending += static_cast<std::int64_t>(n);
    }
  };
  EventTally removals_, put_backs_;
  std::unique_ptr<WallGuard> wall_guard_;

  std::vector<double> observe_times_;  ///< [s]
  Observer observer_;
  std::size_t next_observation_ = 0;
};

}  // namespace geohazard::sph

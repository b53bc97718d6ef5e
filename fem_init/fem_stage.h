#pragma once
/// The FEM initialisation stage of a scene: loads the site mesh, finds the pore pressures and
/// the geostatic stresses, and writes them (out/<scene>/fem/). Free of deal.II headers so that
/// pipelines/ and the tests can hold it without compiling deal.II.

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "core/parameters.h"

namespace geohazard::fem_init {

/// Initialises MPI (and p4est, Trilinos) once per process if nobody did; needed before any
/// distributed triangulation exists. Safe to call repeatedly.
void ensure_mpi();
/// Rank of this process in MPI_COMM_WORLD (0 without MPI).
int mpi_rank();
/// Number of processes (1 without MPI).
int mpi_size();
/// Waits for every process (no-op without MPI).
void mpi_barrier();
/// Finalises what ensure_mpi() started (no-op otherwise). Must run before static destruction,
/// which frees deal.II's vector pools that MPI finalisation still uses.
void finalize_mpi();

/// Calls finalize_mpi() when it goes out of scope: one at the top of main().
struct MpiGuard {
  MpiGuard() = default;
  ~MpiGuard() { finalize_mpi(); }
  MpiGuard(const MpiGuard&) = delete;
  MpiGuard& operator=(const MpiGuard&) = delete;
};

class FemStage {
 public:
  /// Declares the keys of section `fem`.
  static void declare_parameters(core::ParameterSchema& schema);

  /// Reads the settings and loads the mesh, checking every named group against it; throws
  /// core::InputError (nothing is written).
  explicit FemStage(const core::Parameters& prm);
  ~FemStage();

  /// The mesh file fem.mesh names, resolved against the scene's folder (.geo, .msh or a survey
  /// profile .csv, which the constructor meshes and run() writes as fem/NAME.geo and .msh).
  const std::string& mesh_file() const;
  /// The scene keys the state is made from (JSON), written into fem/fem_state.h5 by run().
  void set_state_keys(const std::string& json);

  /// "materials: ..., cells, dofs" lines for `geohazard check`.
  std::string describe() const;
  /// Solves and writes output_dir/fem/fem.pvd and its .vtu files; returns the stage record of
  /// run.json (cells, DoFs, wall times, integral measures of the fields).
  nlohmann::ordered_json run(const std::string& output_dir);

  /// Effective stress at the quadrature points of the locally owned cells after run(): x, y
  /// [m], sigma'_xx, yy, zz, xy [Pa], p [Pa]: 7 numbers per point (verification and tests).
  std::vector<double> quadrature_stresses() const;
  /// Total head at the locally owned nodes of the seepage mesh after run(): x, y [m], h [m]: 3
  /// numbers per node; empty without steady seepage (verification and tests).
  std::vector<double> nodal_heads() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace geohazard::fem_init

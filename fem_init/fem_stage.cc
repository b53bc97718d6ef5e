#include "fem_init/fem_stage.h"

#include <deal.II/base/mpi.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/mapping_q1.h>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <sstream>

#include "core/clock.h"
#include "core/error.h"
#include "core/files.h"
#include "core/log.h"
#include "fem_init/fem_output.h"
#include "fem_init/geostatic.h"
#include "fem_init/seepage.h"
#include "meshes/profile.h"
#include "meshes/profile_mesh.h"
#include "meshes/site_mesh.h"

namespace geohazard::fem_init {

using namespace dealii;

namespace {
std::unique_ptr<Utilities::MPI::MPI_InitFinalize> g_mpi;

using core::seconds_since;

/// A survey profile as fem.mesh: the .geo and .msh meshed from it, in a private temporary
/// folder until run() copies them under fem/; the folder goes with the stage.
struct SurveyMesh {
  std::string csv, geo, msh, dir;
  double mesh_size = 0;
  std::size_t cells = 0;
  SurveyMesh() = default;
  SurveyMesh(const SurveyMesh&) = delete;
  SurveyMesh& operator=(const SurveyMesh&) = delete;
  ~SurveyMesh() {
    std::error_code ec;
    if (!dir.empty()) std::filesystem::remove_all(dir, ec);
  }

  /// Meshes csv as `geohazard mesh` does, at its mesh_size times size_factor; nothing is
  /// written in the scene's output before run(). Throws InputError naming fem.mesh.
  void make(const std::string& file, double size_factor, const std::string& scene) {
    namespace fs = std::filesystem;
    const meshes::Profile profile = meshes::read_profile(file);
    if (profile.mesh_size <= 0)
      throw core::InputError(scene, "fem.mesh",
                             file + " gives no mesh size: add '# mesh_size = H' to the profile");
    static int counter = 0;
    dir = (fs::temp_directory_path() /
           ("geohazard-mesh-" + std::to_string(getpid()) + "-" + std::to_string(counter++)))
              .string();
    fs::create_directories(dir);
    meshes::ProfileMeshOptions options;
    options.mesh_size = profile.mesh_size * size_factor;
    options.output = (fs::path(dir) / (fs::path(file).stem().string() + ".geo")).string();
    const meshes::ProfileMeshSummary summary = meshes::mesh_profile(file, options);
    csv = file;
    geo = summary.geo;
    msh = summary.msh;
    mesh_size = summary.mesh_size;
    cells = summary.n_cells;
  }
};
}  // namespace

void ensure_mpi() {
  if (Utilities::MPI::job_supports_mpi()) return;
  static int argc = 1;
  static char name[] = "geohazard";
  static char* args[] = {name, nullptr};
  static char** argv = args;
  g_mpi = std::make_unique<Utilities::MPI::MPI_InitFinalize>(argc, argv, 1);
}

int mpi_rank() {
  return Utilities::MPI::job_supports_mpi() ? Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) : 0;
}

int mpi_size() {
  return Utilities::MPI::job_supports_mpi() ? Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) : 1;
}

void mpi_barrier() {
  if (Utilities::MPI::job_supports_mpi()) MPI_Barrier(MPI_COMM_WORLD);
}

void finalize_mpi() { g_mpi.reset(); }

struct FemStage::Impl {
  FemSettings settings;
  meshes::GmshMesh mesh;
  std::unique_ptr<parallel::distributed::Triangulation<2>> tria;
  std::map<unsigned, MaterialProperties> materials;
  std::map<unsigned, Support> supports;
  std::unique_ptr<Geostatic> geostatic;
  std::unique_ptr<Seepage> seepage;
  std::map<unsigned, HydraulicBoundary> hydraulic;  ///< by boundary id
  std::map<unsigned, std::string> boundary_names;   ///< by boundary id
  /// The trigger's second seepage (fem.seepage.trigger_boundaries): conditions and names.
  std::unique_ptr<Seepage> trigger;
  std::map<unsigned, HydraulicBoundary> trigger_hydraulic;
  std::map<unsigned, std::string> trigger_names;
  double mesh_seconds = 0;
  SurveyMesh survey;  ///< fem.mesh as a survey profile
};

void FemStage::declare_parameters(core::ParameterSchema& schema) {
  fem_init::declare_parameters(schema);
}

FemStage::FemStage(const core::Parameters& prm) : impl_(std::make_unique<Impl>()) {
  const auto t0 = std::chrono::steady_clock::now();
  Impl& m = *impl_;
  m.settings = read_settings(prm);
  meshes::MeshingOptions meshing;
  meshing.size_factor = m.settings.size_factor;
  try {
    if (std::filesystem::path(m.settings.mesh_file).extension() == ".csv") {
      m.survey.make(m.settings.mesh_file, m.settings.size_factor, m.settings.scene_file);
      m.mesh = meshes::read_gmsh(m.survey.msh, "");
      m.mesh.file = m.settings.mesh_file;  // messages name the profile, not the temporary mesh
    } else {
      m.mesh = meshes::read_gmsh(m.settings.mesh_file, "", meshing);
    }
  } catch (const core::InputError& e) {
    throw core::InputError(m.settings.scene_file, "fem.mesh", e.what());
  }
  // Every named group must exist in the mesh, and every material region must have properties.
  for (const auto& mat : m.settings.materials)
    m.materials[m.mesh.material_id(mat.name, m.settings.scene_file, "fem.materials")] = mat;
  for (const auto& [name, id] : m.mesh.materials)
    if (!m.materials.count(id))
      throw core::InputError(m.settings.scene_file, "fem.materials",
                             "physical surface '" + name + "' of " + m.mesh.file +
                                 " has no properties");
  for (const auto& [name, support] : m.settings.supports)
    m.supports[m.mesh.boundary_id(name, m.settings.scene_file, "fem.boundaries")] = support;
  for (const auto& [name, level] : m.settings.water_loads)
    m.settings.water_load_ids[m.mesh.boundary_id(name, m.settings.scene_file, "fem.water_loads")] =
        level;
  for (const auto& [name, b] : m.settings.seepage.boundaries) {
    const unsigned id = m.mesh.boundary_id(name, m.settings.scene_file, "fem.seepage.boundaries");
    m.hydraulic[id] = b;
    m.boundary_names[id] = name;
  }
  if (!m.settings.seepage.trigger_boundaries.empty()) {
    m.trigger_hydraulic = m.hydraulic;
    m.trigger_names = m.boundary_names;
    for (const auto& [name, b] : m.settings.seepage.trigger_boundaries) {
      const unsigned id =
          m.mesh.boundary_id(name, m.settings.scene_file, "fem.seepage.trigger_boundaries");
      m.trigger_hydraulic[id] = b;
      m.trigger_names[id] = name;
    }
  }

  ensure_mpi();  // after the input checks: MPI start-up takes a second or two
  m.tria = std::make_unique<parallel::distributed::Triangulation<2>>(MPI_COMM_WORLD);
  try {
    meshes::create_triangulation(m.mesh, *m.tria);
  } catch (const core::InputError& e) {
    throw core::InputError(m.settings.scene_file, "fem.mesh", e.what());
  }
  m.tria->refine_global(m.settings.refinements);
  m.geostatic = std::make_unique<Geostatic>(*m.tria, m.settings, m.materials, m.supports);
  m.mesh_seconds = seconds_since(t0);
}

FemStage::~FemStage() = default;

const std::string& FemStage::mesh_file() const { return impl_->settings.mesh_file; }

void FemStage::set_state_keys(const std::string& json) { impl_->settings.state_keys = json; }

std::string FemStage::describe() const {
  std::ostringstream out;
  const Impl& m = *impl_;
  out << "stage fem\n  mesh: " << m.mesh.file << " (" << m.tria->n_global_active_cells()
      << " cells after " << m.settings.refinements << " refinements)\n  materials:";
  for (const auto& [id, mat] : m.materials) out << ' ' << mat.name << " (id " << id << ")";
  out << "\n  boundaries:";
  for (const auto& [name, id] : m.mesh.boundaries) out << ' ' << name << " (id " << id << ")";
  out << "\n  geostatic: "
      << (m.settings.method == GeostaticMethod::k0 ? "K0 procedure"
          : m.settings.any_plastic()               ? "elasto-plastic gravity loading"
                                                   : "elastic gravity loading")
      << ", pore pressure "
      << (m.settings.pore_pressure == PorePressureModel::hydrostatic ? "hydrostatic"
          : m.settings.pore_pressure == PorePressureModel::seepage   ? "steady seepage"
                                                                       : "none")
      << (m.settings.factor_of_safety.enabled ? "\n  factor of safety: strength reduction" : "")
      << '\n';
  return out.str();
}

namespace {
/// p = rho_w g (z_w - y) below the water table, 0 above, at the quadrature points.
std::vector<double> hydrostatic_pore_pressure(const Triangulation<2>& tria,
                                              const Quadrature<2>& quadrature,
                                              const FemSettings& s) {
  std::vector<double> p(tria.n_active_cells() * quadrature.size(), 0.0);
  if (s.pore_pressure != PorePressureModel::hydrostatic) return p;
  const MappingQ1<2> mapping;  // FEValues keeps pointers to the mapping and element
  const FE_Q<2> linear(1);
  FEValues<2> fv(mapping, linear, quadrature, update_quadrature_points);
  for (const auto& cell : tria.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    fv.reinit(cell);
    for (unsigned q = 0; q < quadrature.size(); ++q)
      p[cell->active_cell_index() * quadrature.size() + q] =
          s.water_density * s.gravity * std::max(0.0, s.water_table - fv.quadrature_point(q)[1]);
  }
  return p;
}
}  // namespace

namespace {
/// Largest geostatic displacement as a share of the mesh's height, with a warning above
/// small_strain_limit: the stiffness is then too small for the weight, the small-strain state
/// belongs to a configuration the ground does not keep, and the SPH stage will move from it.
constexpr double small_strain_limit = 0.05;

double warn_beyond_small_strain(const Triangulation<2>& tria, const Geostatic& geostatic) {
  double lowest = 1e300, highest = -1e300;
  for (const auto& cell : tria.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    for (unsigned v = 0; v < cell->n_vertices(); ++v) {
      lowest = std::min(lowest, cell->vertex(v)[1]);
      highest = std::max(highest, cell->vertex(v)[1]);
    }
  }
  const MPI_Comm comm = tria.get_communicator();
  const double height = Utilities::MPI::max(highest, comm) - Utilities::MPI::min(lowest, comm);
  const double u_max = geostatic.summary().max_displacement;
  const double share = height > 0 ? u_max / height : 0.0;
  if (share > small_strain_limit) {
    std::ostringstream m;
    m << "fem: the geostatic displacement reaches " << u_max << " m, " << 100 * share
      << " % of the mesh's height of " << height << " m, beyond small strain (more than "
      << 100 * small_strain_limit << " %): Young's modulus in fem.materials is small for the "
      << "weight it carries. The stress is that of the undeformed ground, which will not stay "
         "at rest in the SPH stage";
    core::Log::warning(m.str());
  }
  return share;
}
}  // namespace

nlohmann::ordered_json FemStage::run(const std::string& output_dir) {
  Impl& m = *impl_;
  const auto t0 = std::chrono::steady_clock::now();
  double seepage_seconds = 0;
  if (m.settings.pore_pressure == PorePressureModel::seepage) {
    m.seepage = std::make_unique<Seepage>(*m.tria, m.settings, m.materials, m.hydraulic,
                                          m.boundary_names);
    m.seepage->run();
    m.geostatic->set_pore_pressure(m.seepage->pore_pressure(m.geostatic->quadrature()));
    seepage_seconds = seconds_since(t0);
  } else {
    m.geostatic->set_pore_pressure(
        hydrostatic_pore_pressure(*m.tria, m.geostatic->quadrature(), m.settings));
  }
  m.geostatic->run();
  const double solve_seconds = seconds_since(t0) - seepage_seconds;
  const double displacement_share = warn_beyond_small_strain(*m.tria, *m.geostatic);
  // The trigger: a second steady seepage whose pore pressure the runout starts with; the
  // geostatic state above stays the one of the first.
  std::vector<double> trigger_pressure;
  double trigger_seconds = 0, largest_rise = 0;
  if (!m.trigger_hydraulic.empty()) {
    const auto t3 = std::chrono::steady_clock::now();
    core::Log::info("fem: the trigger's seepage (fem.seepage.trigger_boundaries)");
    m.trigger = std::make_unique<Seepage>(*m.tria, m.settings, m.materials, m.trigger_hydraulic,
                                          m.trigger_names);
    m.trigger->run();
    trigger_pressure = m.trigger->pore_pressure(m.geostatic->quadrature());
    const auto& initial = m.geostatic->pore_pressure();
    for (std::size_t k = 0; k < trigger_pressure.size(); ++k)
      largest_rise = std::max(largest_rise, trigger_pressure[k] - initial[k]);
    largest_rise = Utilities::MPI::max(largest_rise, m.tria->get_communicator());
    trigger_seconds = seconds_since(t3);
    std::ostringstream line;
    line << "fem: the trigger raises the pore pressure by up to " << largest_rise << " Pa";
    core::Log::info(line.str());
  }
  FactorOfSafety fos;
  double fos_seconds = 0;
  if (m.settings.factor_of_safety.enabled) {
    const auto t2 = std::chrono::steady_clock::now();
    fos = m.geostatic->factor_of_safety();
    fos_seconds = seconds_since(t2);
    std::ostringstream line;
    if (fos.bracketed)
      line << "factor of safety " << fos.value << " (stable at F = " << fos.stable_factor
           << ", fails at F = " << fos.failed_factor << ", " << fos.trials.size() << " trials)";
    else if (fos.stable_factor > 0)
      line << "factor of safety above " << fos.stable_factor << " (fem.factor_of_safety.max_factor)";
    else
      line << "factor of safety below " << fos.failed_factor;
    core::Log::info(line.str());
  }

  const auto t1 = std::chrono::steady_clock::now();
  const std::string dir = output_dir + "/fem";
  if (mpi_rank() == 0) {
    std::filesystem::create_directories(dir);
    // The survey profile's mesh, as `geohazard mesh` writes it, beside the fields it carries.
    for (const std::string& f : {m.survey.geo, m.survey.msh})
      if (!f.empty())
        std::filesystem::copy_file(f, dir + "/" + std::filesystem::path(f).filename().string(),
                                   std::filesystem::copy_options::overwrite_existing);
  }
  mpi_barrier();
  write_fields(dir, *m.geostatic, m.seepage.get(), m.trigger.get(),
               m.trigger ? &trigger_pressure : nullptr);
  std::map<unsigned, std::string> material_names;
  for (const auto& [id, mat] : m.materials) material_names[id] = mat.name;
  write_state(dir, *m.geostatic, m.seepage.get(), material_names, m.settings,
              m.settings.factor_of_safety.enabled ? &fos : nullptr,
              m.trigger ? &trigger_pressure : nullptr);
  if (m.settings.factor_of_safety.enabled && mpi_rank() == 0) {
    std::ostringstream csv;
    csv << "factor,stable,converged,load_fraction,increments,newton_iterations,step_cuts,"
           "cycles,max_displacement_m,yielding_share,stiffness_ratio,wall_s\n";
    csv.precision(10);
    for (const auto& t : fos.trials)
      csv << t.factor << ',' << (t.stable ? 1 : 0) << ',' << (t.converged ? 1 : 0) << ','
          << t.load_fraction << ','
          << t.increments << ',' << t.iterations << ',' << t.step_cuts << ',' << t.cycles << ','
          << t.max_displacement << ',' << t.yielding_share << ',' << t.stiffness_ratio << ','
          << t.seconds << '\n';
    core::write_file_atomically(dir + "/factor_of_safety.csv", csv.str());
  }
  if (m.seepage) {
    const auto line = m.seepage->phreatic_line();  // gathered on rank 0
    if (mpi_rank() == 0) {
      std::ostringstream csv;
      csv << "# points where the pressure head psi = 0 crosses a mesh edge, sorted by x\n"
             "x_m,z_m\n";
      csv.precision(10);
      for (const auto& p : line) csv << p[0] << ',' << p[1] << '\n';
      core::write_file_atomically(dir + "/phreatic_line.csv", csv.str());
    }
  }
  const double output_seconds = seconds_since(t1);

  const GeostaticSummary& s = m.geostatic->summary();
  nlohmann::ordered_json r;
  r["status"] = "finished";
  r["mpi ranks"] = mpi_size();
  r["geostatic method"] = m.settings.method == GeostaticMethod::k0 ? "k0" : "gravity";
  r["cells"] = s.n_cells;
  r["displacement dofs"] = s.n_dofs;
  r["cg iterations"] = s.cg_iterations;
  if (!s.plastic && s.cg_seconds > 0)
    r["wall time geostatic parts [s]"] = {{"setup", s.setup_seconds},
                                          {"assembly", s.assembly_seconds},
                                          {"amg", s.amg_seconds},
                                          {"cg", s.cg_seconds},
                                          {"stresses", s.stress_seconds}};
  if (s.plastic) {
    nlohmann::ordered_json pl;
    pl["load increments"] = s.load_increments;
    pl["newton iterations"] = s.newton_iterations;
    pl["halved increments"] = s.step_cuts;
    pl["increments given up on a residual cycle"] = s.cycles;
    pl["yielding share of quadrature points"] = s.yielding_share;
    r["elasto-plastic loading"] = pl;
  }
  if (m.settings.factor_of_safety.enabled) {
    nlohmann::ordered_json f;
    f["factor of safety"] = fos.value;
    f["bracketed"] = fos.bracketed;
    f["stable factor"] = fos.stable_factor;
    f["failed factor"] = fos.failed_factor;
    f["tolerance"] = m.settings.factor_of_safety.tolerance;
    f["trials"] = fos.trials.size();
    f["wall time [s]"] = fos_seconds;
    f["table"] = "fem/factor_of_safety.csv";
    r["strength reduction"] = f;
  }
  if (!m.survey.csv.empty())
    r["mesh from the survey profile"] = {
        {"profile", m.survey.csv},
        {"mesh size [m]", m.survey.mesh_size},
        {"cells", m.survey.cells},
        {"geo", "fem/" + std::filesystem::path(m.survey.geo).filename().string()},
        {"msh", "fem/" + std::filesystem::path(m.survey.msh).filename().string()}};
  r["wall time mesh [s]"] = m.mesh_seconds;
  r["wall time solve [s]"] = solve_seconds;
  if (m.seepage) {
    const SeepageSummary& q = m.seepage->summary();
    nlohmann::ordered_json sp;
    sp["head dofs"] = q.n_dofs;
    sp["method"] = m.settings.seepage.method == SeepageMethod::transient ? "transient"
                   : q.newton                                            ? "newton"
                                                                         : "picard";
    sp["iterations"] = q.iterations;
    sp["pseudo-time steps"] = q.time_steps;
    if (q.newton) {
      sp["newton steps"] = q.newton_steps;
      sp["line search halvings"] = q.line_search_cuts;
    }
    sp["last head change / head range"] = q.last_change;
    sp["wall time [s]"] = seepage_seconds;
    for (const auto& [name, inflow] : q.inflow) sp["inflow " + name + " [m^2/s]"] = inflow;
    sp["seepage face wetted length [m]"] = q.seepage_face_length;
    sp["seepage face exit height [m]"] = q.seepage_exit_height;
    sp["phreatic line"] = "fem/phreatic_line.csv";
    r["seepage"] = sp;
  }
  if (m.trigger) {
    const SeepageSummary& q = m.trigger->summary();
    nlohmann::ordered_json tr;
    tr["iterations"] = q.iterations;
    tr["last head change / head range"] = q.last_change;
    for (const auto& [name, inflow] : q.inflow) tr["inflow " + name + " [m^2/s]"] = inflow;
    tr["largest rise of the pore pressure [Pa]"] = largest_rise;
    tr["wall time [s]"] = trigger_seconds;
    tr["state dataset"] = "quadrature/pore_pressure_trigger";
    r["seepage trigger"] = tr;
  }
  r["wall time output [s]"] = output_seconds;
  r["area [m^2]"] = s.area;
  r["displacement L2 norm [m^2]"] = s.displacement_l2;
  r["max nodal displacement [m]"] = s.max_displacement;
  r["max nodal displacement / mesh height"] = displacement_share;
  r["integral stress_eff_xx [Pa m^2]"] = s.stress_integral[0];
  r["integral stress_eff_yy [Pa m^2]"] = s.stress_integral[1];
  r["integral stress_eff_zz [Pa m^2]"] = s.stress_integral[2];
  r["integral stress_eff_xy [Pa m^2]"] = s.stress_integral[3];
  r["integral pore_pressure [Pa m^2]"] = s.pore_pressure_integral;
  r["paraview"] = "fem/fem.pvd";
  r["state"] = "fem/fem_state.h5";
  return r;
}

std::vector<double> FemStage::nodal_heads() const {
  return impl_->seepage ? impl_->seepage->nodal_heads() : std::vector<double>{};
}

std::vector<double> FemStage::quadrature_stresses() const {
  std::vector<double> out;
  const Impl& m = *impl_;
  if (m.geostatic->effective_stress().empty()) return out;
  const Quadrature<2>& quadrature = m.geostatic->quadrature();
  const unsigned n_q = quadrature.size();
  const auto& sigma = m.geostatic->effective_stress();
  const auto& p = m.geostatic->pore_pressure();
  const MappingQ1<2> mapping;  // FEValues keeps pointers to the mapping and element
  const FE_Q<2> linear(1);
  FEValues<2> fv(mapping, linear, quadrature, update_quadrature_points);
  for (const auto& cell : m.tria->active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    fv.reinit(cell);
    const std::size_t base = cell->active_cell_index() * n_q;
    for (unsigned q = 0; q < n_q; ++q) {
      out.push_back(fv.quadrature_point(q)[0]);
      out.push_back(fv.quadrature_point(q)[1]);
      for (int k = 0; k < 4; ++k) out.push_back(sigma[base + q][k]);
      out.push_back(p[base + q]);
    }
  }
  return out;
}

}  // namespace geohazard::fem_init

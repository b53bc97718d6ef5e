// Malformed scenes and command lines: `geohazard run` must end with exit status 2, print a
// message that names the problem (the file and the key or line), and write nothing. Each case
// runs the real binary in a fresh working directory and compares a snapshot of that directory
// before and after, so a stray output directory, run.json or half-written file fails the case.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/hdf5_file.h"

namespace fs = std::filesystem;

namespace {

const std::string bad_scenes = std::string(GEOHAZARD_TEST_DATA) + "/scenes/bad";

/// Files a case puts into its working directory before the run.
enum class Prepare {
  non_empty_output,       ///< out/keep.txt: a previous run's output
  regular_file,           ///< file.txt, a regular file used where a directory is expected
  read_only_directory,    ///< locked/ without write permission (skipped as root)
  text_checkpoint,        ///< x.h5 holding text, not HDF5
  foreign_hdf5,           ///< other.h5: valid HDF5, not a checkpoint
  checkpoint_3d,          ///< cp3d.h5: a checkpoint header of a 3D run
  incomplete_checkpoint,  ///< empty.h5: a 2D checkpoint header without particle arrays
  yaml_scene,             ///< scene.yaml: the reference scene under an unknown extension
};

/// One malformed input. In args and output, {work} stands for the case's working directory.
struct BadCase {
  std::string name;                   ///< test name
  std::string scene;                  ///< file in tests/scenes/bad, or a path with {work}
  std::vector<std::string> expected;  ///< substrings stderr must contain
  std::vector<std::string> args;      ///< extra arguments after the scene
  std::vector<Prepare> setup;
  std::string output = "{work}/out";  ///< --output argument
  bool names_scene = true;            ///< the message names the scene file
  bool cli_parse = false;             ///< rejected by the option parser (no "error: " prefix)
  /// Known issue: pipelines/scene.cc creates the output directory before SphStage::run reads
  /// the --restart checkpoint, so a broken checkpoint leaves an empty directory behind. The
  /// case still requires that nothing is written into it; drop the flag once Scene::run opens
  /// the checkpoint before create_output_directory().
  bool leaves_empty_output = false;

  BadCase with_args(std::vector<std::string> a) const {
    BadCase c = *this;
    c.args = std::move(a);
    return c;
  }
  BadCase with_setup(std::vector<Prepare> s) const {
    BadCase c = *this;
    c.setup = std::move(s);
    return c;
  }
  BadCase with_output(std::string o) const {
    BadCase c = *this;
    c.output = std::move(o);
    return c;
  }
  /// For failures that concern the command line, not the scene file.
  BadCase cli() const {
    BadCase c = *this;
    c.names_scene = false;
    return c;
  }
  BadCase parse_error() const {
    BadCase c = cli();
    c.cli_parse = true;
    return c;
  }
  BadCase empty_output_left() const {
    BadCase c = *this;
    c.leaves_empty_output = true;
    return c;
  }
};

/// Names the case in gtest's output instead of dumping the struct's bytes.
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

BadCase scene(std::string name, std::string file, std::vector<std::string> expected) {
  BadCase c;
  c.name = std::move(name);
  c.scene = std::move(file);
  c.expected = std::move(expected);
  return c;
}

/// A failure of the command line around the valid reference scene.
BadCase command(std::string name, std::vector<std::string> args,
                std::vector<std::string> expected) {
  return scene(std::move(name), "reference.prm", std::move(expected))
      .with_args(std::move(args))
      .cli();
}

// Line numbers count the comment line at the top of each .prm file.
const std::vector<BadCase> cases = {
    // Keys, sections and values of .prm scenes (messages from deal.II's ParameterHandler).
    scene("unknown_key", "unknown_key.prm", {"Line <14>", "densty"}),
    scene("misspelled_section", "misspelled_section.prm", {"Line <18>", "geometri"}),
    scene("negative_density", "negative_density.prm", {"Line <14>", "density", "-1000"}),
    scene("cfl_above_one", "cfl_above_one.prm", {"Line <12>", "cfl", "1.5"}),
    scene("text_for_number", "text_for_number.prm", {"Line <11>", "end_time", "ten"}),
    scene("integer_expected", "integer_expected.prm", {"Line <8>", "dimension", "2.5"}),
    scene("unknown_kernel", "unknown_kernel.prm", {"Line <13>", "gaussian"}),
    scene("unknown_module", "unknown_module.prm", {"Line <10>", "lava"}),
    scene("soil_dilation_above_friction", "soil_dilation_above_friction.prm",
          {"sph.soil.dilation_angle", "friction angle"}),
    scene("soil_with_water", "soil_with_water.prm",
          {"geometry.fluid_materials", "no source fills the water body"}),
    scene(
        "bodies_overlap", "bodies_overlap.prm",
        {"geometry.fluid", "block 1 (body soil) and geometry.fluid block 2 (body water) overlap"}),
    scene("interaction_unknown_body", "interaction_unknown_body.prm",
          {"sph.interactions", "unknown body 'sand'"}),
    scene("probe_unknown_body", "probe_unknown_body.prm", {"probes.body", "no body 'pond'"}),
    scene("soil_missing_stress_file", "soil_missing_stress_file.prm", {"/nonexistent/stress.h5"})
        .cli(),
    scene("soil_poisson_out_of_range", "soil_poisson_out_of_range.prm",
          {"Line <22>", "poisson_ratio", "0.5"}),
    scene("unknown_output_field", "unknown_output_field.prm", {"Line <26>", "temperature"}),
    scene("unbalanced_end", "unbalanced_end.prm", {"Line <6>", "no subsection to leave"}),
    scene("unclosed_subsection", "unclosed_subsection.prm",
          {"unequal numbers of 'subsection' and 'end'"}),
    scene("missing_set", "missing_set.prm", {"Line <9>", "dp = 0.1"}),
    // The consolidating pore water (two-phase soil) and the surface load.
    scene("hydraulic_conductivity_zero", "consolidating_column.prm",
          {"sph.soil.hydraulic_conductivity", "'0'", "1e-15"})
        .with_args({"--set", "sph.soil.hydraulic_conductivity=0"})
        .cli(),
    scene("consolidating_without_bulk_modulus", "consolidating_column.prm",
          {"sph.soil.pore_fluid_bulk_modulus", "consolidating"})
        .with_args({"--set", "sph.soil.pore_pressure=consolidating", "--set",
                    "sph.soil.pore_fluid_bulk_modulus=0"}),
    scene("surface_pressure_friction_wall", "consolidating_column.prm",
          {"sph.soil.surface_pressure", "friction"})
        .with_args({"--set", "sph.soil.wall_condition=friction"}),
    scene("wall_friction_time_without_friction", "consolidating_column.prm",
          {"sph.soil.wall_friction_time", "wall_condition = friction"})
        .with_args({"--set", "sph.soil.wall_friction_time=0.01"}),
    scene("surface_pore_pressure_impermeable_surface", "consolidating_column.prm",
          {"sph.soil.surface_pore_pressure", "drained_surface = true"})
        .with_args({"--set", "sph.soil.drained_surface=false", "--set",
                    "sph.soil.surface_pore_pressure=1e4"}),
    scene("retention_n_not_above_one", "consolidating_column.prm",
          {"sph.soil.g_n", "must exceed 1"})
        .with_args({"--set", "sph.soil.retention=van_genuchten", "--set", "sph.soil.g_n=1"}),
    // The mu(I) rheology of the soil cone.
    scene("mu_i_without_drucker_prager", "consolidating_column.prm",
          {"sph.soil.rheology", "model = drucker_prager"})
        .with_args({"--set", "sph.soil.rheology=mu_i", "--set", "sph.soil.model=mohr_coulomb",
                    "--set", "sph.soil.grain_diameter=0.001", "--set",
                    "sph.soil.limiting_friction_angle=60"}),
    scene("mu_i_without_grain_diameter", "consolidating_column.prm",
          {"sph.soil.grain_diameter", "d > 0"})
        .with_args({"--set", "sph.soil.rheology=mu_i", "--set", "sph.soil.model=drucker_prager",
                    "--set", "sph.soil.limiting_friction_angle=60"}),
    scene("mu_i_limit_below_static_friction", "consolidating_column.prm",
          {"sph.soil.limiting_friction_angle", "must exceed the peak friction angle"})
        .with_args({"--set", "sph.soil.rheology=mu_i", "--set", "sph.soil.model=drucker_prager",
                    "--set", "sph.soil.grain_diameter=0.001", "--set",
                    "sph.soil.limiting_friction_angle=10"}),
    scene("porosity_outside_0_1", "porosity_outside.prm", {"Line <17>", "porosity", "1.5"}),
    scene("rainfall_without_retention", "consolidating_column.prm",
          {"sph.soil.retention", "rainfall needs the retention law"})
        .with_args({"--set", "sph.soil.rainfall=1e-6"}),
    scene("drained_walls_box_incomplete", "consolidating_column.prm",
          {"sph.soil.drained_walls", "0, 0, 1: head 0", "4 coordinates"})
        .with_args({"--set", "sph.soil.drained_walls=0, 0, 1: head 0"}),
    scene("drained_walls_on_no_wall", "consolidating_column.prm",
          {"sph.soil.drained_walls", "box 1", "no wall particle"})
        .with_args({"--set", "sph.soil.drained_walls=0.05, 0.3, 0.15, 0.4: head 0"}),
    scene("drained_walls_no_head", "consolidating_column.prm",
          {"sph.soil.drained_walls", "': head H'"})
        .with_args({"--set", "sph.soil.drained_walls=0, 0, 1, 1: level 2"}),
    scene("anisotropy_out_of_range", "consolidating_column.prm",
          {"sph.soil.vertical_hydraulic_conductivity", "outside [0.01, 100]"})
        .with_args({"--set", "sph.soil.hydraulic_conductivity=1e-5", "--set",
                    "sph.soil.vertical_hydraulic_conductivity=1e-8"}),
    // The solute transport module.
    scene("transport_transverse_above_longitudinal", "transport_strip.prm",
          {"sph.transport.transverse_dispersivity", "exceeds alpha_L"})
        .with_args({"--set", "sph.transport.transverse_dispersivity=0.1"}),
    scene("transport_no_transverse_dispersion", "transport_strip.prm",
          {"sph.transport.transverse_dispersivity", "no transverse"})
        .with_args({"--set", "sph.transport.longitudinal_dispersivity=0.1", "--set",
                    "sph.transport.molecular_diffusion=0"}),
    scene("transport_boundary_on_no_wall", "transport_strip.prm",
          {"sph.transport.boundaries", "box 1", "no wall particle"})
        .with_args({"--set", "sph.transport.boundaries=0.1, 0.01, 0.2, 0.02: fixed 1"}),
    scene("transport_boundary_unknown_kind", "transport_strip.prm",
          {"sph.transport.boundaries", "': fixed C' or ': open C'"})
        .with_args({"--set", "sph.transport.boundaries=-1, -1, 0, 1: inflow 1"}),
    scene("transport_boundary_negative", "transport_strip.prm",
          {"sph.transport.boundaries", "below 0"})
        .with_args({"--set", "sph.transport.boundaries=-1, -1, 0, 1: fixed -1"}),
    scene("transport_series_times_decrease", "transport_strip.prm",
          {"sph.transport.boundaries", "must not decrease", "5 s after 10 s"})
        .with_args({"--set", "sph.transport.boundaries=-1, -1, 0.00001, 1: fixed 1 @ 10, 0 @ 5"}),
    scene("transport_series_point_malformed", "transport_strip.prm",
          {"sph.transport.boundaries", "series point", "'C @ t'"})
        .with_args({"--set", "sph.transport.boundaries=-1, -1, 0.00001, 1: fixed 1 @ 0, 0.5"}),
    scene("transport_series_negative", "transport_strip.prm",
          {"sph.transport.boundaries", "below 0"})
        .with_args({"--set", "sph.transport.boundaries=-1, -1, 0.00001, 1: fixed 1 @ 0, -0.5 @ 9"}),
    scene("transport_series_three_at_one_time", "transport_strip.prm",
          {"sph.transport.boundaries", "three series points at 5 s"})
        .with_args(
            {"--set", "sph.transport.boundaries=-1, -1, 0.00001, 1: fixed 1 @ 5, 0 @ 5, 1 @ 5"}),
    scene("transport_flow_through_a_wall", "transport_strip.prm",
          {"sph.transport.darcy_flux", "crosses the impermeable wall"})
        .with_args({"--set", "sph.transport.boundaries="}),
    scene("transport_source_outside_the_medium", "transport_strip.prm",
          {"sph.transport.sources", "more than one spacing"})
        .with_args({"--set", "sph.transport.sources=0.5, 0.02, 1e-7"}),
    scene("transport_darcy_without_a_head", "transport_strip.prm",
          {"sph.transport.heads", "needs a box of walls at a head"})
        .with_args({"--set", "sph.transport.flow=darcy", "--set", "sph.transport.darcy_flux=0, 0"}),
    scene("transport_heads_without_darcy", "transport_strip.prm",
          {"sph.transport.heads", "need flow = darcy"})
        .with_args({"--set", "sph.transport.heads=-1, -1, 0.00001, 1: head 1"}),
    scene("transport_darcy_with_a_uniform_flux", "transport_strip.prm",
          {"sph.transport.darcy_flux", "computes the flux from the heads"})
        .with_args({"--set", "sph.transport.flow=darcy", "--set",
                    "sph.transport.heads=-1, -1, 0.00001, 1: head 1"}),
    scene("transport_unsaturated_without_darcy", "transport_strip.prm",
          {"sph.transport.retention", "needs flow = darcy"})
        .with_args({"--set", "sph.transport.retention=gardner"}),
    scene("transport_van_genuchten_n_one", "transport_strip.prm",
          {"sph.transport.g_n", "must exceed 1"})
        .with_args({"--set", "sph.transport.flow=darcy", "--set", "sph.transport.darcy_flux=0, 0",
                    "--set", "sph.transport.heads=-1, -1, 0.00001, 1: head 1", "--set",
                    "sph.transport.retention=van_genuchten", "--set", "sph.transport.g_n=1"}),
    // Checks of the SPH stage, its geometry and its probes.
    scene("cfl_zero", "cfl_zero.prm", {"sph.cfl", "larger than 0"}),
    scene("end_time_zero", "end_time_zero.prm", {"sph.end_time", "larger than 0"}),
    scene("no_stage", "no_stage.prm", {"scene.stages", "no stage"}),
    scene("dp_larger_than_domain", "dp_larger_than_domain.prm", {"sph.dp", "larger than the tank"}),
    scene("tank_not_multiple_of_dp", "tank_not_multiple_of_dp.prm",
          {"geometry.tank", "1.05", "multiple of dp"}),
    scene("tank_wrong_dimension", "tank_wrong_dimension.prm", {"geometry.tank", "4 numbers"}),
    scene("tank_inverted", "tank_inverted.prm", {"geometry.tank", "upper corner"}),
    scene("wall_face_3d_only", "wall_face_3d_only.prm", {"geometry.walls", "front", "3D"}),
    scene("fluid_outside_tank", "fluid_outside_tank.prm", {"geometry.fluid", "outside the tank"}),
    scene("empty_fluid_region", "empty_fluid_region.prm",
          {"geometry.fluid", "no particle", "empty fluid region"}),
    scene("no_fluid_block", "no_fluid_block.prm", {"geometry.fluid", "no fluid block"}),
    scene("probe_point_wrong_coordinates", "probe_point_wrong_coordinates.prm",
          {"probes.points", "2 coordinates"}),
    scene("probe_line_fractional_count", "probe_line_fractional_count.prm",
          {"probes.lines", "an integer from 2 to 1e9, not 2.5"}),
    scene("probe_line_count_overflows", "probe_line_fractional_count.prm",
          {"probes.lines", "an integer from 2 to 1e9, not 4e+09"})
        .with_args({"--set", "probes.lines=0.5, 0, 0.5, 1, 4e9"}),
    // 1e9 samples on each of 200 sampling times: 6.4e12 bytes, refused before the run.
    scene("probe_samples_exceed_memory", "probe_line_fractional_count.prm",
          {"probes.lines", "1e+09 samples over 201 sampling times", "GB in memory"})
        .with_args({"--set", "probes.lines=0.5, 0, 0.5, 1, 1e9", "--set", "sph.end_time=2"}),
    scene("probe_volume_inverted", "probe_volume_inverted.prm", {"probes.volumes", "upper corner"}),
    scene("probe_gauge_outside_tank", "probe_gauge_outside_tank.prm",
          {"probes.gauges", "outside the tank"}),
    // A domain whose neighbour-search grid cannot be held: refused with the sizes before any
    // particle is filled (1 m x 1 m at dp = 1e-5 m: 1.3e9 cells of 2h).
    command("cell_grid_too_large", {"--set", "sph.dp=1e-5"},
            {"sph.dp", "neighbour-search grid", "cells, more than"}),
    // Wall lines and fluid polygons.
    command("wall_line_crosses_itself",
            {"--set", "geometry.wall_lines=0.1,0.6, 0.9,0.9, 0.9,0.6, 0.1,0.9"},
            {"geometry.wall_lines", "polyline 1", "crosses itself"}),
    command("wall_line_odd_count", {"--set", "geometry.wall_lines=0,0.6, 1,0.6; 0,0.2, 1"},
            {"geometry.wall_lines", "polyline 2", "pairs of coordinates"}),
    command("wall_line_too_sharp",
            {"--set", "geometry.wall_line_particles=layers", "--set",
             "geometry.wall_lines=0,0.3, 0.5,0.3, 0.505,0.9, 0.51,0.3, 1,0.3"},
            {"geometry.wall_lines", "polyline 1", "segment 2", "too short"}),
    command("wall_line_outside_domain", {"--set", "geometry.wall_lines=0.1,0.5, 0.5,5"},
            {"geometry.wall_lines", "outside the domain"}),
    command("fluid_polygon_open", {"--set", "geometry.fluid_polygons=0.1,0.6, 0.5,0.6, 0.5,0.9"},
            {"geometry.fluid_polygons", "polyline 1", "must be closed"}),
    command("fluid_polygon_outside_tank",
            {"--set", "geometry.fluid_polygons=0.1,0.6, 1.5,0.6, 0.5,0.9, 0.1,0.6"},
            {"geometry.fluid_polygons", "outside the tank"}),
    // .json scenes.
    scene("malformed_json", "malformed.json", {"not a valid JSON file", "line 5"}),
    scene("not_an_object_json", "not_an_object.json", {"object of sections", "array"}),
    scene("unknown_key_json", "unknown_key.json", {"sph.end_tme", "no such key"}),
    scene("misspelled_section_json", "misspelled_section.json", {"'probe'", "no section"}),
    scene("negative_density_json", "negative_density.json",
          {"sph.water.density", "-1000", "[1, 100000]"}),
    scene("text_for_number_json", "text_for_number.json", {"sph.end_time", "ten"}),
    scene("array_value_json", "array_value.json", {"geometry.tank", "JSON array"}),
    // Scene files that cannot be read.
    scene("missing_scene_file", "{work}/nothere.prm", {"cannot open the scene file"}),
    scene("unknown_extension", "{work}/scene.yaml", {"unknown scene file type", ".prm or .json"})
        .with_setup({Prepare::yaml_scene}),
    // --set overrides.
    command("set_unknown_key", {"--set", "sph.densty=3"}, {"--set", "sph.densty", "no key"}),
    command("set_out_of_range", {"--set", "sph.cfl=2"}, {"--set", "sph.cfl", "'2'", "[0, 1]"}),
    command("set_text_for_number", {"--set", "sph.end_time=abc"}, {"sph.end_time", "'abc'"}),
    command("set_without_value", {"--set", "sph.cfl"}, {"--set sph.cfl", "section.key=value"}),
    command("set_unknown_section", {"--set", "water.density=1000"}, {"'water.density'"}),
    // Output directories.
    command("non_empty_output", {}, {"{work}/out", "not empty", "--overwrite"})
        .with_setup({Prepare::non_empty_output}),
    scene("overwrite_with_bad_scene", "negative_density.prm", {"density", "-1000"})
        .with_args({"--overwrite"})
        .with_setup({Prepare::non_empty_output}),
    command("output_parent_is_file", {}, {"{work}/file.txt", "not a directory"})
        .with_setup({Prepare::regular_file})
        .with_output("{work}/file.txt/out"),
    command("output_name_too_long", {}, {"too long for the file system"})
        .with_output("{work}/" + std::string(300, 'o')),
    command("output_is_file", {}, {"{work}/file.txt", "exists and is not a directory"})
        .with_setup({Prepare::regular_file})
        .with_output("{work}/file.txt"),
    command("output_in_proc", {}, {"/proc/geohazard-bad-input/out"})
        .with_output("/proc/geohazard-bad-input/out"),
    command("output_permission_denied", {}, {"{work}/locked", "permission denied"})
        .with_setup({Prepare::read_only_directory})
        .with_output("{work}/locked/out"),
    // Scenes that set nothing, set a key twice, or name an output outside the output root.
    scene("empty_scene", "empty.prm", {"empty", "sets no key"}),
    scene("empty_json_scene", "empty.json", {"empty", "sets no key"}),
    scene("key_set_twice", "duplicate_key.prm", {"sph.dp", "set twice", "line 9", "line 10"}),
    scene("json_key_given_twice", "duplicate_key.json", {"sph.water.density", "given twice"}),
    scene("set_without_equals", "set_without_equals.prm", {"sph.dp", "line 9", "has no '='"}),
    scene("section_given_a_value", "section_given_value.prm",
          {"sph.water", "line 9", "gives a value to a section"}),
    scene("json_section_given_a_value", "section_given_value.json",
          {"sph.water", "is a section", "JSON number"}),
    scene("json_number_out_of_range", "number_overflow.json", {"sph.dp", "out of range", "1e999"}),
    scene("json_member_beside_a_value", "member_beside_value.json",
          {"sph.dp", "unknown member 'units'"}),
    scene("scene_name_escapes_the_output_root", "scene_name_escapes.prm",
          {"scene.name", "'../bad-input'", "one folder name"}),
    // Sources whose particles cannot fit in memory (1.25e9 particles, at least 100 GB), refused
    // from their sizes before anything is filled.
    scene("particles_exceed_memory", "reference.prm",
          {"sph.dp", "1.25e+09 particles", "GB of memory"})
        .with_args({"--set", "sph.dp=0.00002"}),
    // A --set of a stage the scene does not run.
    command("set_of_a_stage_the_scene_lacks", {"--set", "fem.mesh=site.msh"},
            {"--set fem.mesh=site.msh", "no fem stage", "scene.stages = sph"}),
    // --restart checkpoints.
    scene("restart_without_sph_stage", "fem_reference.prm",
          {"{work}/x.h5", "--restart", "no sph stage"})
        .with_args({"--restart", "{work}/x.h5"})
        .with_setup({Prepare::text_checkpoint})
        .cli(),
    command("restart_missing", {"--restart", "{work}/none.h5"}, {"{work}/none.h5", "not found"}),
    command("restart_text_file", {"--restart", "{work}/x.h5"},
            {"{work}/x.h5", "not a readable HDF5 file"})
        .with_setup({Prepare::text_checkpoint}),
    command("restart_text_file_into_previous_output", {"--restart", "{work}/x.h5"},
            {"{work}/x.h5", "not a readable HDF5 file"})
        .with_setup({Prepare::text_checkpoint, Prepare::non_empty_output}),
    command("restart_foreign_hdf5", {"--restart", "{work}/other.h5"},
            {"{work}/other.h5", "not a geohazard SPH checkpoint"})
        .with_setup({Prepare::foreign_hdf5}),
    command("restart_wrong_dimension", {"--restart", "{work}/cp3d.h5"},
            {"{work}/cp3d.h5", "'dim'", "3D", "2D"})
        .with_setup({Prepare::checkpoint_3d}),
    command("restart_incomplete_checkpoint", {"--restart", "{work}/empty.h5"},
            {"{work}/empty.h5", "'position'", "not in the checkpoint"})
        .with_setup({Prepare::incomplete_checkpoint}),
    // Options the parser rejects.
    command("threads_negative", {"--threads", "-1"}, {"--threads", "-1"}).parse_error(),
    command("unknown_option", {"--bogus"}, {"--bogus"}).parse_error(),
};

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (auto pos = s.find(from); pos != std::string::npos; pos = s.find(from, pos + to.size()))
    s.replace(pos, from.size(), to);
  return s;
}

std::string quoted(const std::string& s) { return "'" + replace_all(s, "'", "'\\''") + "'"; }

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

/// Every entry under dir with its type and, for regular files, its content.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    if (e.is_directory())
      out[rel] = "<directory>";
    else if (e.is_regular_file())
      out[rel] = read_text(e.path());
    else
      out[rel] = "<other>";
  }
  return out;
}

class BadInput : public testing::TestWithParam<BadCase> {
 protected:
  void SetUp() override {
    // The process id keeps concurrent runs of the suite (several build trees) apart.
    suite_ = fs::path(testing::TempDir()) / ("bad_input_test-" + std::to_string(getpid()));
    root_ = suite_ / GetParam().name;
    work_ = root_ / "work";
    fs::remove_all(root_);
    fs::create_directories(work_);
  }
  void TearDown() override {
    std::error_code ec;
    if (fs::exists(work_ / "locked", ec))
      fs::permissions(work_ / "locked", fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(root_, ec);
    fs::remove(suite_, ec);  // only once empty
  }

  std::string expand(const std::string& s) const {
    return replace_all(s, "{work}", work_.string());
  }

  void prepare(Prepare s) {
    using geohazard::core::Hdf5Writer;
    switch (s) {
      case Prepare::non_empty_output:
        fs::create_directories(work_ / "out");
        write_text(work_ / "out" / "keep.txt", "results of a previous run\n");
        break;
      case Prepare::regular_file:
        write_text(work_ / "file.txt", "not a directory\n");
        break;
      case Prepare::read_only_directory:
        // Permission bits do not stop root: the output_parent_is_file case covers root.
        if (geteuid() == 0) GTEST_SKIP() << "running as root, permission bits are not enforced";
        fs::create_directories(work_ / "locked");
        fs::permissions(work_ / "locked", fs::perms::owner_read | fs::perms::owner_exec);
        break;
      case Prepare::text_checkpoint:
        write_text(work_ / "x.h5", "this is a text file, not an HDF5 checkpoint\n");
        break;
      case Prepare::foreign_hdf5: {
        Hdf5Writer out((work_ / "other.h5").string());
        out.write("temperature", std::vector<double>{1.0, 2.0, 3.0});
        out.close();
        break;
      }
      case Prepare::checkpoint_3d:
      case Prepare::incomplete_checkpoint: {
        const bool three = s == Prepare::checkpoint_3d;
        Hdf5Writer out((work_ / (three ? "cp3d.h5" : "empty.h5")).string());
        out.attribute("format", std::string("geohazard-sph-checkpoint-1"));
        out.attribute("dim", static_cast<std::int64_t>(three ? 3 : 2));
        out.attribute("n_particles", static_cast<std::int64_t>(10));
        out.close();
        break;
      }
      case Prepare::yaml_scene:
        fs::copy_file(bad_scenes + "/reference.prm", work_ / "scene.yaml");
        break;
    }
  }

  fs::path suite_, root_, work_;
};

TEST_P(BadInput, ExitsWithStatus2NamingTheProblemAndWritesNothing) {
  const BadCase& c = GetParam();
  for (Prepare s : c.setup) {
    prepare(s);
    if (IsSkipped()) return;
  }
  const std::string scene_path =
      c.scene.find("{work}") != std::string::npos ? expand(c.scene) : bad_scenes + "/" + c.scene;
  const auto before = snapshot(work_);

  std::string cmd = "cd " + quoted(work_.string()) + " && " + quoted(GEOHAZARD_BINARY) + " run " +
                    quoted(scene_path) + " --output " + quoted(expand(c.output));
  for (const auto& a : c.args) cmd += " " + quoted(expand(a));
  cmd += " > " + quoted((root_ / "stdout.txt").string()) + " 2> " +
         quoted((root_ / "stderr.txt").string());
  const int status = std::system(cmd.c_str());
  // A failed redirection also gives status 2 (from the shell): require the binary's stdout file.
  ASSERT_TRUE(fs::exists(root_ / "stdout.txt")) << cmd << "\nthe shell could not start the run";
  const std::string err = read_text(root_ / "stderr.txt");

  ASSERT_TRUE(WIFEXITED(status)) << cmd << "\nthe binary did not exit normally\n" << err;
  EXPECT_EQ(WEXITSTATUS(status), 2) << cmd << "\nstderr:\n" << err;
  if (!c.cli_parse) {
    EXPECT_EQ(err.rfind("error: ", 0), 0u) << err;
  }
  if (c.names_scene) {
    EXPECT_NE(err.find(fs::path(scene_path).filename().string()), std::string::npos)
        << "the message does not name the scene file:\n" << err;
  }
  for (const auto& e : c.expected)
    EXPECT_NE(err.find(expand(e)), std::string::npos) << "missing '" << expand(e) << "' in:\n"
                                                      << err;

  auto after = snapshot(work_);
  if (c.leaves_empty_output && after.count("out") > 0 && fs::is_empty(work_ / "out"))
    after.erase("out");
  EXPECT_EQ(after, before) << "the working directory changed: something was written";
  EXPECT_FALSE(fs::exists("/proc/geohazard-bad-input"));
}

INSTANTIATE_TEST_SUITE_P(Scenes, BadInput, testing::ValuesIn(cases),
                         [](const testing::TestParamInfo<BadCase>& p) { return p.param.name; });

/// The scenes the malformed ones are derived from must pass, so that each malformed scene fails
/// for its one defect only.
TEST(BadInputReference, ReferenceScenesAreValid) {
  for (const char* file : {"reference.prm", "reference.json"}) {
    const std::string cmd = quoted(GEOHAZARD_BINARY) + " check " + quoted(bad_scenes + "/" + file) +
                            " > /dev/null 2>&1";
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status)) << cmd;
    EXPECT_EQ(WEXITSTATUS(status), 0) << cmd;
  }
}

}  // namespace

// The geohazard command line: run, check, print-parameters, verify, element-test, mesh.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "core/error.h"
#include "core/log.h"
#include "fem_init/fem_stage.h"
#include "meshes/profile_mesh.h"
#include "pipelines/data_dir.h"
#include "pipelines/element_test.h"
#include "pipelines/scene.h"
#include "pipelines/verify/verification.h"

using namespace geohazard;

int main(int argc, char** argv) {
  const fem_init::MpiGuard mpi;  // finalises MPI if the fem stage started it
  CLI::App app{"geohazard: geotechnical hazard analysis from stability to runout (FEM + SPH)"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "help for every command");

  std::string scene_file, output, restart, from, format = "prm", case_name;
  std::vector<std::string> overrides;
  int threads = 0, levels = 3;
  bool overwrite = false, quiet = false, verbose = false, no_plots = false;

  auto* run = app.add_subcommand("run", "run a scene end to end");
  run->add_option("scene", scene_file, "scene file (.prm or .json)")->required();
  run->add_option("--output,-o", output, "output directory (default out/<scene name>)");
  run->add_option("--set", overrides, "override a key: section.key=value (repeatable)");
  run->add_option("--threads,-t", threads, "OpenMP threads (default: all cores)")->check(CLI::Range(0, 4096));
  run->add_option("--restart", restart, "continue from an HDF5 checkpoint");
  run->add_option("--from", from,
                  "rerun from a stage, starting from the saved state of the one before in the "
                  "output directory (fem/fem_state.h5 or coupling/particles_t0.h5); the keys "
                  "that state was made from must not have changed")
      ->check(CLI::IsMember({"coupling", "sph"}));
  run->add_flag("--overwrite", overwrite, "replace the contents of a non-empty output directory");
  run->add_flag("--quiet,-q", quiet, "no progress line and no log lines but warnings and errors");
  run->add_flag("--no-plots", no_plots, "no PNG plots of the runout and the deposit");
  run->add_flag("--verbose,-v", verbose, "detail lines (Newton iterations of the FEM stage)");

  auto* check = app.add_subcommand("check", "parse and validate a scene, print its stages, modules and fields");
  check->add_option("scene", scene_file, "scene file (.prm or .json)")->required();
  check->add_option("--set", overrides, "override a key: section.key=value (repeatable)");

  auto* print = app.add_subcommand("print-parameters", "every scene key with default, range, unit and meaning");
  print->add_option("--format", format, "prm, json or markdown")->check(CLI::IsMember({"prm", "json", "markdown"}));

  auto* verify = app.add_subcommand("verify", "run a verification case at several resolutions");
  verify->add_option("case", case_name, "case name or 'all'")->required();
  verify->add_option("--levels", levels, "number of resolutions")->check(CLI::Range(1, 6));
  verify->add_option("--output,-o", output, "directory of the tables and plots (default docs/verification)");
  verify->add_option("--threads,-t", threads, "OpenMP threads")->check(CLI::Range(0, 4096));
  verify->add_flag("--no-plots", no_plots, "write the tables only");

  pipelines::ElementTestOptions element;
  auto* element_test = app.add_subcommand("element-test", "PM4Sand element tests in direct simple shear");
  element_test->add_option("--protocol", element.protocol,
                           "undrained-cyclic, csr-n, drained-monotonic, undrained-monotonic, "
                           "drained-cyclic or verification");
  element_test->add_option("--param", element.parameters, "PM4Sand parameter name=value (repeatable)");
  element_test->add_option("--csr", element.csr, "cyclic stress ratio tau/sigma'_v0 (CRR for csr-n)");
  element_test->add_option("--sigma-v", element.setup.sigma_v0, "initial vertical effective stress [Pa]");
  element_test->add_option("--K0", element.setup.K0, "initial sigma'_h/sigma'_v");
  element_test->add_option("--d-gamma", element.setup.d_gamma, "driver shear strain step");
  element_test->add_option("--max-cycles", element.max_cycles, "cycle limit");
  element_test->add_option("--gamma-max", element.gamma_max, "monotonic shear strain");
  element_test->add_option("--output,-o", element.output_dir, "output directory");
  element_test->add_flag("--overwrite", element.overwrite, "write into a non-empty output directory");
  element_test->add_flag("--no-plots", no_plots, "write the tables only");

  std::string profile_file;
  meshes::ProfileMeshOptions mesh_options;
  auto* mesh = app.add_subcommand("mesh", "survey profile CSV -> .geo with named groups -> .msh");
  mesh->add_option("profile", profile_file, "profile CSV (format: docs/design.md)")->required();
  mesh->add_option("--output,-o", mesh_options.output, ".geo to write (default: PROFILE.geo); "
                                                      "the .msh goes beside it");
  mesh->add_option("--size", mesh_options.mesh_size, "target cell size [m] (default: the CSV's "
                                                     "mesh_size)")
      ->check(CLI::PositiveNumber);
  mesh->add_flag("--overwrite", mesh_options.overwrite, "replace an existing .geo / .msh");

  // An unknown first word is named with the commands there are (CLI11 alone would only say
  // that a command is required).
  if (argc > 1 && argv[1][0] != '-') {
    std::string names;
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) {
      known = known || sub->get_name() == argv[1];
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::cerr << "error: unknown command '" << argv[1] << "' (the commands: " << names << ")\n";
      return core::exit_bad_input;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return core::exit_bad_input;
  }

  try {
    if (*run) {
      if (quiet) core::Log::set_level(core::Log::Level::quiet);
      if (verbose) core::Log::set_level(core::Log::Level::verbose);
      pipelines::Scene scene(pipelines::resolve_scene(scene_file), overrides);
      pipelines::RunOptions options;
      options.output_dir = output;
      options.restart_file = restart;
      options.from = from;
      options.overwrite = overwrite;
      options.threads = threads;
      options.progress = !quiet;
      options.plots = !no_plots;
      return scene.run(options);
    }
    if (*check) {
      pipelines::Scene scene(pipelines::resolve_scene(scene_file), overrides);
      std::cout << scene.describe() << "scene is valid\n";
      return core::exit_ok;
    }
    if (*print) {
      std::cout << core::describe_parameters(pipelines::scene_schema(), format);
      return core::exit_ok;
    }
    if (*element_test) {
      element.plots = !no_plots;
      return pipelines::run_element_test(element);
    }
    if (*mesh) {
      std::cout << meshes::describe(meshes::mesh_profile(profile_file, mesh_options));
      return core::exit_ok;
    }
    if (*verify) {
      pipelines::VerifyOptions options;
      options.levels = levels;
      if (!output.empty()) options.output_dir = output;
      options.threads = threads;
      options.plots = !no_plots;
      options.scenes_dir = pipelines::data_dir() + "/pipelines/scenes";
      // A case that misses its target: status 4 (the table and the log say by how much).
      return pipelines::run_verification(case_name, options) == 0 ? core::exit_ok
                                                                  : core::exit_target_missed;
    }
  } catch (const core::InputError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return core::exit_bad_input;
  } catch (const core::NumericalError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return core::exit_numerical;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory (the scene needs more memory than this machine has: a "
                 "larger sph.dp or a smaller domain)\n";
    return core::exit_numerical;
  } catch (const std::exception& e) {
    // Not the input's fault as far as the checks know: a failure of the run, with its message
    // (a library's as one line).
    std::cerr << "error: " << core::one_line_message(e.what()) << '\n';
    return core::exit_numerical;
  }
  return core::exit_ok;
}

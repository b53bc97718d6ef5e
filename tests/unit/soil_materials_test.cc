// Several materials in one soil body (sph/soil.h): each named material's block of keys, the
// particles of each source taking their material's density and mass, the K0 stress of stacked
// layers and of a sloping surface from the overburden, each particle's stress updated by its own
// material's law, and the input errors of a material table.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/parameters.h"
#include "pipelines/scene.h"
#include "sph/soil.h"
#include "sph/sph_stage.h"
#include "tests/unit/test_support.h"

using namespace geohazard;
using namespace geohazard::sph;

namespace {
const std::string layers_scene =
    std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes/k0-layers.prm";

std::string test_dir() {
  const auto* info = testing::UnitTest::GetInstance()->current_test_info();
  const std::string dir = testing::TempDir() + "/soil_materials_test/" + info->name();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// The particles of a scene as its modules initialise them (the observer at t = 0 of a run of
/// one step).
ParticleSet initial_state(const std::string& scene, std::vector<std::string> overrides) {
  overrides.push_back("sph.max_steps=1");
  pipelines::Scene s(scene, overrides);
  ParticleSet out;
  s.sph_stage()->set_progress(false);
  s.sph_stage()->observe({0.0}, [&](double, const ParticleSet& ps) { out = ps; });
  const std::string dir = test_dir();
  s.sph_stage()->run(dir);
  return out;
}
}  // namespace

TEST(SoilMaterials, EachLayerTakesItsDensityAndTheOverburdenOfTheLayersAbove) {
  const ParticleSet ps = initial_state(layers_scene, {});
  // The closed form from the scene's numbers: a 0.5 m cover of 1600 kg/m3 (nu 0.25) over a
  // fill of 2000 kg/m3 (nu 0.3), top at 1 m, dp 0.05 m, g 9.81 m/s2.
  const double g = 9.81, dp = 0.05, rho[2] = {1600, 2000}, k0[2] = {0.25 / 0.75, 0.3 / 0.7};
  const double* x = ps.data(Field::position);
  const double* m = ps.data(Field::mass);
  const double* s = ps.data(Field::stress);
  std::size_t count[2] = {0, 0};
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.kind()[i] != Kind::fluid) continue;
    const int k = ps.material()[i];
    ASSERT_TRUE(k == 0 || k == 1);
    ++count[k];
    const double y = x[2 * i + 1], d = 1.0 - y;
    EXPECT_EQ(k, y > 0.5 ? 0 : 1) << "the cover is the upper block";
    EXPECT_DOUBLE_EQ(ps.data(Field::density)[i], rho[k]);
    EXPECT_NEAR(m[i], rho[k] * dp * dp, 1e-12 * rho[k] * dp * dp);
    const double sv = g * (rho[0] * std::min(d, 0.5) + rho[1] * std::max(d - 0.5, 0.0));
    EXPECT_NEAR(s[6 * i + 1], -sv, 1e-12 * sv) << "depth " << d;
    EXPECT_NEAR(s[6 * i], -k0[k] * sv, 1e-12 * sv) << "depth " << d;
    EXPECT_NEAR(s[6 * i + 2], -k0[k] * sv, 1e-12 * sv) << "depth " << d;
  }
  EXPECT_EQ(count[0], 40u);
  EXPECT_EQ(count[1], 40u);
}

TEST(SoilMaterials, TheK0StressOfASlopeIsTakenBelowTheLocalSurface) {
  // A polygon with a 1:2 sloping top, from 0.6 m at x = 0 down to 0.2 m at x = 0.8 m: below
  // each column the overburden is the weight of that column, so sigma_v = rho g (y_s(x) - y)
  // to within half a spacing of weight (the top particle stands within dp/2 of the surface),
  // where a depth below the polygon's highest vertex would be off by up to 0.4 m of soil.
  const double dp = 0.05, rho = 2000, g = 9.81;
  const ParticleSet ps = initial_state(
      layers_scene, {"geometry.tank=0,0,0.8,1.0", "geometry.fluid=", "geometry.fluid_materials=",
                     "geometry.fluid_polygons=0,0,0.8,0,0.8,0.2,0,0.6,0,0",
                     "geometry.polygon_materials=fill"});
  const double* x = ps.data(Field::position);
  const double* s = ps.data(Field::stress);
  std::size_t n = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.kind()[i] != Kind::fluid) continue;
    ++n;
    EXPECT_EQ(ps.material()[i], 1);
    const double surface = 0.6 - 0.5 * x[2 * i], depth = surface - x[2 * i + 1];
    EXPECT_NEAR(-s[6 * i + 1], rho * g * depth, rho * g * dp / 2 * (1 + 1e-9))
        << "at " << x[2 * i] << ", " << x[2 * i + 1];
  }
  EXPECT_GT(n, 100u);
}

TEST(SoilMaterials, EachParticleIsUpdatedWithTheLawOfItsMaterial) {
  // Two particles under the same strain increment, one of each material: the elastic stress
  // increments stand in the ratio of the constrained moduli M = E (1 - nu) / ((1 + nu)(1 - 2 nu)).
  const core::Parameters prm = core::read_scene(
      pipelines::scene_schema(), layers_scene,
      {"sph.soil.initial_stress=zero", "sph.soil.cover.youngs_modulus=2e6"});
  Environment env = read_environment(prm);
  SoilModule soil(prm, env);
  ASSERT_EQ(soil.n_materials(), 2);
  EXPECT_EQ(soil.materials()[0].name, "cover");
  EXPECT_EQ(soil.materials()[1].name, "fill");
  EXPECT_DOUBLE_EQ(soil.materials()[0].k0, 0.25 / 0.75);  // nu / (1 - nu) of each material
  EXPECT_DOUBLE_EQ(soil.materials()[1].k0, 0.3 / 0.7);
  ParticleSet ps(2);
  for (Field f : soil.fields()) ps.require(f);
  for (int k = 0; k < 2; ++k) {
    const double x[2] = {0.5 * k, 0};
    ps.add(x, Kind::fluid, k, 1, 1);
  }
  ps.set_n_active(2);
  soil.initialize(ps);
  const double rate = -1e-3;  // dv_y/dy [1/s]
  for (int k = 0; k < 2; ++k) ps.data(Field::velocity_gradient)[9 * k + 4] = rate;
  soil.update_configuration(ps, 1.0);
  auto modulus = [](double E, double nu) { return E * (1 - nu) / ((1 + nu) * (1 - 2 * nu)); };
  EXPECT_NEAR(ps.data(Field::stress)[1], modulus(2e6, 0.25) * rate, 1e-9 * 2e3);
  EXPECT_NEAR(ps.data(Field::stress)[6 + 1], modulus(1e7, 0.3) * rate, 1e-9 * 1e4);
}

TEST(SoilMaterials, BadMaterialInputNamesTheKey) {
  using testing_support::input_error_message;
  auto message = [&](std::vector<std::string> overrides) {
    return input_error_message([&] { pipelines::Scene s(layers_scene, overrides); });
  };
  const std::string unknown = message({"geometry.fluid_materials=cover, waste"});
  EXPECT_NE(unknown.find("geometry.fluid_materials"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("waste"), std::string::npos) << unknown;
  const std::string count = message({"geometry.fluid_materials=cover"});
  EXPECT_NE(count.find("1 material names for 2 fluid blocks"), std::string::npos) << count;
  const std::string law = message({"sph.soil.model=drucker_prager",
                                   "sph.soil.fill.dilation_angle=40"});
  EXPECT_NE(law.find("sph.soil.fill.dilation_angle"), std::string::npos) << law;
  // Without a material list the blocks of the scene are unknown sections (with their line),
  // and the body's one material is named "soil".
  const std::string unlisted = message({"sph.soil.materials="});
  EXPECT_NE(unlisted.find("cover"), std::string::npos) << unlisted;
  EXPECT_NE(unlisted.find("k0-layers.prm"), std::string::npos) << unlisted;
}

TEST(SoilMaterials, TheStrengthFactorDividesCohesionAndTanPhiOfEveryMaterial) {
  const core::Parameters prm = core::read_scene(
      pipelines::scene_schema(), layers_scene,
      {"sph.soil.model=drucker_prager", "sph.soil.cohesion=10e3", "sph.soil.friction_angle=30",
       "sph.soil.dilation_angle=20", "sph.soil.fill.friction_angle=40",
       "sph.soil.strength_factor=2"});
  SoilModule soil(prm, read_environment(prm));
  const double degree = M_PI / 180;
  const double phi[2] = {30 * degree, 40 * degree};
  for (int k = 0; k < 2; ++k) {
    const auto& st = soil.materials()[k].law.drucker_prager().strength();
    EXPECT_DOUBLE_EQ(st.c0, 5e3);
    EXPECT_NEAR(std::tan(st.phi0), std::tan(phi[k]) / 2, 1e-14);
    // psi = 20 deg exceeds the reduced friction angle of the cover (16.1 deg): capped at it.
    EXPECT_NEAR(st.psi, std::min(20 * degree, std::atan(std::tan(phi[k]) / 2)), 1e-14);
  }
}

TEST(SoilMaterials, EachMaterialTakesItsOwnRheologyAndTheStrengthFactorReducesItsLimit) {
  // The fill flows with mu(I), the cover is rate-independent; F = 2 divides tan(phi'_2) as it
  // divides tan(phi'_0).
  const core::Parameters prm = core::read_scene(
      pipelines::scene_schema(), layers_scene,
      {"sph.soil.model=drucker_prager", "sph.soil.fill.rheology=mu_i",
       "sph.soil.fill.limiting_friction_angle=40", "sph.soil.fill.grain_diameter=0.002",
       "sph.soil.fill.inertial_number_i0=0.4", "sph.soil.fill.grain_density=2500",
       "sph.soil.strength_factor=2"});
  SoilModule soil(prm, read_environment(prm));
  const auto& cover = soil.materials()[0].law.drucker_prager();
  const auto& fill = soil.materials()[1].law.drucker_prager();
  EXPECT_FALSE(cover.rheology().active());
  ASSERT_TRUE(fill.rheology().active());
  EXPECT_NEAR(fill.rheology().tan_phi2, std::tan(40 * M_PI / 180) / 2, 1e-14);
  EXPECT_EQ(fill.rheology().d, 0.002);
  EXPECT_EQ(fill.rheology().i0, 0.4);
  EXPECT_EQ(fill.rheology().rho_s, 2500);
  // The plane-strain cone of phi'_2: mu_2 = 3 tan / sqrt(9 + 12 tan^2).
  const double t = std::tan(40 * M_PI / 180) / 2;
  EXPECT_NEAR(fill.mu_limit(), 3 * t / std::sqrt(9 + 12 * t * t), 1e-14);
  const nlohmann::json report = soil.report();
  EXPECT_EQ(report["materials"][0]["law"]["rheology"], "rate_independent") << report.dump(1);
  EXPECT_EQ(report["materials"][1]["law"]["rheology"]["name"], "mu_i") << report.dump(1);
}

// The residual-zone trigger (sph.soil.residual_zone = all): the fill (linear softening to phi'_r
// = 10 deg) starts fully softened, the cover (no softening) keeps its strength. Both layers
// start in the K0 state (K0 = 0.33 and 0.43), inside the peak Mohr-Coulomb cone of 35 deg
// (K_a = 0.27) but outside the fill's residual one (K_a = 0.70): after the first step the fill
// lies on its residual surface, (a1 - a3) = (a1 + a3) sin(phi'_r) in principal compressions,
// and the cover is still at K0.
TEST(SoilMaterials, TheResidualZoneStartsItsParticlesAtTheResidualStrength) {
  const std::vector<std::string> law = {
      "sph.soil.model=mohr_coulomb",         "sph.soil.friction_angle=35",
      "sph.soil.fill.softening=linear",      "sph.soil.fill.residual_friction_angle=10",
      "sph.soil.fill.softening_strain=0.05", "sph.max_steps=1",
      "sph.soil.viscous_damping=0"};
  auto after_one_step = [&](const std::string& zone, nlohmann::json* report) {
    std::vector<std::string> set = law;
    set.push_back("sph.soil.residual_zone=" + zone);
    pipelines::Scene s(layers_scene, set);
    s.sph_stage()->set_progress(false);
    s.sph_stage()->run(test_dir() + "_" + zone);
    *report = s.sph_stage()->report();
    return s.sph_stage()->particles();
  };
  const double sin_r = std::sin(10 * M_PI / 180), k0_cover = 0.25 / 0.75, k0_fill = 0.3 / 0.7;
  for (const std::string zone : {"all", "none"}) {
    nlohmann::json report;
    const ParticleSet ps = after_one_step(zone, &report);
    const double* s = ps.data(Field::stress);
    const double* eps = ps.data(Field::plastic_strain);
    const double* x = ps.data(Field::position);
    double worst_surface = 0, worst_k0[2] = {0, 0}, eps_min[2] = {1e300, 1e300}, eps_max[2] = {0, 0};
    for (std::size_t i = 0; i < ps.n_active(); ++i) {
      if (ps.kind()[i] != Kind::fluid) continue;
      const int k = ps.material()[i];
      eps_min[k] = std::min(eps_min[k], eps[i]);
      eps_max[k] = std::max(eps_max[k], eps[i]);
      const double depth = (k == 0 ? 1.0 : 0.5) - x[2 * i + 1];
      if (depth < 0.2) continue;  // below the kernel's reach of the surface or the interface
      const double a1 = -s[6 * i + 1], a3 = -s[6 * i];
      if (k == 1 && zone == "all")
        worst_surface = std::max(worst_surface, std::abs((a1 - a3) - (a1 + a3) * sin_r) / a1);
      else
        worst_k0[k] = std::max(worst_k0[k], std::abs(a3 / a1 - (k == 0 ? k0_cover : k0_fill)));
    }
    EXPECT_LT(worst_k0[0], 1e-3) << zone;
    if (zone == "all") {
      EXPECT_LT(worst_surface, 1e-6);
      EXPECT_GE(eps_min[1], 0.05);  // fully softened, and softer still after the return
      EXPECT_LT(eps_max[0], 1e-12);
      EXPECT_GT(report["modules"]["soil"]["particles started at their residual strength (residual_zone)"].get<long>(), 0);
    } else {
      EXPECT_LT(worst_k0[1], 1e-3);
      EXPECT_LT(eps_max[1], 1e-12);
    }
  }
  // A zone from a particle file needs the file.
  const std::string message = testing_support::input_error_message([&] {
    std::vector<std::string> set = law;
    set.push_back("sph.soil.residual_zone=saturated");
    pipelines::Scene s(layers_scene, set);
    s.sph_stage()->run(test_dir());
  });
  EXPECT_NE(message.find("sph.soil.residual_zone"), std::string::npos) << message;
}

#include "pipelines/element_test.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/error.h"
#include "core/files.h"
#include "core/log.h"
#include "pipelines/data_dir.h"
#include "pipelines/verify/case_runner.h"

#ifndef GEOHAZARD_PYTHON
#define GEOHAZARD_PYTHON "python3"
#endif

namespace geohazard::pipelines {

using materials::Pm4SandState;
using materials::Tensor2;

SimpleShearTest::SimpleShearTest(const materials::Pm4SandParameters& parameters,
                                 const SimpleShearSetup& setup)
    : model_(parameters), setup_(setup) {
  Tensor2 sigma0 = Tensor2::Zero();
  sigma0(0, 0) = -setup.K0 * setup.sigma_v0;
  sigma0(1, 1) = -setup.sigma_v0;
  sigma0(2, 2) = -setup.K0 * setup.sigma_v0;
  initial_ = model_.initial_state(sigma0);
  model_.begin_plastic(initial_);
}

void SimpleShearTest::step(Pm4SandState& s, double d_gamma, bool drained,
                           double* eps_yy_guess) const {
  Tensor2 d_eps = Tensor2::Zero();
  d_eps(0, 1) = d_eps(1, 0) = 0.5 * d_gamma;
  if (!drained) {
    model_.update(s, d_eps, Tensor2::Zero());
    return;
  }
  // eps_yy such that sigma'_yy = sigma'_v0: secant iterations from the elastic stiffness
  const double target = -setup_.sigma_v0;
  const double G = s.G;
  const double nu = model_.constants().nu;
  const double K = 2.0 * (1.0 + nu) / (3.0 * (1.0 - 2.0 * nu)) * G;
  double e0 = 0.0, r0 = 0.0, e1 = eps_yy_guess ? *eps_yy_guess : 0.0;
  Pm4SandState trial;
  for (int it = 0; it < 40; ++it) {
    trial = s;
    d_eps(1, 1) = e1;
    model_.update(trial, d_eps, Tensor2::Zero());
    const double r1 = trial.stress(1, 1) - target;
    if (std::fabs(r1) < 1e-7 * setup_.sigma_v0) break;
    double e2;
    if (it == 0 || r1 == r0)
      e2 = e1 - r1 / (K + G);
    else
      e2 = e1 - r1 * (e1 - e0) / (r1 - r0);
    e0 = e1;
    r0 = r1;
    e1 = e2;
  }
  if (eps_yy_guess) *eps_yy_guess = e1;
  s = trial;
}

ShearRecord SimpleShearTest::record(const Pm4SandState& s, double gamma, double cycles) const {
  ShearRecord r;
  r.gamma = gamma;
  r.tau = s.stress(0, 1);
  r.sigma_v = -s.stress(1, 1);
  r.sigma_h = -s.stress(0, 0);
  r.eps_v = s.eps_v;
  r.r_u = 1.0 - r.sigma_v / setup_.sigma_v0;
  r.cycles = cycles;
  const materials::Sym2 sig{r.sigma_h, r.sigma_v, -r.tau};
  r.stress_ratio = materials::PM4Sand::stress_ratio(sig);
  double M_b, M_d;
  model_.surfaces(model_.xi_R(model_.relative_density(s), 0.5 * sig.trace()), M_b, M_d);
  r.M_b = M_b;
  return r;
}

CyclicResult SimpleShearTest::undrained_cyclic(double csr, double max_cycles,
                                               double gamma_limit) const {
  const auto start = std::chrono::steady_clock::now();
  CyclicResult out;
  const double tau_cyc = csr * setup_.sigma_v0;
  Pm4SandState s = initial_;
  double gamma = 0.0, cycles = 0.0, direction = 1.0;
  // the load history of a stress-controlled test advances with the largest shear stress
  // reached in the current half cycle: where the sample softens, the strain runs on at that
  // load (tau_front), it does not add cycles
  double tau_front = 0.0;
  out.rows.push_back(record(s, gamma, cycles));
  const double dg = setup_.d_gamma;
  const std::size_t max_steps = 50000000;
  for (std::size_t k = 0; k < max_steps && cycles < max_cycles; ++k) {
    Pm4SandState t = s;
    step(t, direction * dg, false);
    double frac = 1.0;
    if (direction * t.stress(0, 1) >= tau_cyc) {
      // cut the step to land on the target shear stress (bisection on the step fraction)
      double lo = 0.0, hi = 1.0;
      for (int it = 0; it < 40; ++it) {
        const double mid = 0.5 * (lo + hi);
        Pm4SandState u = s;
        step(u, direction * dg * mid, false);
        if (direction * u.stress(0, 1) >= tau_cyc) {
          hi = mid;
          t = u;
        } else {
          lo = mid;
        }
        if (std::fabs(direction * t.stress(0, 1) - tau_cyc) < 1e-6 * tau_cyc) break;
      }
      frac = hi;
    }
    const double gamma_new = gamma + direction * dg * frac;
    const double front_new = std::max(tau_front, direction * t.stress(0, 1));
    const double cycles_new = cycles + (front_new - tau_front) / (4.0 * tau_cyc);
    if (std::fabs(gamma_new) >= gamma_limit) {
      const double f = (gamma_limit - std::fabs(gamma)) / (std::fabs(gamma_new) - std::fabs(gamma));
      out.cycles_to_limit = cycles + f * (cycles_new - cycles);
      s = t;
      gamma = gamma_new;
      cycles = cycles_new;
      out.rows.push_back(record(s, gamma, cycles));
      break;
    }
    tau_front = front_new;
    if (frac < 1.0) {
      direction = -direction;
      tau_front = -tau_cyc;
    }
    s = t;
    gamma = gamma_new;
    cycles = cycles_new;
    out.rows.push_back(record(s, gamma, cycles));
  }
  out.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

std::vector<ShearRecord> SimpleShearTest::monotonic(bool drained, double gamma_max) const {
  std::vector<ShearRecord> rows;
  Pm4SandState s = initial_;
  double gamma = 0.0;
  rows.push_back(record(s, gamma, 0.0));
  const double dg = std::max(setup_.d_gamma, 1e-4);
  double guess = 0.0;
  while (gamma < gamma_max) {
    step(s, dg, drained, &guess);
    gamma += dg;
    rows.push_back(record(s, gamma, 0.0));
  }
  return rows;
}

std::vector<DampingPoint> SimpleShearTest::drained_cyclic(const std::vector<double>& amplitudes,
                                                          int n_cycles) const {
  std::vector<DampingPoint> out;
  const double G_max = initial_.G;
  for (const double ga : amplitudes) {
    Pm4SandState s = initial_;
    const int n_quarter = 100;
    const double dg = ga / n_quarter;
    double gamma = 0.0;
    // to +ga, then full cycles +ga -> -ga -> +ga; the last one is measured
    double guess = 0.0;
    for (int k = 0; k < n_quarter; ++k) step(s, dg, true, &guess), gamma += dg;
    double area = 0.0, tau_max = 0.0, tau_min = 0.0;
    for (int c = 0; c < n_cycles; ++c) {
      area = 0.0;
      tau_max = s.stress(0, 1);
      tau_min = tau_max;
      for (int k = 0; k < 4 * n_quarter; ++k) {
        const double dir = k < 2 * n_quarter ? -1.0 : 1.0;
        const double tau0 = s.stress(0, 1);
        step(s, dir * dg, true, &guess);
        area += 0.5 * (tau0 + s.stress(0, 1)) * dir * dg;
        tau_max = std::max(tau_max, s.stress(0, 1));
        tau_min = std::min(tau_min, s.stress(0, 1));
      }
    }
    DampingPoint d;
    d.gamma_amplitude = ga;
    const double G_sec = (tau_max - tau_min) / (2.0 * ga);
    d.G_over_G_max = G_sec / G_max;
    d.damping = std::fabs(area) / (4.0 * M_PI * 0.5 * G_sec * ga * ga);
    out.push_back(d);
  }
  return out;
}

materials::Pm4SandParameters parse_pm4sand_parameters(const std::vector<std::string>& items) {
  materials::Pm4SandParameters p;
  for (const std::string& item : items) {
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      throw core::InputError("", item, "expected name=value for a PM4Sand parameter");
    const std::string name = item.substr(0, eq);
    double value = 0;
    try {
      std::size_t used = 0;
      value = std::stod(item.substr(eq + 1), &used);
      if (used != item.size() - eq - 1) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw core::InputError("", name, "value '" + item.substr(eq + 1) + "' is not a number");
    }
    if (!p.set(name, value)) {
      std::string names;
      for (const auto& n : materials::Pm4SandParameters::names()) names += " " + n;
      throw core::InputError("", name, "unknown PM4Sand parameter; known:" + names);
    }
  }
  try {
    materials::resolve(p);
  } catch (const std::invalid_argument& e) {
    throw core::InputError("", "param", e.what());
  }
  return p;
}

namespace {

/// The calibrations of the verification (issue 5): D_R, G_0, h_po and the target CRR
/// (Idriss & Boulanger 2008, clean sand, M = 7.5, sigma'_v = 1 atm).
struct Calibration {
  double D_R, G_0, h_po, crr;
};
const Calibration calibrations[] = {
    {0.35, 476, 0.53, 0.090}, {0.55, 677, 0.40, 0.147}, {0.75, 890, 0.63, 0.312}};

std::vector<std::vector<double>> rows_of(const std::vector<ShearRecord>& rows, std::size_t max_rows,
                                         double tag) {
  std::vector<std::vector<double>> out;
  const std::size_t stride = std::max<std::size_t>(1, rows.size() / max_rows);
  for (std::size_t k = 0; k < rows.size(); k += stride) {
    const ShearRecord& r = rows[k];
    out.push_back({tag, r.cycles, r.gamma, r.tau, r.sigma_v, r.sigma_h, r.eps_v, r.r_u,
                   r.stress_ratio, r.M_b});
  }
  if (!rows.empty() && (rows.size() - 1) % stride != 0) {
    const ShearRecord& r = rows.back();
    out.push_back({tag, r.cycles, r.gamma, r.tau, r.sigma_v, r.sigma_h, r.eps_v, r.r_u,
                   r.stress_ratio, r.M_b});
  }
  return out;
}

const std::vector<std::string> record_header = {"D_R",        "cycles",     "gamma", "tau_Pa",
                                                "sigma_v_Pa", "sigma_h_Pa", "eps_v", "r_u",
                                                "q_over_p",   "M_b"};

nlohmann::ordered_json constants_json(const SimpleShearTest& t) {
  nlohmann::ordered_json j;
  for (const auto& [name, value] : t.model().constants().table())
    j[name] =
        std::isnan(value) ? nlohmann::ordered_json("per point") : nlohmann::ordered_json(value);
  j["A_do_resolved"] = t.initial().A_do;
  j["z_max_resolved"] = t.initial().z_max;
  j["p_min_Pa"] = t.initial().p_min;
  j["G_initial_Pa"] = t.initial().G;
  return j;
}

materials::Pm4SandParameters with_calibration(materials::Pm4SandParameters p,
                                              const Calibration& c) {
  p.D_R = c.D_R;
  p.G_0 = c.G_0;
  p.h_po = c.h_po;
  return p;
}

}  // namespace

int run_element_test(const ElementTestOptions& o) {
  static const char* protocols[] = {"undrained-cyclic",    "csr-n",          "drained-monotonic",
                                    "undrained-monotonic", "drained-cyclic", "verification"};
  if (std::find_if(std::begin(protocols), std::end(protocols),
                   [&](const char* p) { return o.protocol == p; }) == std::end(protocols))
    throw core::InputError("", "protocol",
                           "unknown protocol '" + o.protocol +
                               "'; expected undrained-cyclic, csr-n, "
                               "drained-monotonic, undrained-monotonic, "
                               "drained-cyclic or verification");
  const materials::Pm4SandParameters base = parse_pm4sand_parameters(o.parameters);
  if (!(o.csr > 0.0 && o.csr < 2.0)) throw core::InputError("", "csr", "expected 0 < CSR < 2");
  if (!(o.setup.sigma_v0 > 0.0)) throw core::InputError("", "sigma-v", "expected > 0");
  if (!(o.setup.K0 > 0.0 && o.setup.K0 < 3.0)) throw core::InputError("", "K0", "expected (0, 3)");
  if (!(o.setup.d_gamma > 0.0 && o.setup.d_gamma < 1e-2))
    throw core::InputError("", "d-gamma", "expected 0 < d_gamma < 0.01");
  if (!(o.max_cycles >= 1.0 && o.max_cycles <= 1e5))
    throw core::InputError("", "max-cycles",
                           "expected 1 <= cycles <= 1e5, not " + std::to_string(o.max_cycles));
  if (!(o.gamma_max > 0.0 && o.gamma_max <= 10.0))
    throw core::InputError("", "gamma-max",
                           "expected 0 < gamma_max <= 10, not " + std::to_string(o.gamma_max));
  core::check_output_directory(o.output_dir, o.overwrite, false);
  core::create_output_directory(o.output_dir);
  const std::string dir = o.output_dir + "/";
  nlohmann::ordered_json manifest;
  manifest["command"] = "element-test";
  manifest["protocol"] = o.protocol;
  manifest["sigma_v0_Pa"] = o.setup.sigma_v0;
  manifest["K0"] = o.setup.K0;
  manifest["d_gamma"] = o.setup.d_gamma;
  const auto start = std::chrono::steady_clock::now();

  std::vector<Calibration> cases;
  if (o.protocol == "verification")
    cases.assign(std::begin(calibrations), std::end(calibrations));
  else
    cases.push_back({base.D_R, base.G_0, base.h_po, o.csr});

  std::vector<std::vector<double>> cyclic, csr_n, mono, damping, substep;
  for (const Calibration& c : cases) {
    const materials::Pm4SandParameters p =
        o.protocol == "verification" ? with_calibration(base, c) : base;
    SimpleShearTest test(p, o.setup);
    manifest["parameters"].push_back(constants_json(test));
    const bool all = o.protocol == "verification";
    if (all || o.protocol == "undrained-cyclic") {
      const CyclicResult r = test.undrained_cyclic(c.crr, o.max_cycles, o.gamma_limit);
      auto rows = rows_of(r.rows, 1000, c.D_R);
      cyclic.insert(cyclic.end(), rows.begin(), rows.end());
      manifest["cycles_to_limit"].push_back({{"D_R", c.D_R},
                                             {"CSR", c.crr},
                                             {"cycles", r.cycles_to_limit},
                                             {"wall_s", r.wall_seconds}});
      core::Log::info("D_R " + std::to_string(c.D_R) + ", CSR " + std::to_string(c.crr) +
                      ": cycles to gamma = " + std::to_string(o.gamma_limit) + ": " +
                      std::to_string(r.cycles_to_limit));
    }
    if (all || o.protocol == "csr-n") {
      for (const double f : {1.0 / 1.6, 1.0 / 1.3, 1.0, 1.3, 1.6}) {
        const CyclicResult r =
            test.undrained_cyclic(c.crr * f, std::max(o.max_cycles, 300.0), o.gamma_limit);
        csr_n.push_back({c.D_R, c.crr * f, r.cycles_to_limit, r.wall_seconds});
      }
    }
    if (all || o.protocol == "drained-monotonic") {
      auto rows = rows_of(test.monotonic(true, o.gamma_max), 400, c.D_R);
      mono.insert(mono.end(), rows.begin(), rows.end());
    }
    if (o.protocol == "undrained-monotonic") {
      auto rows = rows_of(test.monotonic(false, o.gamma_max), 400, c.D_R);
      mono.insert(mono.end(), rows.begin(), rows.end());
    }
    if (all || o.protocol == "drained-cyclic") {
      const std::vector<double> amplitudes = {1e-6, 3e-6, 1e-5, 3e-5, 1e-4, 3e-4, 1e-3, 3e-3, 1e-2};
      for (const DampingPoint& d : test.drained_cyclic(amplitudes, 3))
        damping.push_back({c.D_R, d.gamma_amplitude, d.G_over_G_max, d.damping});
    }
    if (all) {
      // the driver's step halved: cycles to the limit at the CRR
      for (const double dg : {2.0 * o.setup.d_gamma, o.setup.d_gamma, 0.5 * o.setup.d_gamma}) {
        SimpleShearSetup su = o.setup;
        su.d_gamma = dg;
        const CyclicResult r =
            SimpleShearTest(p, su).undrained_cyclic(c.crr, o.max_cycles, o.gamma_limit);
        substep.push_back({c.D_R, dg, r.cycles_to_limit, r.wall_seconds});
      }
    }
  }
  if (o.protocol == "verification") {
    // a loose-of-critical sample (xi_R0 = +0.06 at 1 atm) for the drained contraction
    const Calibration loose{0.20, 476, 0.53, 0.0};
    SimpleShearTest test(with_calibration(base, loose), o.setup);
    auto rows = rows_of(test.monotonic(true, o.gamma_max), 400, loose.D_R);
    mono.insert(mono.end(), rows.begin(), rows.end());
  }
  if (!cyclic.empty()) write_table(dir + "pm4sand_undrained_cyclic.csv", record_header, cyclic);
  if (!csr_n.empty())
    write_table(dir + "pm4sand_csr_n.csv", {"D_R", "CSR", "cycles_to_limit", "wall_s"}, csr_n);
  if (!mono.empty())
    write_table(dir + (o.protocol == "undrained-monotonic" ? "pm4sand_undrained_monotonic.csv"
                                                           : "pm4sand_drained_monotonic.csv"),
                record_header, mono);
  if (!damping.empty())
    write_table(dir + "pm4sand_modulus_damping.csv",
                {"D_R", "gamma_amplitude", "G_over_G_max", "damping_ratio"}, damping);
  if (!substep.empty())
    write_table(dir + "pm4sand_substep.csv", {"D_R", "d_gamma", "cycles_to_limit", "wall_s"},
                substep);
  manifest["wall_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  core::write_file_atomically(dir + "run.json", manifest.dump(2) + "\n");
  if (o.plots) {
    const std::string script = data_dir() + "/scripts/plot_element_test.py";
    const char* env_python = std::getenv("GEOHAZARD_PYTHON");
    const std::string python = env_python ? env_python : GEOHAZARD_PYTHON;
    const std::string cmd = python + " \"" + script + "\" \"" + o.output_dir + "\"";
    if (std::system(cmd.c_str()) != 0)
      core::Log::warning("plotting failed (python3 with matplotlib needed): " + cmd);
  }
  return core::exit_ok;
}

}  // namespace geohazard::pipelines

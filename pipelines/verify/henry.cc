#include "pipelines/verify/henry.h"

#include <omp.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "core/clock.h"
#include "core/log.h"
#include "pipelines/scene.h"
#include "pipelines/verify/case_runner.h"
#include "sph/transport.h"
#include "sph/wall_boxes.h"

namespace geohazard::pipelines {

namespace {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

/// Gauss-Legendre nodes and weights on [0, length] (Golub & Welsch).
void gauss_legendre(int n, double length, Vector& x, Vector& w) {
  Matrix J = Matrix::Zero(n, n);
  for (int k = 1; k < n; ++k) J(k, k - 1) = J(k - 1, k) = k / std::sqrt(4.0 * k * k - 1);
  Eigen::SelfAdjointEigenSolver<Matrix> eig(J);
  x = (eig.eigenvalues().array() + 1) * 0.5 * length;
  w = eig.eigenvectors().row(0).transpose().array().square() * length;
}

/// The Galerkin matrix of the field F (Gy x Gx on the grid) between the test functions
/// ty(p, y) tx(q, x) and the trial functions ry(p', y) rx(q', x): row p Q + q, column p' Q' + q'.
Matrix project(const Matrix& ty, const Matrix& tx, const Matrix& F, const Matrix& ry,
               const Matrix& rx, const Vector& wy, const Vector& wx) {
  const int P = ty.rows(), Q = tx.rows(), P2 = ry.rows(), Q2 = rx.rows();
  Matrix out(P * Q, P2 * Q2);
  for (int p = 0; p < P; ++p)
    for (int p2 = 0; p2 < P2; ++p2) {
      // h(x) = sum_y w_y ty_p ry_p' F(y, x)
      const Vector yweight = (ty.row(p).array() * ry.row(p2).array()).transpose() * wy.array();
      const Vector h = F.transpose() * yweight;
      const Matrix block = tx * (h.array() * wx.array()).matrix().asDiagonal() * rx.transpose();
      out.block(p * Q, p2 * Q2, Q, Q2) = block;
    }
  return out;
}

/// y- and x-functions of the bases on the grid (rows: modes, columns: points).
struct Basis {
  Matrix sy, dsy, ddsy;  ///< sin(m pi y), m = 1..M
  Matrix cx, dcx, ddcx;  ///< cos(n pi x / xi), n = 0..N
  Matrix cy, dcy, ddcy;  ///< cos(r pi y), r = 0..M
  Matrix sx, dsx, ddsx;  ///< sin(s pi x / xi), s = 1..N
};

Basis basis_on(const Vector& y, const Vector& x, int M, int N, double xi) {
  Basis b;
  const int Gy = y.size(), Gx = x.size();
  b.sy.resize(M, Gy);
  b.dsy = b.ddsy = b.sy;
  b.cy.resize(M + 1, Gy);
  b.dcy = b.ddcy = b.cy;
  b.cx.resize(N + 1, Gx);
  b.dcx = b.ddcx = b.cx;
  b.sx.resize(N, Gx);
  b.dsx = b.ddsx = b.sx;
  for (int k = 0; k < Gy; ++k) {
    for (int m = 1; m <= M; ++m) {
      const double w = m * M_PI;
      b.sy(m - 1, k) = std::sin(w * y[k]);
      b.dsy(m - 1, k) = w * std::cos(w * y[k]);
      b.ddsy(m - 1, k) = -w * w * std::sin(w * y[k]);
    }
    for (int r = 0; r <= M; ++r) {
      const double w = r * M_PI;
      b.cy(r, k) = std::cos(w * y[k]);
      b.dcy(r, k) = -w * std::sin(w * y[k]);
      b.ddcy(r, k) = -w * w * std::cos(w * y[k]);
    }
  }
  for (int k = 0; k < Gx; ++k) {
    for (int n = 0; n <= N; ++n) {
      const double w = n * M_PI / xi;
      b.cx(n, k) = std::cos(w * x[k]);
      b.dcx(n, k) = -w * std::sin(w * x[k]);
      b.ddcx(n, k) = -w * w * std::cos(w * x[k]);
    }
    for (int s = 1; s <= N; ++s) {
      const double w = s * M_PI / xi;
      b.sx(s - 1, k) = std::sin(w * x[k]);
      b.dsx(s - 1, k) = w * std::cos(w * x[k]);
      b.ddsx(s - 1, k) = -w * w * std::sin(w * x[k]);
    }
  }
  return b;
}

/// The field sum_{p, q} coefficient(p, q) fy(p, y) fx(q, x) on the grid (Gy x Gx).
Matrix field(const Matrix& coefficients, const Matrix& fy, const Matrix& fx) {
  return fy.transpose() * coefficients * fx;
}

/// The projection sum_grid w_y w_x ty(p, y) tx(q, x) E(y, x) as a vector (row p Q + q).
Vector residual(const Matrix& ty, const Matrix& tx, const Matrix& E, const Vector& wy,
                const Vector& wx) {
  const Matrix R = ty * wy.asDiagonal() * E * wx.asDiagonal() * tx.transpose();
  Vector out(R.size());
  for (int p = 0; p < R.rows(); ++p)
    for (int q = 0; q < R.cols(); ++q) out[p * R.cols() + q] = R(p, q);
  return out;
}

}  // namespace

HenryReference henry_reference(double a, double b, double xi, int M, int N) {
  HenryReference ref;
  ref.M = M;
  ref.N = N;
  ref.a = a;
  ref.b = b;
  ref.xi = xi;
  // Products of three modes reach 3 M in y and 3 N in x: Gauss-Legendre with room beyond.
  Vector y, wy, x, wx;
  gauss_legendre(3 * M + 24, 1.0, y, wy);
  gauss_legendre(3 * N + 24, xi, x, wx);
  const Basis f = basis_on(y, x, M, N, xi);
  const int nA = M * (N + 1), nB = (M + 1) * N;
  Matrix A = Matrix::Zero(M, N + 1), B = Matrix::Zero(M + 1, N);
  const Matrix one = Matrix::Ones(y.size(), x.size());
  // The linear parts of the Jacobian.
  const Matrix J11 = project(f.sy, f.cx, one, f.ddsy, f.cx, wy, wx) +
                     project(f.sy, f.cx, one, f.sy, f.ddcx, wy, wx);
  const Matrix J12 = -(1 / a) * project(f.sy, f.cx, one, f.cy, f.dsx, wy, wx);
  const Matrix lapC = b * (project(f.cy, f.sx, one, f.ddcy, f.sx, wy, wx) +
                           project(f.cy, f.sx, one, f.cy, f.ddsx, wy, wx));
  double scale = 0;
  for (int it = 0; it < 50; ++it) {
    const Matrix psi_x = field(A, f.sy, f.dcx), psi_y = field(A, f.dsy, f.cx);
    const Matrix lap_psi = field(A, f.ddsy, f.cx) + field(A, f.sy, f.ddcx);
    const Matrix c_x = field(B, f.cy, f.dsx), c_y = field(B, f.dcy, f.sx);
    const Matrix lap_c = field(B, f.ddcy, f.sx) + field(B, f.cy, f.ddsx);
    const Matrix gx = (c_x.array() + 1 / xi).matrix();  // dC/dx
    const Matrix uy = (psi_y.array() + 1).matrix();     // dpsi/dy
    const Matrix E1 = lap_psi - (1 / a) * gx;
    const Matrix E2 =
        (b * lap_c.array() - uy.array() * gx.array() + psi_x.array() * c_y.array()).matrix();
    Vector F(nA + nB);
    F << residual(f.sy, f.cx, E1, wy, wx), residual(f.cy, f.sx, E2, wy, wx);
    const double norm = F.cwiseAbs().maxCoeff();
    if (it == 0) scale = norm;
    ref.residual = norm;
    ref.newton_iterations = it;
    if (norm < 1e-12 * scale) break;
    Matrix J(nA + nB, nA + nB);
    J.block(0, 0, nA, nA) = J11;
    J.block(0, nA, nA, nB) = J12;
    J.block(nA, 0, nB, nA) = -project(f.cy, f.sx, gx, f.dsy, f.cx, wy, wx) +
                             project(f.cy, f.sx, c_y, f.sy, f.dcx, wy, wx);
    J.block(nA, nA, nB, nB) = lapC - project(f.cy, f.sx, uy, f.cy, f.dsx, wy, wx) +
                              project(f.cy, f.sx, psi_x, f.dcy, f.sx, wy, wx);
    const Vector step = J.partialPivLu().solve(-F);
    for (int m = 0; m < M; ++m)
      for (int n = 0; n <= N; ++n) A(m, n) += step[m * (N + 1) + n];
    for (int r = 0; r <= M; ++r)
      for (int s = 0; s < N; ++s) B(r, s) += step[nA + r * N + s];
    if (it == 49) throw std::runtime_error("henry_reference: Newton's method did not converge");
  }
  ref.A.assign(A.data(), A.data() + A.size());
  ref.B.resize(nB);
  for (int r = 0; r <= M; ++r)
    for (int s = 0; s < N; ++s) ref.B[r * N + s] = B(r, s);
  return ref;
}

double HenryReference::concentration(double x, double y) const {
  double c = x / xi;
  for (int r = 0; r <= M; ++r) {
    const double cy = std::cos(r * M_PI * y);
    for (int s = 1; s <= N; ++s) c += B[r * N + s - 1] * cy * std::sin(s * M_PI * x / xi);
  }
  return c;
}

double HenryReference::isochlor(double level, double y) const {
  // Scan from the inland face in steps of xi / 2000, then bisect.
  const int steps = 2000;
  double x0 = 0, c0 = concentration(0, y);
  for (int k = 1; k <= steps; ++k) {
    const double x1 = xi * k / steps, c1 = concentration(x1, y);
    if ((c0 - level) * (c1 - level) <= 0 && c1 != c0) {
      double lo = x0, hi = x1;
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        ((concentration(mid, y) - level) * (c0 - level) > 0 ? lo : hi) = mid;
      }
      return 0.5 * (lo + hi);
    }
    x0 = x1;
    c0 = c1;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

namespace {
/// The x where the row's c first reaches level from the inland side (linear between
/// particles), NaN if it does not.
double row_isochlor(const std::vector<std::pair<double, double>>& row, double level) {
  for (std::size_t k = 1; k < row.size(); ++k) {
    const auto& [x0, c0] = row[k - 1];
    const auto& [x1, c1] = row[k];
    if ((c0 - level) * (c1 - level) <= 0 && c1 != c0)
      return x0 + (level - c0) / (c1 - c0) * (x1 - x0);
  }
  return std::numeric_limits<double>::quiet_NaN();
}
constexpr double levels[3] = {0.25, 0.5, 0.75};
/// Target of the issue: the 0.5 isochlor's toe within 5 %.
constexpr double target = 0.05;
}  // namespace

HenryLevel run_henry_level(const VerifyOptions& options, int level, bool open_sea,
                           const HenryReference& reference) {
  const double dp = 0.1 / std::pow(2.0, level);
  std::vector<std::string> overrides = {setting("sph.dp", dp)};
  if (open_sea) overrides.push_back("sph.transport.boundaries=1.99999, -1, 3, 2: open 1");
  const std::string name =
      std::string("henry-") + (open_sea ? "open-" : "") + "level" + std::to_string(level);
  // The toe at nine tenths of the run, for the steadiness.
  double toe_before = std::numeric_limits<double>::quiet_NaN();
  const Scene probe(options.scenes_dir + "/henry.prm", overrides);
  const double end = probe.parameters().real("sph.end_time");
  auto toe_of = [&](const sph::ParticleSet& ps) {
    const double* x = ps.data(sph::Field::position);
    const double* c = ps.data(sph::Field::concentration);
    std::vector<std::pair<double, double>> row;
    for (std::size_t i = 0; i < ps.n_active(); ++i)
      if (ps.kind()[i] == sph::Kind::fluid && std::abs(x[2 * i + 1] - 0.5 * dp) < 0.25 * dp)
        row.emplace_back(x[2 * i], c[i]);
    std::sort(row.begin(), row.end());
    return row_isochlor(row, 0.5);
  };
  const CaseRun run =
      run_case(options, options.scenes_dir + "/henry.prm", overrides, name, {0.9 * end},
               [&](double, const sph::ParticleSet& ps) { toe_before = toe_of(ps); });
  const sph::SphStage& stage = *run.scene->sph_stage();
  const auto& prm = run.scene->parameters();
  const auto& transport = dynamic_cast<const sph::TransportModule&>(stage.module(0));
  const auto& ps = stage.particles();
  const double L = prm.tuples("geometry.tank")[0][2], d = prm.tuples("geometry.tank")[0][3];
  HenryLevel out;
  out.result = level_result(run, level, dp);
  const double* x = ps.data(sph::Field::position);
  const double* c = ps.data(sph::Field::concentration);
  out.c_min = 1e300;
  out.c_max = -1e300;
  std::map<long, std::vector<std::pair<double, double>>> rows;
  for (std::size_t i = 0; i < ps.n_active(); ++i) {
    if (ps.kind()[i] != sph::Kind::fluid) continue;
    rows[std::lround(x[2 * i + 1] / dp - 0.5)].emplace_back(x[2 * i], c[i]);
    out.c_min = std::min(out.c_min, c[i]);
    out.c_max = std::max(out.c_max, c[i]);
  }
  const double toe_x = toe_of(ps);
  out.toe = L - toe_x;
  out.toe_reference = L - d * reference.isochlor(0.5, 0);
  out.toe_error = std::abs(out.toe - out.toe_reference) / out.toe_reference;
  out.steady_change = std::abs(toe_x - toe_before) / out.toe;
  for (auto& [k, row] : rows) {
    std::sort(row.begin(), row.end());
    const double y = (k + 0.5) * dp;
    out.row_y.push_back(y);
    for (int l = 0; l < 3; ++l) {
      // A row whose c stays below the level reaches it beyond its last particle, at the sea
      // face within dp / 2: its crossing is taken there.
      double xs = row_isochlor(row, levels[l]);
      if (!std::isfinite(xs) && row.back().second < levels[l]) xs = row.back().first;
      double xr = d * reference.isochlor(levels[l], y / d);
      if (!std::isfinite(xr)) xr = L;
      out.sph_x[l].push_back(xs);
      out.ref_x[l].push_back(xr);
      const double e = std::isfinite(xs) ? std::abs(xs - xr) : L;
      out.isochlor_error[l] = std::max(out.isochlor_error[l], e / out.toe_reference);
    }
  }
  const auto& b = transport.balance();
  out.balance_error =
      std::abs(transport.solute(ps) - transport.initial_solute() - (b.in - b.out - b.decayed)) /
      b.in;
  out.result.error = out.toe_error;
  out.result.passed = out.toe_error <= target;
  return out;
}

namespace {
/// The toe of the 0.5 isochlor on the base row from the sea, and the particles' c in id order.
struct WedgeState {
  double toe = 0;
  std::vector<double> c;
};
WedgeState wedge_state(const sph::ParticleSet& ps, double dp, double L) {
  const double* x = ps.data(sph::Field::position);
  const double* c = ps.data(sph::Field::concentration);
  std::vector<std::pair<double, double>> row;
  WedgeState s;
  std::vector<std::pair<int, double>> by_id;
  for (std::size_t i = 0; i < ps.n_active(); ++i) {
    if (ps.kind()[i] != sph::Kind::fluid) continue;
    by_id.emplace_back(ps.id()[i], c[i]);
    if (std::abs(x[2 * i + 1] - 0.5 * dp) < 0.25 * dp) row.emplace_back(x[2 * i], c[i]);
  }
  std::sort(row.begin(), row.end());
  std::sort(by_id.begin(), by_id.end());
  s.toe = L - row_isochlor(row, 0.5);
  for (const auto& [id, ci] : by_id) s.c.push_back(ci);
  return s;
}
}  // namespace

WedgeLevel run_wedge_level(const VerifyOptions& options, int level) {
  const double dp = 0.1 / std::pow(2.0, level);
  const std::string scene_file = options.scenes_dir + "/henry.prm";
  const double heads[2] = {1.036, 1.030};
  const Scene probe(scene_file, {});
  const double T = probe.parameters().real("sph.end_time");
  const double L = probe.parameters().tuples("geometry.tank")[0][2];
  // The inland head as given: one value, or the series of the changes.
  auto overrides = [&](const std::string& inland, double end) {
    return std::vector<std::string>{
        setting("sph.dp", dp),
        "sph.transport.heads=-1, -1, 0.00001, 2: head " + inland + "; 1.99999, -1, 3, 2: sea 1",
        setting("sph.end_time", end), "output.checkpoint_wall_seconds=1e9",
        "output.visual_interval=0"};
  };
  auto number = [](double v) {
    std::ostringstream m;
    m.precision(17);
    m << v;
    return m.str();
  };
  WedgeLevel out;
  out.dp = dp;
  out.head_a = heads[0];
  out.head_b = heads[1];
  const auto t0 = std::chrono::steady_clock::now();
  WedgeState rest[2], changed[2];
  for (int k = 0; k < 2; ++k) {
    const std::string name =
        "henry-wedge-level" + std::to_string(level) + "-head" + std::to_string(k);
    const CaseRun run = run_case(options, scene_file, overrides(number(heads[k]), T), name);
    rest[k] = wedge_state(run.scene->sph_stage()->particles(), dp, L);
    out.particles = run.result.n_fluid + run.result.n_wall;
  }
  // One run with the head as a time series: H_A to T (its steady state from rest), lowered to
  // H_B for 2 T, raised back to H_A for 2 T; the state just before the raise and at the end.
  const std::string series = number(heads[0]) + " @ 0, " + number(heads[0]) + " @ " + number(T) +
                             ", " + number(heads[1]) + " @ " + number(T) + ", " + number(heads[1]) +
                             " @ " + number(3 * T) + ", " + number(heads[0]) + " @ " +
                             number(3 * T);
  const double before_raise = 3 * T * (1 - 1e-6);
  const CaseRun run =
      run_case(options, scene_file, overrides(series, 5 * T),
               "henry-wedge-level" + std::to_string(level) + "-series", {before_raise},
               [&](double, const sph::ParticleSet& ps) { changed[1] = wedge_state(ps, dp, L); });
  changed[0] = wedge_state(run.scene->sph_stage()->particles(), dp, L);
  out.toe_a = rest[0].toe;
  out.toe_b = rest[1].toe;
  out.toe_a_from_b = changed[0].toe;
  out.toe_b_from_a = changed[1].toe;
  for (std::size_t i = 0; i < rest[0].c.size(); ++i) {
    out.c_error_a = std::max(out.c_error_a, std::abs(changed[0].c[i] - rest[0].c[i]));
    out.c_error_b = std::max(out.c_error_b, std::abs(changed[1].c[i] - rest[1].c[i]));
  }
  out.wall_seconds = core::seconds_since(t0);
  return out;
}

int verify_henry(const VerifyOptions& options) {
  // Henry's a and b from the scene's constants: a = Q / (K d (rho_s - rho_0) / rho_0),
  // b = n D / Q, with Q the inflow per metre of the inland face.
  const Scene scene(options.scenes_dir + "/henry.prm", {});
  const auto& prm = scene.parameters();
  const double d = prm.tuples("geometry.tank")[0][3], L = prm.tuples("geometry.tank")[0][2];
  const double K = prm.real("sph.transport.hydraulic_conductivity");
  const double rho0 = prm.real("sph.transport.fluid_density"),
               rhos = prm.real("sph.transport.solute_density");
  const double n = prm.real("sph.transport.porosity"),
               D = prm.real("sph.transport.molecular_diffusion");
  double q_in = 0;  // the inflow [m/s] over the inland face of height d
  for (const auto& box : sph::read_wall_boxes(prm, "sph.transport.heads", 2,
                                              {"head", "sea", "inflow"}, "H", "the value"))
    if (box.word == "inflow") q_in = box.value;
  const double Q = q_in * d;
  const double a = Q / (K * d * (rhos - rho0) / rho0), b = n * D / Q;
  const HenryReference coarse = henry_reference(a, b, L / d, 12, 24);
  const HenryReference reference = henry_reference(a, b, L / d, 16, 32);
  {
    std::ostringstream m;
    m << "  henry: a = " << a << ", b = " << b << "; Fourier-Galerkin toe of the 0.5 isochlor "
      << d * (L / d - reference.isochlor(0.5, 0)) << " m from the sea (16 x 33 modes; "
      << d * (L / d - coarse.isochlor(0.5, 0)) << " m with 12 x 25), "
      << reference.newton_iterations << " Newton iterations";
    core::Log::info(m.str());
  }
  int status = 0;
  for (int variant = 0; variant < 2; ++variant) {
    std::vector<std::vector<double>> rows, profile;
    std::vector<LevelResult> results;
    for (int k = 0; k < options.levels; ++k) {
      const HenryLevel l = run_henry_level(options, k, variant == 1, reference);
      results.push_back(l.result);
      rows.push_back({double(k), l.result.dp, double(l.result.particles), double(l.result.steps),
                      l.result.wall_seconds, l.toe, l.toe_reference, l.toe_error,
                      l.isochlor_error[0], l.isochlor_error[1], l.isochlor_error[2], l.c_min,
                      l.c_max, l.steady_change, l.balance_error, l.result.passed ? 1.0 : 0.0});
      std::ostringstream m;
      m << "  henry " << (variant ? "open sea" : "Henry's sea") << " level " << k
        << ": dp = " << l.result.dp << " m, " << l.result.particles << " particles, "
        << l.result.wall_seconds << " s, toe " << l.toe << " m from the sea (reference "
        << l.toe_reference << "), error " << 100 * l.toe_error
        << " %, isochlors 0.25 / 0.5 / 0.75 within " << 100 * l.isochlor_error[0] << " / "
        << 100 * l.isochlor_error[1] << " / " << 100 * l.isochlor_error[2]
        << " % of the toe distance, c in [" << l.c_min << ", " << l.c_max
        << "], toe change over the last tenth " << 100 * l.steady_change << " %";
      core::Log::info(m.str());
      if (k + 1 == options.levels)
        for (std::size_t r = 0; r < l.row_y.size(); ++r)
          profile.push_back({l.row_y[r], l.sph_x[0][r], l.ref_x[0][r], l.sph_x[1][r], l.ref_x[1][r],
                             l.sph_x[2][r], l.ref_x[2][r]});
    }
    const std::string stem = variant == 0 ? "henry" : "henry-open-sea";
    write_table(
        options.output_dir + "/" + stem + ".csv",
        {"level", "dp [m]", "particles", "steps", "wall [s]",
         "toe of the 0.5 isochlor from the sea [m]", "toe reference [m]", "error (toe, relative)",
         "isochlor 0.25 error / toe", "isochlor 0.5 error / toe", "isochlor 0.75 error / toe",
         "c min", "c max", "toe change, last tenth", "solute balance error", "passed"},
        rows);
    write_table(options.output_dir + "/" + stem + "-isochlors.csv",
                {"y [m]", "x of c = 0.25 [m]", "reference", "x of c = 0.5 [m]", "reference",
                 "x of c = 0.75 [m]", "reference"},
                profile);
    // The open sea is the variant reported beside Henry's condition, without a target.
    if (variant == 0 && !results.back().passed) status = 1;
  }
  // The transient wedge, at the first two levels.
  std::vector<std::vector<double>> rows;
  for (int k = 0; k < std::min(2, options.levels); ++k) {
    const WedgeLevel w = run_wedge_level(options, k);
    rows.push_back({double(k), w.dp, double(w.particles), w.wall_seconds, w.toe_a, w.toe_b,
                    w.toe_b_from_a, w.toe_a_from_b, w.c_error_b, w.c_error_a});
    std::ostringstream m;
    m << "  henry wedge level " << k << ": toe " << w.toe_a << " m at the inland head " << w.head_a
      << " m, " << w.toe_b << " m at " << w.head_b << " m (from rest); after the change of head "
      << w.toe_b_from_a << " and " << w.toe_a_from_b << " m, c within " << w.c_error_b << " and "
      << w.c_error_a << " of the steady states from rest";
    core::Log::info(m.str());
    // Each change reaches the steady state of its head, and lowering the head moves the wedge
    // inland.
    if (!(w.toe_b > w.toe_a) || w.c_error_a > 1e-3 || w.c_error_b > 1e-3) status = 1;
  }
  write_table(options.output_dir + "/henry-wedge.csv",
              {"level", "dp [m]", "particles", "wall [s]", "toe at H = 1.036 m from rest [m]",
               "toe at H = 1.030 m from rest [m]", "toe at 1.030 m from 1.036 m [m]",
               "toe at 1.036 m from 1.030 m [m]", "max |c - c_rest| at 1.030 m",
               "max |c - c_rest| at 1.036 m"},
              rows);
  return status;
}

}  // namespace geohazard::pipelines

#include "quadmpc/app/commands.hpp"

#include <cmath>
#include <sstream>

#include "quadmpc/io/files.hpp"
#include "quadmpc/scenario/loader.hpp"

namespace quadmpc::app {

namespace {

template <typename M>
nlohmann::json matrix_json(const M& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}


std::string fmt(double v, int precision = 6) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

}  // namespace

LoadedScenario load(const std::string& path, const std::vector<std::string>& overrides) {
  LoadedScenario l;
  if (path.empty()) {
    l.source = "<embedded paper.yaml>";
    l.scenario = load_scenario_string(default_scenario_yaml(), l.source, overrides, &l.locations);
  } else {
    l.source = path;
    l.scenario = load_scenario_file(path, overrides, &l.locations);
  }
  return l;
}

template <int NX>
nlohmann::json analysis_json(const Scenario& s, const sim::BasicControllerDesign<NX>& d) {
  nlohmann::json j;
  j["scenario"] = s.name;
  j["model"] = std::string(enum_name(s.controller.model));
  j["controller"] = std::string(enum_name(s.controller.type));
  j["states"] = NX;
  j["discretization"] = std::string(enum_name(s.controller.discretization));
  j["dt"] = s.controller.dt;
  j["vehicle"] = {{"mass", s.vehicle.mass},
                  {"arm_length", s.vehicle.arm_length},
                  {"inertia", {s.vehicle.inertia(0), s.vehicle.inertia(1), s.vehicle.inertia(2)}},
                  {"yaw_moment_coefficient", s.vehicle.yaw_moment_coefficient},
                  {"radius", s.vehicle.radius},
                  {"gravity", s.gravity},
                  {"hover_force_per_rotor", d.params.hover_force()}};
  j["units"] = {{"state", NX == kFullStates
                               ? "[x, y, z] m, [vx, vy, vz] m/s, [phi, theta] rad, [phidot, thetadot] rad/s, psi rad, r rad/s"
                               : "[x, y, z] m, [vx, vy, vz] m/s, [phi, theta] rad, [phidot, thetadot] rad/s"},
                {"input", "rotor force deviation from m g / 4, N"},
                {"disturbance", "wind acceleration, m/s^2"}};
  j["Ac"] = matrix_json(d.continuous.Ac);
  j["Bc"] = matrix_json(d.continuous.Bc);
  j["A"] = matrix_json(d.discrete.A);
  j["B"] = matrix_json(d.discrete.B);
  j["Bd"] = matrix_json(d.discrete.Bd);
  j["Q"] = matrix_json(d.Q);
  j["R"] = matrix_json(d.R);
  j["P"] = matrix_json(d.dare.P);
  j["K"] = matrix_json(d.dare.K);
  j["dare_residual"] = d.dare.residual;
  j["closed_loop_spectral_radius"] = d.dare.closed_loop_spectral_radius;
  j["controllability_rank"] = d.controllability_rank;
  j["observability_rank"] = d.observer.observability_rank;
  j["hautus_rank"] = d.observer.hautus_rank;
  j["observer_design"] = std::string(enum_name(s.observer.design));
  j["observer_gain"] = matrix_json(d.observer.L);
  j["observer_process_covariance"] = matrix_json(d.process_covariance);
  j["observer_measurement_covariance"] = matrix_json(d.measurement_covariance);
  if (s.observer.design == ObserverDesignMethod::kKalman)
    j["observer_error_covariance"] = matrix_json(d.observer.error_covariance);
  nlohmann::json eig = nlohmann::json::array();
  for (const auto& z : d.observer.achieved) eig.push_back({z.real(), z.imag()});
  j["observer_eigenvalues"] = eig;
  nlohmann::json req = nlohmann::json::array();
  for (const auto& z : s.observer.eigenvalues) req.push_back({z.real(), z.imag()});
  j["observer_eigenvalues_requested"] = req;
  j["observer_eigenvalue_error"] = d.observer.max_eigenvalue_error;
  j["terminal_set"] = {{"c", d.terminal_level},
                       {"c_max", sim::number_or_null(d.terminal_at_goal.c_max)},
                       {"binding", d.terminal_at_goal.binding},
                       {"evaluated_at", "final goal, hover target without wind, halfplanes facing the goal"}};
  return j;
}

template <int NX>
std::string analysis_text(const Scenario& s, const sim::BasicControllerDesign<NX>& d) {
  QUADMPC_MODEL_TYPES(NX);
  std::ostringstream o;
  o.precision(6);
  o << "scenario " << s.name << ": linear model at hover, "
    << (s.controller.discretization == Discretization::kZoh ? "exact zero-order hold" : "forward Euler")
    << ", dt = " << s.controller.dt << " s\n";
  if (s.controller.type == ControllerKind::kNmpc)
    o << "  controller nmpc: predicts with the nonlinear rigid body (RK4, " << s.controller.nmpc.substeps
      << " substeps per period, solver " << enum_name(s.controller.nmpc.solver)
      << "); this linear design gives its observer gain, DARE terminal cost and terminal set\n";
  o << "  vehicle: m = " << s.vehicle.mass << " kg, L = " << s.vehicle.arm_length << " m, I = diag("
    << s.vehicle.inertia(0) << ", " << s.vehicle.inertia(1) << ", " << s.vehicle.inertia(2)
    << ") kg m^2, hover force " << d.params.hover_force() << " N per rotor\n";
  o << "  controllability rank of (A, B): " << d.controllability_rank << " of " << kStates << "\n";
  o << "  DARE: relative residual " << d.dare.residual << ", spectral radius of A - BK "
    << d.dare.closed_loop_spectral_radius << "\n";
  o << "  LQR gain K (u = -K e), 4 x " << kStates << ":\n";
  for (int i = 0; i < kInputs; ++i) {
    o << "    ";
    for (int jj = 0; jj < kStates; ++jj) o << (jj ? " " : "") << fmt(d.dare.K(i, jj), 4);
    o << "\n";
  }
  o << "  observability rank of (A, C): " << d.observer.observability_rank << " of " << kStates
    << "; Hautus rank of the augmented system: " << d.observer.hautus_rank << " of " << kAugmented << "\n";
  o << "  observer eigenvalues of A_aug - L C_aug (achieved):";
  for (const auto& z : d.observer.achieved) {
    o << " " << fmt(z.real(), 5);
    if (z.imag() != 0.0) o << (z.imag() > 0 ? "+" : "") << fmt(z.imag(), 5) << "i";
  }
  o << "\n  largest eigenvalue error: " << d.observer.max_eigenvalue_error << "\n";
  if (s.observer.design == ObserverDesignMethod::kKalman)
    o << "  Kalman design (" << enum_name(s.observer.kalman.gain) << " gain): W = diag("
      << d.process_covariance(0, 0) << " x 3, " << d.process_covariance(3, 3) << " x " << kStates - 3 << ", "
      << d.process_covariance(kAugmented - 1, kAugmented - 1) << " x 3) per period, V = diag("
      << d.measurement_covariance(0, 0) << " x 3, " << d.measurement_covariance(3, 3) << " x " << kStates - 3
      << ")\n";
  o << "  terminal set e'Pe <= c: c = " << d.terminal_level << ", c_max = " << d.terminal_at_goal.c_max
    << " (binding: " << d.terminal_at_goal.binding << ", at the final goal)\n";
  return o.str();
}


template nlohmann::json analysis_json(const Scenario&, const sim::BasicControllerDesign<kPaperStates>&);
template nlohmann::json analysis_json(const Scenario&, const sim::BasicControllerDesign<kFullStates>&);
template std::string analysis_text(const Scenario&, const sim::BasicControllerDesign<kPaperStates>&);
template std::string analysis_text(const Scenario&, const sim::BasicControllerDesign<kFullStates>&);

std::string summary_text(const sim::Summary& s, const std::filesystem::path& out_dir,
                         const std::vector<std::string>& files, LogFiles logs) {
  std::ostringstream o;
  o.precision(4);
  o << s.name << " (seed " << s.seed << "): ";
  if (s.reached_goal) o << "goal reached at t = " << *s.time_to_goal << " s";
  else o << "goal NOT reached";
  o << ", final error " << s.final_position_error << " m, " << s.collisions << " collisions, min clearance "
    << s.min_clearance << " m\n";
  o << "  max tilt " << s.max_tilt << " rad, max yaw " << s.max_yaw << " rad, stage 2 from t = "
    << (s.stage2_start_time ? fmt(*s.stage2_start_time, 4) + " s" : std::string("never")) << "\n";
  o << "  solves: " << s.steps << " steps, " << s.solver_failures << " failures, " << s.fallbacks
    << " fallbacks; solve time mean " << s.solve_time_ms.mean << " ms, p95 " << s.solve_time_ms.p95
    << " ms, max " << s.solve_time_ms.max << " ms; wall time " << s.wall_time_s << " s\n";
  o << "  disturbance estimate error " << s.disturbance_estimate_error << " m/s^2, state estimate RMSE "
    << s.state_estimate_rmse << "\n";
  o << "  wrote ";
  for (std::size_t i = 0; i < files.size(); ++i) o << (i ? ", " + files[i] : (out_dir / files[i]).string());
  if (logs == LogFiles::kNone) o << " (no log.csv: --logs none)";
  o << "\n";
  return o.str();
}

std::filesystem::path fresh_output_dir(const std::string& scenario_name) {
  std::filesystem::path p = scenario_name;
  for (int i = 2; std::filesystem::exists(p); ++i) p = scenario_name + "-" + std::to_string(i);
  return p;
}

void prepare_output_dir(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(dir, ec);
  if (fs::exists(status) && !fs::is_directory(status))
    throw InputError("--out", 0, 0, "",
                     "cannot write the run into '" + dir.string() + "' (expected a folder or a new path, got an existing file)");
  fs::create_directories(dir, ec);
  if (ec)
    throw InputError("--out", 0, 0, "", "cannot create the output folder '" + dir.string() + "' (" + ec.message() + ")");
}

std::optional<LogFiles> parse_log_files(const std::string& text) {
  if (text == "full") return LogFiles::kFull;
  if (text == "none") return LogFiles::kNone;
  return std::nullopt;
}

std::vector<std::string> write_run(const std::filesystem::path& dir, const Scenario& s, const sim::RunResult& r,
                                   LogFiles logs, io::Flush flush) {
  std::filesystem::create_directories(dir);
  std::vector<std::string> files;
  const auto write = [&](const std::string& name, const std::string& text) {
    io::write_file_atomic(dir / name, text, flush);
    files.push_back(name);
  };
  write("scenario.resolved.yaml", to_yaml(s));
  if (logs == LogFiles::kFull) {
    write("log.csv", sim::log_csv(r));
    if (!s.obstacles.empty()) write("halfplanes.csv", sim::halfplanes_csv(r));
    if (obstacles::any_moving(s.obstacles)) write("obstacles.csv", sim::obstacles_csv(s, r));
  }
  write("summary.json", sim::summary_json(r.summary).dump(2) + "\n");
  return files;
}

}  // namespace quadmpc::app

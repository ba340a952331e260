// Prints the convergence table of the README: mean electrical power of the paper's RK4 at
// dt = 0.02 ... 0.0025 s and of the adaptive scheme at three tolerances, with the energy-balance
// residual, for Table 1, a load-threshold (sliding) case and a strong static-friction case.
//   build/bench/convergence
#include <fmt/format.h>

#include <cmath>
#include <string>
#include <vector>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/run/simulate.hpp"

int main() {
  struct Case {
    const char* name;
    std::vector<std::string> overrides;
  };
  const std::vector<Case> cases = {
      {"Table 1", {}},
      {"L = 100 RPM (sliding)", {"control.threshold_rpm=100"}},
      {"T_start = 80 N m, I = 0.25", {"generator.start_torque=80", "pto.inertia=0.25"}},
  };
  fmt::print(
      "| case | scheme | step / tolerance | mean P_e [W] | rel. diff. to adaptive 1e-10 | "
      "energy residual | RHS evaluations |\n|---|---|---|---|---|---|---|\n");
  for (const auto& c : cases) {
    wavebuoy::ConfigBuilder b;
    for (const auto& o : c.overrides) b.apply_override(o);
    wavebuoy::Config cfg = b.build();
    cfg.sim.rtol = cfg.sim.atol = 1e-10;
    const double ref = wavebuoy::simulate(cfg).summary.mean_electrical_power_w;
    auto row = [&](const wavebuoy::Config& k, const std::string& label) {
      const wavebuoy::Summary s = wavebuoy::simulate(k).summary;
      fmt::print("| {} | {} | {} | {:.6f} | {:.2e} | {:.1e} | {} |\n", c.name, s.scheme, label,
                 s.mean_electrical_power_w, std::abs(s.mean_electrical_power_w - ref) / ref,
                 s.energy.residual, s.rhs_evaluations);
    };
    for (double dt : {0.02, 0.01, 0.005, 0.0025}) {
      wavebuoy::Config k = cfg;
      k.sim.scheme = wavebuoy::Scheme::rk4;
      k.sim.dt = dt;
      row(k, fmt::format("dt = {}", dt));
    }
    for (double tol : {1e-6, 1e-8, 1e-10}) {
      wavebuoy::Config k = cfg;
      k.sim.rtol = k.sim.atol = tol;
      row(k, fmt::format("rtol = atol = {:g}", tol));
    }
  }
  return 0;
}

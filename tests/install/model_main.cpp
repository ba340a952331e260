// Consumer of the installed wavebuoy::model alone (no optimizer libraries): runs the paper's
// Table 1 case and checks its mean electrical power, and solves one MPC problem (the library's
// private QP solver, Clp, linked through wavebuoy::model). Exits non-zero on any failure.
#include <cmath>
#include <exception>
#include <iostream>
#include <vector>

#include <wavebuoy/control/mpc.hpp>

#include <wavebuoy/config/config.hpp>
#include <wavebuoy/run/simulate.hpp>

int main() {
  try {
    const wavebuoy::Config config = wavebuoy::ConfigBuilder{}.build();
    const wavebuoy::Result r = wavebuoy::simulate(config);
    const double p = r.summary.mean_electrical_power_w;
    if (!(std::abs(p - 582.11) < 0.01)) {
      std::cerr << "Table 1 gave " << p << " W, expected 582.11 W\n";
      return 1;
    }
    std::cout << "installed wavebuoy::model: Table 1 mean electrical power " << p << " W\n";
    // A mass-spring released 0.5 m from rest, no excitation: the MPC absorbs its energy.
    wavebuoy::control::MpcModel model;
    model.mass = 4e5;
    model.stiffness = 7.7e5;
    wavebuoy::control::MpcOptions options;
    options.max_force = 1e6;
    wavebuoy::control::MpcController mpc(model, options);
    const std::vector<double> state = {0.5, 0.0};
    const std::vector<double> excitation(mpc.steps() + 1, 0.0);
    const auto& s = mpc.solve(state, excitation, 0.0);
    if (!s.optimal || !(s.predicted_energy > 0.0)) {
      std::cerr << "MPC: " << s.status << ", predicted energy " << s.predicted_energy << " J\n";
      return 1;
    }
    std::cout << "installed wavebuoy::model: MPC " << s.status << ", " << s.predicted_energy
              << " J of " << 0.5 * model.stiffness * 0.25 << " J\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "model consumer failed: " << e.what() << '\n';
    return 1;
  }
}

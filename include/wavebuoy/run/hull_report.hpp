// `wavebuoy hull` (docs/model.md §18.6, docs/guide/hull-command.md): a configuration's hull at its
// draft (volume, waterplane, centre of buoyancy, equilibrium, C33, natural periods) and its wetted
// surface as a panel mesh for a BEM solver.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/io/mesh.hpp"
#include "wavebuoy/run/inputs.hpp"

namespace wavebuoy {

struct HullReport {
  std::string shape;  // buoy.shape
  double rho = 0.0, g = 0.0, mass = 0.0, spool_tension = 0.0;
  double keel = 0.0, top = 0.0, max_radius = 0.0, total_volume = 0.0;  // body coordinates
  HullDraft equilibrium;  // the static equilibrium of the mass with T0 (or buoy.draft)
  HullDraft at;           // where the numbers below are taken: --draft, else `equilibrium`
  double volume = 0.0, waterplane = 0.0;  // submerged volume [m^3], waterplane area [m^2]
  double z_buoyancy = 0.0;                // centre of buoyancy below the still water [m]
  double stiffness = 0.0;                 // C33 = rho g A_wp [N/m]
  double period_dry = 0.0;                // 2 pi sqrt(m / C33) at the equilibrium [s]
  // With hydro.bem_file: the database's A_inf (at the configuration's rho, g), the natural period
  // with it, and the body check of docs/model.md §14.8 (empty: passed).
  std::string bem_file;
  std::size_t bem_body = 0;
  double added_mass_inf = 0.0, period_bem = 0.0;
  std::string bem_check;
};

// The hull of `config` (buoy_hull) at the draft `draft` (keel depth [m]; none: the equilibrium
// draft, or buoy.draft). Throws ConfigError (key --draft) for a draft outside (0, height).
HullReport hull_report(const Config& config, std::optional<double> draft = std::nullopt);
nlohmann::json hull_report_json(const HullReport& report);
std::string hull_report_text(const HullReport& report);

// The wetted surface of the report's hull at its draft, with about `panels` panels.
mesh::PanelMesh hull_mesh(const Config& config, const HullReport& report, std::size_t panels);

}  // namespace wavebuoy

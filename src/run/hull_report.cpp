// docs/model.md §18.6: `wavebuoy hull`'s report and mesh.
#include "wavebuoy/run/hull_report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "wavebuoy/bem/database.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/model/hull.hpp"

namespace wavebuoy {

HullReport hull_report(const Config& c, std::optional<double> draft) {
  const std::shared_ptr<const hull::Hull> h = buoy_hull(c);
  HullReport r;
  r.shape = hull::shape_name(h->shape());
  r.rho = c.water.density;
  r.g = c.water.gravity;
  r.mass = buoy_mass(c);
  r.spool_tension = c.pto.type == PtoKind::chain ? c.pto.spool_tension : 0.0;
  r.keel = h->keel();
  r.top = h->top();
  r.max_radius = h->max_radius();
  r.total_volume = h->total_volume();
  try {
    r.equilibrium = hull_draft(c, *h);
  } catch (const std::domain_error& e) {
    throw ConfigError(SourceLocation{"buoy.mass"}, "buoy.mass",
                      fmt::format("the hull cannot float with buoy.mass = {:g} kg and T0 = {:g} N: "
                                  "{}",
                                  r.mass, r.spool_tension, e.what()));
  }
  r.at = r.equilibrium;
  if (draft) {
    if (!(*draft > 0.0 && *draft < h->height()))
      throw ConfigError(SourceLocation{"--draft"}, "",
                        fmt::format("--draft = {:g} m: the keel's depth must be in (0, {:g}) m, "
                                    "the hull's height",
                                    *draft, h->height()));
    r.at.draft = *draft;
    r.at.water_level = h->keel() + *draft;
    r.at.origin = fmt::format("--draft {:g}", *draft);
  }
  const double s = r.at.water_level;
  r.volume = h->submerged_volume(s);
  r.waterplane = h->waterplane_area(s);
  r.z_buoyancy = h->buoyancy_centre(s) - s;
  r.stiffness = h->heave_stiffness(r.rho, r.g, s);
  r.period_dry = h->natural_period(r.rho, r.g, r.mass, 0.0, r.spool_tension);
  if (!c.hydro.bem_file.empty()) {
    r.bem_file = c.hydro.bem_file;
    const HeaveDatabase db =
        read_bem_file(c.hydro.bem_file, static_cast<std::size_t>(c.hydro.bem_body))
            .rescaled(r.rho, r.g);
    r.bem_body = db.body;
    r.added_mass_inf = db.added_mass_inf;
    r.period_bem = h->natural_period(r.rho, r.g, r.mass, db.added_mass_inf, r.spool_tension);
    try {
      check_bem_body(c, db);
    } catch (const ConfigError& e) {
      r.bem_check = e.what();
    }
  }
  return r;
}

nlohmann::json hull_report_json(const HullReport& r) {
  auto draft = [](const HullDraft& d) {
    return nlohmann::json{{"draft_m", d.draft},
                          {"water_level_body_m", d.water_level},
                          {"z_equilibrium_m", d.z_equilibrium},
                          {"origin", d.origin}};
  };
  nlohmann::json j{{"shape", r.shape},
                   {"rho", r.rho},
                   {"g", r.g},
                   {"mass_kg", r.mass},
                   {"spool_tension_N", r.spool_tension},
                   {"keel_m", r.keel},
                   {"top_m", r.top},
                   {"max_radius_m", r.max_radius},
                   {"total_volume_m3", r.total_volume},
                   {"equilibrium", draft(r.equilibrium)},
                   {"at", draft(r.at)},
                   {"volume_m3", r.volume},
                   {"waterplane_m2", r.waterplane},
                   {"z_buoyancy_m", r.z_buoyancy},
                   {"C33_N_per_m", r.stiffness},
                   {"natural_period_dry_s", r.period_dry}};
  if (!r.bem_file.empty()) {
    j["bem"] = {{"file", r.bem_file},
                {"body", r.bem_body},
                {"added_mass_inf_kg", r.added_mass_inf},
                {"natural_period_s", r.period_bem},
                {"body_check",
                 r.bem_check.empty() ? nlohmann::json("passed") : nlohmann::json(r.bem_check)}};
  }
  return j;
}

std::string hull_report_text(const HullReport& r) {
  std::string s = fmt::format("wavebuoy hull: buoy.shape = \"{}\"\n", r.shape);
  s += fmt::format(
      "  body: keel {:.6g} m, top {:.6g} m (body coordinates), largest radius {:.6g} "
      "m, volume {:.6g} m^3\n",
      r.keel, r.top, r.max_radius, r.total_volume);
  s += fmt::format("  mass {:.6g} kg, T0 {:.6g} N, rho {:g} kg/m^3, g {:g} m/s^2\n", r.mass,
                   r.spool_tension, r.rho, r.g);
  s += fmt::format("  equilibrium: draft {:.6g} m, reference point at z = {:.6g} m ({})\n",
                   r.equilibrium.draft, r.equilibrium.z_equilibrium, r.equilibrium.origin);
  s += fmt::format("  at draft {:.6g} m ({}):\n", r.at.draft, r.at.origin);
  s += fmt::format("    displaced volume {:.6g} m^3 (rho V = {:.6g} kg)\n", r.volume,
                   r.rho * r.volume);
  s += fmt::format("    waterplane {:.6g} m^2, C33 = rho g A_wp = {:.6g} N/m\n", r.waterplane,
                   r.stiffness);
  s += fmt::format("    centre of buoyancy {:.6g} m below the still water\n", -r.z_buoyancy);
  s += fmt::format("  natural period (heave, at the equilibrium): dry {:.6g} s", r.period_dry);
  if (!r.bem_file.empty())
    s += fmt::format(", with A_inf = {:.6g} kg of {} (body {}) {:.6g} s\n  BEM body check: {}",
                     r.added_mass_inf, r.bem_file, r.bem_body, r.period_bem,
                     r.bem_check.empty() ? std::string("passed") : r.bem_check);
  s += "\n";
  return s;
}

mesh::PanelMesh hull_mesh(const Config& c, const HullReport& r, std::size_t panels) {
  const std::shared_ptr<const hull::Hull> h = buoy_hull(c);
  return mesh::revolve(mesh::wetted_meridian(*h, r.at.water_level, panels), panels);
}

}  // namespace wavebuoy

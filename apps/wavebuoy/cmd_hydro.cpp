// `wavebuoy hydro FILE|hulme`: a heave BEM database (docs/model.md §14) and its radiation fit:
// what was read, the fit's order table and modes; optionally JSON, CSV and a plot.
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <string>

#include "cli_common.hpp"
#include "commands.hpp"
#include "plot.hpp"
#include "wavebuoy/bem/database.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/io.hpp"

namespace wavebuoy::cli {

namespace {

struct HydroOptions {
  std::string source;
  std::size_t body = 0;  // hydro.bem_body: 0 = not given
  double radius = 0.5;
  std::optional<double> density, gravity;
  std::size_t max_order = RadiationFitOptions{}.max_order;
  double max_kernel_error = RadiationFitOptions{}.max_kernel_error;
  double min_r2 = RadiationFitOptions{}.min_r2;
  std::string json, plot, csv;
};

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nullptr;
}

std::string text_summary(const HeaveDatabase& db, const RadiationFit& fit,
                         const RadiationFitOptions& fo) {
  std::string s;
  s += fmt::format("wavebuoy hydro: {} ({})\n", db.source, db.format);
  if (!db.producer.empty())
    s += fmt::format(
        "  written by {}; excitation convention '{}' (held as WAMIT's e^{{+i omega t}})\n",
        db.producer, db.convention);
  s += fmt::format("  body {} of {}{}\n", db.body, db.bodies,
                   db.body_name.empty() ? std::string() : " ('" + db.body_name + "')");
  s += fmt::format("  rho {:g} kg/m^3, g {:g} m/s^2, depth {}\n", db.rho, db.g,
                   db.depth > 0.0 ? fmt::format("{:g} m", db.depth) : std::string("infinite"));
  s += fmt::format("  omega {:.6g} ... {:.6g} rad/s, {} frequencies\n", db.omega.front(),
                   db.omega.back(), db.omega.size());
  s += fmt::format("  A_inf {:.6g} kg ({})\n", db.added_mass_inf,
                   db.added_mass_inf_computed ? "computed from A(omega) and K(t), as BEMIO"
                   : db.format == "hulme"     ? "the high-frequency limit 0.5 rho (2/3) pi R^3"
                                              : "from the file");
  s += fmt::format("  K(t) {} samples, 0 ... {:.6g} s, dt {:.6g} s ({}), K(0) {:.6g} N/m\n",
                   db.irf_t.size(), db.irf_t.back(), db.irf_t[1] - db.irf_t[0],
                   db.irf_computed ? "computed from B" : "from the file", db.irf_k[0]);
  s += fmt::format("  C33 {}, volume {}\n",
                   std::isfinite(db.stiffness) ? fmt::format("{:.6g} N/m", db.stiffness)
                                               : std::string("not in the file (the hull's rho g "
                                                             "A_wp is used)"),
                   std::isfinite(db.volume) ? fmt::format("{:.6g} m^3", db.volume)
                                            : std::string("not in the file"));
  std::string h;
  for (double v : db.headings)
    h += fmt::format("{}{:g}", h.empty() ? "" : ", ", v * 180.0 / std::numbers::pi);
  s += fmt::format("  headings {} deg\n", h.empty() ? std::string("none") : h);
  s += fmt::format("  excitation: total {}, Froude-Krylov {}, scattering {}\n",
                   db.excitation.empty() ? "no" : "yes", db.froude_krylov.empty() ? "no" : "yes",
                   db.diffraction.empty() ? "no" : "yes");
  if (!db.note.empty()) s += fmt::format("  note: {}\n", db.note);
  for (const std::string& w : db.warnings) s += fmt::format("  warning: {}\n", w);
  s += fmt::format("\n  radiation fit: {}\n", fit.method);
  s += fmt::format("  criteria: max|K_fit - K| / max|K| <= {:g} and R^2 >= {:g}\n",
                   fo.max_kernel_error, fo.min_r2);
  s += "  order        R^2   max|dK|/max|K|\n";
  for (const RadiationFitCandidate& c : fit.candidates)
    s += fmt::format(
        "  {:5}  {:9.6f}   {:14.3e}{}\n", c.order, c.r2, c.max_kernel_relative,
        c.order == fit.order ? (fit.met ? "  <- chosen" : "  <- best (criteria not met)") : "");
  s += fmt::format(
      "  chosen order {}{}: R^2 {:.6f}, max|dK|/max|K| {:.3e}; max|B_fit - B|/max B {:.3e}, "
      "max|A_fit - A|/A_inf {:.3e}; min B_fit / max B {:.3e}\n",
      fit.order, fit.met ? "" : " (CRITERIA NOT MET)", fit.r2, fit.max_kernel_relative,
      fit.damping_error, fit.added_mass_error, fit.min_damping_relative);
  s += "  modes:      sigma [1/s]    omega [rad/s]       c1              c2\n";
  for (const RadiationMode& m : fit.model.modes)
    s +=
        fmt::format("         {:14.6e} {:14.6e} {:15.6e} {:15.6e}\n", m.sigma, m.omega, m.c1, m.c2);
  return s;
}

nlohmann::json json_summary(const HeaveDatabase& db, const RadiationFit& fit,
                            const RadiationFitOptions& fo) {
  nlohmann::json j;
  j["source"] = db.source;
  j["format"] = db.format;
  j["producer"] = db.producer;
  j["convention"] = db.convention;
  j["body"] = db.body;
  j["bodies"] = db.bodies;
  j["body_name"] = db.body_name;
  j["rho"] = db.rho;
  j["g"] = db.g;
  j["depth_m"] = db.depth > 0.0 ? nlohmann::json(db.depth) : nlohmann::json("infinite");
  j["omega"] = db.omega;
  j["added_mass"] = db.added_mass;
  j["damping"] = db.damping;
  j["added_mass_inf"] = db.added_mass_inf;
  j["added_mass_inf_computed"] = db.added_mass_inf_computed;
  j["irf_t"] = db.irf_t;
  j["irf_k"] = db.irf_k;
  j["irf_computed"] = db.irf_computed;
  j["stiffness"] = finite_or_null(db.stiffness);
  j["volume"] = finite_or_null(db.volume);
  j["headings_rad"] = db.headings;
  j["excitation"] = {{"total", !db.excitation.empty()},
                     {"froude_krylov", !db.froude_krylov.empty()},
                     {"scattering", !db.diffraction.empty()}};
  j["note"] = db.note;
  j["warnings"] = db.warnings;
  nlohmann::json f;
  f["method"] = fit.method;
  f["criteria"] = {{"max_kernel_error", fo.max_kernel_error},
                   {"min_r2", fo.min_r2},
                   {"max_order", fo.max_order}};
  f["order"] = fit.order;
  f["met"] = fit.met;
  f["r2"] = fit.r2;
  f["max_kernel_error"] = fit.max_kernel_error;
  f["max_kernel_relative"] = fit.max_kernel_relative;
  f["damping_error"] = fit.damping_error;
  f["added_mass_error"] = fit.added_mass_error;
  f["min_damping_relative"] = fit.min_damping_relative;
  f["added_mass_inf"] = fit.model.added_mass_inf;
  nlohmann::json cands = nlohmann::json::array();
  for (const RadiationFitCandidate& c : fit.candidates)
    cands.push_back({{"order", c.order},
                     {"r2", c.r2},
                     {"max_kernel_relative", c.max_kernel_relative},
                     {"met", c.met}});
  f["candidates"] = cands;
  nlohmann::json modes = nlohmann::json::array();
  for (const RadiationMode& m : fit.model.modes)
    modes.push_back({{"sigma", m.sigma}, {"omega", m.omega}, {"c1", m.c1}, {"c2", m.c2}});
  f["modes"] = modes;
  j["fit"] = f;
  return j;
}

void run_hydro(const HydroOptions& o) {
  if (o.json != "-") check_output("--json", o.json);
  check_output("--csv", o.csv);
  check_output("--plot", o.plot, OutputKind::plot);
  if (o.density && !(*o.density > 0.0))
    throw ConfigError({"--density", 0, 0}, "", "--density must be positive");
  if (o.gravity && !(*o.gravity > 0.0))
    throw ConfigError({"--gravity", 0, 0}, "", "--gravity must be positive");
  if (!(o.radius > 0.0)) throw ConfigError({"--radius", 0, 0}, "", "--radius must be positive");
  // The hemisphere's mass and stiffness are checked by hulme_hemisphere (a tiny or huge radius).
  HeaveDatabase db;
  if (o.source == "hulme") {
    db = hulme_hemisphere(o.radius, o.density.value_or(1000.0), o.gravity.value_or(9.81));
  } else {
    db = read_bem_file(o.source, o.body);
    if (o.density || o.gravity)
      db = db.rescaled(o.density.value_or(db.rho), o.gravity.value_or(db.g));
  }
  RadiationFitOptions fo;
  fo.max_order = o.max_order;
  fo.max_kernel_error = o.max_kernel_error;
  fo.min_r2 = o.min_r2;
  const RadiationFit fit = fit_radiation(db, fo);
  if (!o.csv.empty()) {
    std::string csv = "omega,A,B,A_fit,B_fit\n";
    for (std::size_t i = 0; i < db.omega.size(); ++i)
      csv += fmt::format("{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", db.omega[i], db.added_mass[i],
                         db.damping[i], fit.model.added_mass(db.omega[i]),
                         fit.model.damping(db.omega[i]));
    write_file_atomic(o.csv, csv);
  }
  if (!o.plot.empty()) {
    std::string data;
    for (std::size_t i = 0; i < db.omega.size(); ++i)
      data += fmt::format("{:.10g} {:.10g} {:.10g} {:.10g} {:.10g}\n", db.omega[i],
                          db.added_mass[i], db.damping[i], fit.model.added_mass(db.omega[i]),
                          fit.model.damping(db.omega[i]));
    data += "\n\n";
    for (std::size_t i = 0; i < db.irf_t.size(); ++i)
      data += fmt::format("{:.10g} {:.10g} {:.10g}\n", db.irf_t[i], db.irf_k[i],
                          fit.model.kernel(db.irf_t[i]));
    const std::string title =
        fmt::format("wavebuoy hydro: {} ({}), fit order {}{}", db.source, db.format, fit.order,
                    fit.met ? "" : " (criteria not met)");
    const std::string body = fmt::format(
        "set multiplot layout 3,1 title {} noenhanced\nset grid\nset xlabel 'omega [rad/s]'\n"
        "set ylabel 'A33 [kg]'\nplot DATA index 0 using 1:2 with points pt 7 ps 0.5 title "
        "'database', DATA index 0 using 1:4 with lines lw 2 title 'fit'\n"
        "set ylabel 'B33 [kg/s]'\nplot DATA index 0 using 1:3 with points pt 7 ps 0.5 title "
        "'database', DATA index 0 using 1:5 with lines lw 2 title 'fit'\n"
        "set xlabel 't [s]'\nset ylabel 'K33 [N/m]'\nplot DATA index 1 using 1:2 with "
        "points pt 7 ps 0.3 title 'database', DATA index 1 using 1:3 with lines lw 2 title 'fit'\n"
        "unset multiplot\n",
        gnuplot_text(title));
    run_gnuplot(data, body, o.plot);
  }
  if (o.json == "-") {
    std::cout << json_summary(db, fit, fo).dump(2) << '\n';
    return;
  }
  if (!o.json.empty()) write_file_atomic(o.json, json_summary(db, fit, fo).dump(2) + "\n");
  std::cout << text_summary(db, fit, fo);
}

}  // namespace

void add_hydro_command(CLI::App& app) {
  auto o = std::make_shared<HydroOptions>();
  auto* sub = app.add_subcommand(
      "hydro",
      "Heave BEM database (docs/model.md §14): read a WEC-Sim BEMIO .h5, Capytaine .nc or WAMIT "
      ".out file (or Hulme's hemisphere: 'hulme'), fit the radiation kernel K(t) by a modal state "
      "space and print both");
  sub->add_option("source", o->source, "FILE.h5 | FILE.nc | FILE.out | hulme")->required();
  sub->add_option("--body", o->body,
                  "Which body of a multi-body file (1-based, as hydro.bem_body; default: body 1, "
                  "with a note)")
      ->check(CLI::Range(1, 1000000));
  sub->add_option("--radius", o->radius, "Hemisphere radius R [m] for 'hulme'")
      ->capture_default_str();
  sub->add_option("--density", o->density,
                  "Water density [kg/m^3]: rescales the database (default: the file's; 1000 for "
                  "hulme)");
  sub->add_option("--gravity", o->gravity,
                  "Gravity [m/s^2]: rescales C33 and X (default: the file's; 9.81 for hulme)");
  sub->add_option("--max-order", o->max_order, "Largest state order tried by the fit")
      ->check(CLI::Range(1, 60))
      ->capture_default_str();
  sub->add_option("--max-kernel-error", o->max_kernel_error,
                  "Largest max|K_fit - K| / max|K| accepted")
      ->capture_default_str();
  sub->add_option("--min-r2", o->min_r2, "Smallest R^2 of K_fit accepted")->capture_default_str();
  sub->add_option("--json", o->json, "Write the database and the fit as JSON to FILE (- : stdout)");
  sub->add_option("--csv", o->csv, "Write omega, A, B, A_fit, B_fit to this CSV file");
  sub->add_option("--plot", o->plot,
                  "Draw A(omega), B(omega) and K(t), database against fit, to FILE.png or .svg "
                  "(gnuplot)");
  sub->callback([o] { run_hydro(*o); });
}

}  // namespace wavebuoy::cli

// `wavebuoy hull [CONFIG] [--draft D] [--panels N] [--stl FILE] [--gdf FILE] [--nemoh FILE]
// [--json FILE|-]`: the configuration's hull at its draft and its wetted surface as a mesh
// (docs/model.md §18.6, docs/guide/hull-command.md).
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "cli_common.hpp"
#include "commands.hpp"
#include "wavebuoy/io/files.hpp"
#include "wavebuoy/io/mesh.hpp"
#include "wavebuoy/run/hull_report.hpp"

namespace wavebuoy::cli {

namespace {

struct HullOptions {
  ConfigOptions config;
  std::string positional_config;
  std::optional<double> draft;
  std::size_t panels = 2000;
  std::string stl, gdf, nemoh, json;
  bool stl_ascii = false;
};

void run_hull(HullOptions o) {
  if (!o.positional_config.empty()) {
    if (!o.config.config_file.empty())
      throw ConfigError({"--config", 0, 0}, "",
                        "give the configuration once: as the argument or with --config");
    o.config.config_file = o.positional_config;
  }
  for (const auto& [flag, path] :
       {std::pair{"--stl", &o.stl}, std::pair{"--gdf", &o.gdf}, std::pair{"--nemoh", &o.nemoh}})
    check_output(flag, *path);
  if (o.json != "-") check_output("--json", o.json);
  const Config c = o.config.build();
  const HullReport r = hull_report(c, o.draft);
  // Every mesh is made before any file is written: a bad hull or panel count writes nothing.
  const bool any_mesh = !o.stl.empty() || !o.gdf.empty() || !o.nemoh.empty();
  std::string stl, gdf, nemoh, mesh_line;
  if (any_mesh) {
    const mesh::PanelMesh m = hull_mesh(c, r, o.panels);
    const mesh::MeshCheck k = mesh::check_mesh(m);
    const std::string title =
        fmt::format("wavebuoy hull: buoy.shape = {}, draft {:.6g} m ({}), {} panels", r.shape,
                    r.at.draft, r.at.origin, k.panels);
    if (!o.stl.empty())
      stl = o.stl_ascii ? mesh::to_stl_ascii(m, title) : mesh::to_stl_binary(m, title);
    if (!o.gdf.empty()) gdf = mesh::to_gdf(m, title, r.g);
    if (!o.nemoh.empty()) nemoh = mesh::to_nemoh(m);
    mesh_line = fmt::format(
        "  mesh: {} panels ({} triangles), {} around the axis; volume {:.6g} m^3 ({:+.3f} %), "
        "waterplane {:.6g} m^2 ({:+.3f} %); open only at the waterline: {}\n",
        k.panels, k.triangles, m.circumferential, k.volume, 100.0 * (k.volume / r.volume - 1.0),
        k.waterplane, 100.0 * (k.waterplane / r.waterplane - 1.0),
        k.boundary_edges_off_waterline == 0 && k.nonmanifold_edges == 0 && k.misoriented_edges == 0
            ? "yes"
            : "NO");
  }
  if (!stl.empty()) write_file_atomic(o.stl, stl);
  if (!gdf.empty()) write_file_atomic(o.gdf, gdf);
  if (!nemoh.empty()) write_file_atomic(o.nemoh, nemoh);
  if (o.json == "-") {
    std::cout << hull_report_json(r).dump(2) << '\n';
    return;
  }
  if (!o.json.empty()) write_file_atomic(o.json, hull_report_json(r).dump(2) + "\n");
  std::cout << hull_report_text(r) << mesh_line;
}

}  // namespace

void add_hull_command(CLI::App& app) {
  auto o = std::make_shared<HullOptions>();
  auto* sub = app.add_subcommand(
      "hull",
      "The buoy's hull (docs/model.md §18): volume, waterplane, centre of buoyancy, equilibrium "
      "draft, C33 and natural period; writes its wetted surface as a panel mesh (STL, WAMIT GDF, "
      "Nemoh) for a BEM run (Capytaine, NEMOH, WAMIT) to pass back with hydro.bem_file");
  sub->add_option("config", o->positional_config, "TOML configuration file (or --config)");
  o->config.add_to(*sub, false);
  sub->add_option("--draft", o->draft,
                  "Keel depth [m] to take the hull at (default: the equilibrium of buoy.mass with "
                  "T0, or buoy.draft)");
  sub->add_option("--panels", o->panels, "About how many panels the mesh has")
      ->capture_default_str();
  sub->add_option("--stl", o->stl, "Write the wetted surface as STL (binary; --stl-ascii: text)");
  sub->add_flag("--stl-ascii", o->stl_ascii, "Write the STL as text");
  sub->add_option("--gdf", o->gdf, "Write the wetted surface as a WAMIT low-order GDF");
  sub->add_option("--nemoh", o->nemoh, "Write the wetted surface as a Nemoh mesh (.dat)");
  sub->add_option("--json", o->json, "Write the report as JSON to FILE (- : stdout)");
  sub->callback([o] { run_hull(*o); });
}

}  // namespace wavebuoy::cli

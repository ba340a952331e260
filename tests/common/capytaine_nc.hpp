// A small Capytaine-style NetCDF-3 database written by a test (docs/model.md §14.8): one body,
// heave only, the layout Capytaine 2.x writes (char labels, a leading `complex` dimension). Its
// contents are the caller's: the tests say what each file proves.
#pragma once

#include <netcdf.h>

#include <complex>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace wavebuoy::testing {

struct CapytaineNc {
  double rho = 1000.0, g = 9.81;
  std::vector<double> omega, added_mass, damping;
  std::vector<std::complex<double>> excitation;  // in the file's convention; empty: none
  double stiffness = 0.0;                        // <= 0: none
  double volume = 0.0;                           // disp_vol; <= 0: none
  std::string convention;                        // incoming_waves_convention; empty: none
  std::string version = "2.3.1";
};

inline void write_capytaine_nc(const std::string& path, const CapytaineNc& d) {
  auto ok = [&](int rc) {
    if (rc != NC_NOERR) throw std::runtime_error(path + ": " + nc_strerror(rc));
  };
  int id = 0;
  ok(nc_create(path.c_str(), NC_CLOBBER | NC_64BIT_OFFSET, &id));
  int dw = 0, dr = 0, di = 0, ds = 0, dc = 0, dd = 0;
  const std::size_t n = d.omega.size();
  ok(nc_def_dim(id, "omega", n, &dw));
  ok(nc_def_dim(id, "radiating_dof", 1, &dr));
  ok(nc_def_dim(id, "influenced_dof", 1, &di));
  ok(nc_def_dim(id, "string5", 5, &ds));
  ok(nc_def_dim(id, "complex", 2, &dc));
  ok(nc_def_dim(id, "wave_direction", 1, &dd));
  int v_w = 0, v_r = 0, v_i = 0, v_a = 0, v_b = 0, v_c = 0, v_v = 0, v_x = 0, v_rho = 0, v_g = 0,
      v_dir = 0, v_depth = 0;
  ok(nc_def_var(id, "omega", NC_DOUBLE, 1, &dw, &v_w));
  const int rdims[2] = {dr, ds}, idims[2] = {di, ds};
  ok(nc_def_var(id, "radiating_dof", NC_CHAR, 2, rdims, &v_r));
  ok(nc_def_var(id, "influenced_dof", NC_CHAR, 2, idims, &v_i));
  const int adims[3] = {dw, dr, di};
  ok(nc_def_var(id, "added_mass", NC_DOUBLE, 3, adims, &v_a));
  ok(nc_def_var(id, "radiation_damping", NC_DOUBLE, 3, adims, &v_b));
  const int cdims[2] = {di, dr};
  if (d.stiffness > 0.0) ok(nc_def_var(id, "hydrostatic_stiffness", NC_DOUBLE, 2, cdims, &v_c));
  if (d.volume > 0.0) ok(nc_def_var(id, "disp_vol", NC_DOUBLE, 0, nullptr, &v_v));
  const int xdims[4] = {dc, dw, dd, di};
  if (!d.excitation.empty()) ok(nc_def_var(id, "excitation_force", NC_DOUBLE, 4, xdims, &v_x));
  ok(nc_def_var(id, "wave_direction", NC_DOUBLE, 1, &dd, &v_dir));
  ok(nc_def_var(id, "rho", NC_DOUBLE, 0, nullptr, &v_rho));
  ok(nc_def_var(id, "g", NC_DOUBLE, 0, nullptr, &v_g));
  ok(nc_def_var(id, "water_depth", NC_DOUBLE, 0, nullptr, &v_depth));
  ok(nc_put_att_text(id, NC_GLOBAL, "capytaine_version", d.version.size(), d.version.c_str()));
  if (!d.convention.empty())
    ok(nc_put_att_text(id, NC_GLOBAL, "incoming_waves_convention", d.convention.size(),
                       d.convention.c_str()));
  ok(nc_enddef(id));
  ok(nc_put_var_double(id, v_w, d.omega.data()));
  ok(nc_put_var_text(id, v_r, "Heave"));
  ok(nc_put_var_text(id, v_i, "Heave"));
  ok(nc_put_var_double(id, v_a, d.added_mass.data()));
  ok(nc_put_var_double(id, v_b, d.damping.data()));
  if (d.stiffness > 0.0) ok(nc_put_var_double(id, v_c, &d.stiffness));
  if (d.volume > 0.0) ok(nc_put_var_double(id, v_v, &d.volume));
  if (!d.excitation.empty()) {
    std::vector<double> x(2 * n);
    for (std::size_t k = 0; k < n; ++k) {
      x[k] = d.excitation[k].real();
      x[n + k] = d.excitation[k].imag();
    }
    ok(nc_put_var_double(id, v_x, x.data()));
  }
  const double zero = 0.0, inf = std::numeric_limits<double>::infinity();
  ok(nc_put_var_double(id, v_dir, &zero));
  ok(nc_put_var_double(id, v_rho, &d.rho));
  ok(nc_put_var_double(id, v_g, &d.g));
  ok(nc_put_var_double(id, v_depth, &inf));
  ok(nc_close(id));
}

}  // namespace wavebuoy::testing

// docs/model.md §14.2: the WEC-Sim BEMIO .h5 database (HDF5 C API). BEMIO stores coefficients
// normalised by rho (A, A_inf, K), rho omega (B) and rho g (C, X); arrays in C order as
// [row dof][column dof][omega] and excitation as [dof][heading][omega].
#include <hdf5.h>

#include <cmath>
#include <cstdint>
#include <numbers>

#include "bem_detail.hpp"

namespace wavebuoy::bem_detail {
namespace {

struct Handle {
  hid_t id = -1;
  herr_t (*close)(hid_t) = nullptr;
  Handle(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id >= 0 && close) close(id);
  }
};

struct Array {
  std::vector<hsize_t> dims;
  std::vector<double> data;
};

class H5File {
 public:
  explicit H5File(const std::string& path) : path_(path) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported here, not on stderr
    if (H5Fis_hdf5(path.c_str()) <= 0) fail(path, "not an HDF5 file (truncated or another format)");
    id_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (id_ < 0) fail(path, "cannot open as HDF5");
  }
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;
  ~H5File() {
    if (id_ >= 0) H5Fclose(id_);
  }

  [[nodiscard]] bool has(const std::string& name) const {
    // Walk the path: H5Lexists needs every parent to exist.
    std::size_t pos = 0;
    while (true) {
      pos = name.find('/', pos + 1);
      const std::string part = name.substr(0, pos);
      if (H5Lexists(id_, part.c_str(), H5P_DEFAULT) <= 0) return false;
      if (pos == std::string::npos) return true;
    }
  }

  [[nodiscard]] Array read(const std::string& name) const {
    if (!has(name)) fail(path_, "dataset " + name + ": missing");
    Handle d(H5Dopen2(id_, name.c_str(), H5P_DEFAULT), H5Dclose);
    if (d.id < 0) fail(path_, "dataset " + name + ": cannot open");
    Handle t(H5Dget_type(d.id), H5Tclose);
    if (H5Tget_class(t.id) != H5T_FLOAT && H5Tget_class(t.id) != H5T_INTEGER)
      fail(path_, "dataset " + name + ": not numeric");
    Handle s(H5Dget_space(d.id), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(s.id);
    if (rank < 0) fail(path_, "dataset " + name + ": unreadable dataspace");
    Array a;
    a.dims.resize(static_cast<std::size_t>(rank));
    if (rank > 0) H5Sget_simple_extent_dims(s.id, a.dims.data(), nullptr);
    const hssize_t n = H5Sget_simple_extent_npoints(s.id);
    if (n < 0) fail(path_, "dataset " + name + ": unreadable dataspace");
    // Checked before the allocation: a damaged header cannot ask for more than the budget.
    if (static_cast<std::uint64_t>(n) > BemLimits::max_values)
      fail(path_, "dataset " + name + ": " + std::to_string(n) + " values, more than the " +
                      std::to_string(BemLimits::max_values) + " accepted (a damaged header?)");
    a.data.resize(static_cast<std::size_t>(n));
    if (n > 0 && H5Dread(d.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, a.data.data()) < 0)
      fail(path_, "dataset " + name + ": read error (truncated file?)");
    return a;
  }

  [[nodiscard]] double scalar(const std::string& name) const {
    const Array a = read(name);
    if (a.data.size() != 1)
      fail(path_,
           "dataset " + name + ": expected one value, found " + std::to_string(a.data.size()));
    return a.data[0];
  }

  // A [rows][cols][n] array with rows, cols >= 3: its heave entries, (2, 2) of a single body;
  // of body k of a multi-body file (BEMIO: body k's 6 rows against every body's 6 columns),
  // (2, 6 (k - 1) + 2), or its transpose.
  [[nodiscard]] std::vector<double> heave3(const std::string& name, std::size_t n,
                                           std::size_t body = 1) const {
    const Array a = read(name);
    if (a.dims.size() != 3)
      fail(path_,
           "dataset " + name + ": expected 3 dimensions, found " + std::to_string(a.dims.size()));
    if (a.dims[0] < 3 || a.dims[1] < 3 || (n != 0 && a.dims[2] != n))
      fail(path_, "dataset " + name + ": expected (>=3, >=3, " + std::to_string(n) + "), found (" +
                      std::to_string(a.dims[0]) + ", " + std::to_string(a.dims[1]) + ", " +
                      std::to_string(a.dims[2]) + ")");
    const std::size_t c = a.dims[1], m = a.dims[2], off = 6 * (body - 1);
    std::size_t row = 2, col = 2;
    if (body > 1) {
      if (c >= off + 3) {
        col = off + 2;
      } else if (a.dims[0] >= off + 3) {
        row = off + 2;
      } else {
        fail(path_, "dataset " + name + ": (" + std::to_string(a.dims[0]) + ", " +
                        std::to_string(c) + ", " + std::to_string(m) +
                        ") holds no column of body " + std::to_string(body));
      }
    }
    return {a.data.begin() + static_cast<std::ptrdiff_t>((row * c + col) * m),
            a.data.begin() + static_cast<std::ptrdiff_t>((row * c + col + 1) * m)};
  }

  // Excitation [dof][heading][omega] -> [heading][omega] of dof 3, times `scale`.
  [[nodiscard]] std::vector<std::vector<std::complex<double>>> excitation(const std::string& group,
                                                                          std::size_t nh,
                                                                          std::size_t nw,
                                                                          double scale) const {
    const Array re = read(group + "/re"), im = read(group + "/im");
    for (const auto* a : {&re, &im}) {
      const std::string name = group + (a == &re ? "/re" : "/im");
      if (a->dims.size() != 3)
        fail(path_, "dataset " + name + ": expected 3 dimensions, found " +
                        std::to_string(a->dims.size()));
      if (a->dims[0] < 3 || a->dims[1] != nh || a->dims[2] != nw)
        fail(path_, "dataset " + name + ": expected (>=3, " + std::to_string(nh) + ", " +
                        std::to_string(nw) + ") [dof][heading][omega]");
    }
    std::vector<std::vector<std::complex<double>>> x(nh, std::vector<std::complex<double>>(nw));
    for (std::size_t h = 0; h < nh; ++h)
      for (std::size_t k = 0; k < nw; ++k) {
        const std::size_t i = (2 * nh + h) * nw + k;
        x[h][k] = scale * std::complex<double>(re.data[i], im.data[i]);
      }
    return x;
  }

 private:
  std::string path_;
  hid_t id_ = -1;
};

}  // namespace

HeaveDatabase read_h5(const std::string& path, std::size_t body) {
  const H5File f(path);
  HeaveDatabase db;
  db.source = path;
  db.format = "bemio-h5";
  db.rho = f.scalar("simulation_parameters/rho");
  db.g = f.scalar("simulation_parameters/g");
  if (!(db.rho > 0.0) || !(db.g > 0.0))
    fail(path, "simulation_parameters/rho, g: must be positive");
  // BEMIO writes the depth as a number, or 'infinite' (a string) for deep water.
  if (f.has("simulation_parameters/water_depth")) {
    try {
      db.depth = f.scalar("simulation_parameters/water_depth");
    } catch (const ConfigError&) {
      db.depth = 0.0;
    }
    if (!std::isfinite(db.depth)) db.depth = 0.0;
  }
  db.omega = f.read("simulation_parameters/w").data;
  const std::size_t nw = db.omega.size();
  if (nw == 0) fail(path, "dataset simulation_parameters/w: empty");
  // docs/model.md §14.8: groups body1, body2, ...; one is read.
  std::size_t count = 0;
  while (f.has("body" + std::to_string(count + 1))) ++count;
  db.producer = "bemio";
  db.convention = "wamit";
  const std::size_t b = choose_body(db, body, count, {});
  const std::string bg = "body" + std::to_string(b) + "/";
  const std::string hc = bg + "hydro_coeffs/";
  db.added_mass = f.heave3(hc + "added_mass/all", nw, b);
  db.damping = f.heave3(hc + "radiation_damping/all", nw, b);
  for (std::size_t i = 0; i < nw; ++i) {
    db.added_mass[i] *= db.rho;
    db.damping[i] *= db.rho * db.omega[i];
  }
  if (f.has(hc + "added_mass/inf_freq")) {
    const Array a = f.read(hc + "added_mass/inf_freq");
    if (a.dims.size() != 2 || a.dims[0] < 3 || a.dims[1] < 3)
      fail(path, "dataset " + hc + "added_mass/inf_freq: expected a (6, 6) matrix");
    // Body b's rows against every body's columns (or the transpose).
    const std::size_t off = 6 * (b - 1);
    const std::size_t at = b == 1                 ? 2 * a.dims[1] + 2
                           : a.dims[1] >= off + 3 ? 2 * a.dims[1] + off + 2
                           : a.dims[0] >= off + 3 ? (off + 2) * a.dims[1] + 2
                                                  : a.data.size();
    if (at >= a.data.size())
      fail(path, "dataset " + hc + "added_mass/inf_freq: no entry of body " + std::to_string(b));
    db.added_mass_inf = a.data[at] * db.rho;
    if (!std::isfinite(db.added_mass_inf))
      fail(path, "dataset " + hc + "added_mass/inf_freq: the heave entry is not finite");
  }
  if (f.has(hc + "radiation_damping/impulse_response_fun/K")) {
    db.irf_t = f.read(hc + "radiation_damping/impulse_response_fun/t").data;
    db.irf_k = f.heave3(hc + "radiation_damping/impulse_response_fun/K", db.irf_t.size(), b);
    for (double& k : db.irf_k) k *= db.rho;
    // Older BEMIO versions store K on -t_end ... t_end: the causal half t >= 0 is kept.
    std::size_t first = 0;
    while (first < db.irf_t.size() && db.irf_t[first] < 0.0) ++first;
    db.irf_t.erase(db.irf_t.begin(), db.irf_t.begin() + static_cast<std::ptrdiff_t>(first));
    db.irf_k.erase(db.irf_k.begin(), db.irf_k.begin() + static_cast<std::ptrdiff_t>(first));
    if (db.irf_t.size() < 8) {
      db.irf_t.clear();  // too short to use: computed from B instead
      db.irf_k.clear();
    }
  }
  if (f.has(hc + "linear_restoring_stiffness")) {
    const Array c = f.read(hc + "linear_restoring_stiffness");
    if (c.dims.size() != 2 || c.dims[0] < 3 || c.dims[1] < 3)
      fail(path, "dataset " + hc + "linear_restoring_stiffness: expected a (6, 6) matrix");
    db.stiffness = c.data[2 * c.dims[1] + 2] * db.rho * db.g;
    if (!std::isfinite(db.stiffness))
      fail(path, "dataset " + hc + "linear_restoring_stiffness: the heave entry is not finite");
  }
  if (f.has(bg + "properties/disp_vol")) {
    db.volume = f.scalar(bg + "properties/disp_vol");
    if (!std::isfinite(db.volume)) fail(path, "dataset " + bg + "properties/disp_vol: not finite");
  }
  if (f.has("simulation_parameters/wave_dir")) {
    db.headings = f.read("simulation_parameters/wave_dir").data;
    for (double& h : db.headings) h *= std::numbers::pi / 180.0;
  }
  if (f.has(hc + "excitation/re")) {
    const std::size_t nh = db.headings.empty() ? 1 : db.headings.size();
    if (db.headings.empty()) db.headings.assign(1, 0.0);
    const double s = db.rho * db.g;
    db.excitation = f.excitation(hc + "excitation", nh, nw, s);
    // BEMIO writes these groups filled with NaN when the BEM output had no Froude-Krylov force
    // (readWAMIT on a report without it): then they are not kept.
    auto finite = [](const std::vector<std::vector<std::complex<double>>>& x) {
      for (const auto& row : x)
        for (const auto& v : row)
          if (!std::isfinite(v.real()) || !std::isfinite(v.imag())) return false;
      return true;
    };
    for (const auto& [group, out] : {std::pair{"froude-krylov", &db.froude_krylov},
                                     std::pair{"scattering", &db.diffraction}}) {
      const std::string g = hc + "excitation/" + group;
      if (!f.has(g + "/re")) continue;
      *out = f.excitation(g, nh, nw, s);
      if (!finite(*out)) {
        out->clear();
        db.note += (db.note.empty() ? "" : "; ") + std::string("excitation/") + group +
                   ": NaN in the file, not kept";
      }
    }
  }
  finish(db);
  return db;
}

}  // namespace wavebuoy::bem_detail

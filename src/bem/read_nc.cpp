// docs/model.md §14.2: the Capytaine NetCDF database (netCDF C API). Capytaine stores dimensional
// coefficients; complex forces carry a leading `complex` dimension [re, im] and use the
// e^{-i omega t} convention, conjugated here to WAMIT's / BEMIO's e^{+i omega t}. The Heave dof is
// found by its label in the radiating_dof / influenced_dof coordinates.
#include <netcdf.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <vector>

#include "bem_detail.hpp"

namespace wavebuoy::bem_detail {
namespace {

// docs/model.md §14.2, "Bounded by the file": the header of a classic-format file (CDF-1, -2,
// -5: the netCDF specification's "classic format") is walked before the netCDF library opens it,
// and every size it states (names, attribute values, dimensions, each variable's extent) must fit
// in the file: the library allocates from the header at open, so a damaged header could
// otherwise ask for gigabytes (or hang) before any error. NetCDF-4 (HDF5) files are not walked.
void check_classic_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return;  // nc_open reports it
  in.seekg(0, std::ios::end);
  const auto file_size = static_cast<std::uint64_t>(std::max<std::streamoff>(0, in.tellg()));
  in.seekg(0);
  const std::uint64_t head_max = std::min<std::uint64_t>(file_size, std::uint64_t{16} << 20);
  std::vector<unsigned char> h(static_cast<std::size_t>(head_max));
  in.read(reinterpret_cast<char*>(h.data()), static_cast<std::streamsize>(h.size()));
  if (h.size() < 4 || h[0] != 'C' || h[1] != 'D' || h[2] != 'F') return;  // not classic
  const int version = h[3];
  if (version != 1 && version != 2 && version != 5) return;  // nc_open refuses it
  std::size_t at = 4;
  auto damaged = [&](const std::string& what) {
    fail(path, "damaged NetCDF header: " + what + " (byte " + std::to_string(at) + " of " +
                   std::to_string(file_size) + ")");
  };
  auto uint = [&](std::size_t bytes) {
    if (at + bytes > h.size()) damaged("it ends early");
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < bytes; ++i) v = (v << 8) | h[at + i];
    at += bytes;
    return v;
  };
  const std::size_t count_bytes = version == 5 ? 8 : 4;
  auto skip = [&](std::uint64_t bytes, const char* what) {
    const std::uint64_t padded = (bytes + 3) / 4 * 4;
    if (bytes > h.size() || padded > h.size() - at)
      damaged(std::string(what) + " of " + std::to_string(bytes) + " bytes");
    at += static_cast<std::size_t>(padded);
  };
  auto type_size = [&](std::uint64_t type) -> std::uint64_t {
    switch (type) {
      case 1:
      case 2:
      case 7:
        return 1;
      case 3:
      case 8:
        return 2;
      case 4:
      case 5:
      case 9:
        return 4;
      case 6:
      case 10:
      case 11:
        return 8;
      default:
        damaged("unknown value type " + std::to_string(type));
    }
    return 0;
  };
  auto attributes = [&] {
    const std::uint64_t tag = uint(4), n = uint(count_bytes);
    if (tag == 0 && n == 0) return;
    if (tag != 0x0C) damaged("expected an attribute list");
    if (n > h.size()) damaged(std::to_string(n) + " attributes");
    for (std::uint64_t i = 0; i < n; ++i) {
      skip(uint(count_bytes), "a name");
      const std::uint64_t size = type_size(uint(4)), values = uint(count_bytes);
      if (values > h.size()) damaged("an attribute of " + std::to_string(values) + " values");
      skip(values * size, "an attribute");
    }
  };
  const std::uint64_t numrecs = uint(count_bytes);
  std::vector<std::uint64_t> dims;
  {
    const std::uint64_t tag = uint(4), n = uint(count_bytes);
    if (!(tag == 0 && n == 0)) {
      if (tag != 0x0A) damaged("expected the dimension list");
      if (n > h.size()) damaged(std::to_string(n) + " dimensions");
      for (std::uint64_t i = 0; i < n; ++i) {
        skip(uint(count_bytes), "a name");
        dims.push_back(uint(count_bytes));
      }
    }
  }
  attributes();
  const std::uint64_t tag = uint(4), nvars = uint(count_bytes);
  if (tag == 0 && nvars == 0) return;
  if (tag != 0x0B) damaged("expected the variable list");
  if (nvars > h.size()) damaged(std::to_string(nvars) + " variables");
  const std::uint64_t record_count = numrecs == 0xFFFFFFFFull ? 0 : numrecs;
  for (std::uint64_t i = 0; i < nvars; ++i) {
    skip(uint(count_bytes), "a name");
    const std::uint64_t nd = uint(count_bytes);
    if (nd > 1024) damaged(std::to_string(nd) + " dimensions of a variable");
    std::uint64_t values = 1;
    bool record = false;
    for (std::uint64_t k = 0; k < nd; ++k) {
      const std::uint64_t id = uint(count_bytes);
      if (id >= dims.size()) damaged("a variable's dimension " + std::to_string(id));
      const std::uint64_t len = dims[static_cast<std::size_t>(id)] == 0
                                    ? (record = true, record_count)
                                    : dims[static_cast<std::size_t>(id)];
      if (len != 0 && values > BemLimits::max_values / len)
        damaged("a variable of more than " + std::to_string(BemLimits::max_values) + " values");
      values *= len;
    }
    attributes();
    const std::uint64_t size = type_size(uint(4));
    (void)uint(count_bytes);  // vsize
    const std::uint64_t begin = uint(version == 1 ? 4 : 8);
    if (values > BemLimits::max_values)
      damaged("a variable of " + std::to_string(values) + " values, more than the " +
              std::to_string(BemLimits::max_values) + " accepted");
    if (!record && (begin > file_size || values * size > file_size - begin))
      damaged("a variable of " + std::to_string(values * size) + " bytes at byte " +
              std::to_string(begin) + ", beyond the end of the file");
  }
  if (record_count > BemLimits::max_values) damaged(std::to_string(record_count) + " records");
}

class NcFile {
 public:
  explicit NcFile(const std::string& path) : path_(path) {
    check_classic_header(path);
    const int rc = nc_open(path.c_str(), NC_NOWRITE, &id_);
    if (rc != NC_NOERR)
      fail(path, std::string("not a readable NetCDF file (") + nc_strerror(rc) + ")");
    int format = 0;
    nc_inq_format(id_, &format);
    // The classic formats store every value uncompressed: a variable cannot hold more bytes than
    // the file has. (NetCDF-4 may compress: there only the budget holds.)
    classic_ =
        format == NC_FORMAT_CLASSIC || format == NC_FORMAT_64BIT_OFFSET || format == NC_FORMAT_CDF5;
    std::error_code ec;
    file_size_ = std::filesystem::file_size(path, ec);
    if (ec) file_size_ = 0;
  }
  NcFile(const NcFile&) = delete;
  NcFile& operator=(const NcFile&) = delete;
  ~NcFile() { nc_close(id_); }

  [[nodiscard]] bool has(const std::string& name) const {
    int v = 0;
    return nc_inq_varid(id_, name.c_str(), &v) == NC_NOERR;
  }
  [[nodiscard]] int var(const std::string& name) const {
    int v = 0;
    if (nc_inq_varid(id_, name.c_str(), &v) != NC_NOERR)
      fail(path_, "variable " + name + ": missing");
    return v;
  }
  // Dimension names and lengths of a variable.
  [[nodiscard]] std::vector<std::pair<std::string, std::size_t>> dims(
      const std::string& name) const {
    const int v = var(name);
    int nd = 0;
    nc_inq_varndims(id_, v, &nd);
    std::vector<int> ids(static_cast<std::size_t>(std::max(nd, 1)));
    nc_inq_vardimid(id_, v, ids.data());
    std::vector<std::pair<std::string, std::size_t>> out;
    for (int i = 0; i < nd; ++i) {
      char buf[NC_MAX_NAME + 1] = {};
      std::size_t len = 0;
      nc_inq_dim(id_, ids[static_cast<std::size_t>(i)], buf, &len);
      out.emplace_back(buf, len);
    }
    return out;
  }
  // The number of values of a variable from its dimensions, checked against the budget
  // (BemLimits::max_values) and, in the classic formats, the file's size before anything is
  // allocated: a damaged header cannot ask for more memory than that.
  [[nodiscard]] std::size_t checked_size(const std::string& name, std::size_t value_bytes) const {
    std::size_t n = 1;
    for (const auto& d : dims(name)) {
      if (d.second != 0 && n > BemLimits::max_values / d.second)
        fail(path_, "variable " + name + ": its dimensions hold more than " +
                        std::to_string(BemLimits::max_values) + " values (a damaged header?)");
      n *= d.second;
    }
    if (n > BemLimits::max_values)
      fail(path_, "variable " + name + ": " + std::to_string(n) + " values, more than the " +
                      std::to_string(BemLimits::max_values) + " accepted (a damaged header?)");
    if (classic_ && file_size_ > 0 && n * value_bytes > file_size_)
      fail(path_, "variable " + name + ": its dimensions give " + std::to_string(n) +
                      " values, more than the file's " + std::to_string(file_size_) +
                      " bytes can hold (a damaged header or a truncated file)");
    return n;
  }
  [[nodiscard]] std::vector<double> doubles(const std::string& name) const {
    const int v = var(name);
    nc_type type = 0;
    nc_inq_vartype(id_, v, &type);
    std::size_t type_size = 8;
    if (nc_inq_type(id_, type, nullptr, &type_size) != NC_NOERR || type_size == 0) type_size = 1;
    const std::size_t n = checked_size(name, type_size);
    std::vector<double> out(n);
    const int rc = nc_get_var_double(id_, v, out.data());
    if (rc != NC_NOERR)
      fail(path_, "variable " + name + ": " + nc_strerror(rc) + " (truncated file?)");
    return out;
  }
  [[nodiscard]] double scalar(const std::string& name) const {
    const std::vector<double> v = doubles(name);
    if (v.size() != 1) fail(path_, "variable " + name + ": expected a scalar");
    return v[0];
  }
  // A char coordinate (label, strlen): its labels.
  [[nodiscard]] std::vector<std::string> labels(const std::string& name) const {
    const auto d = dims(name);
    const int v = var(name);
    nc_type type = 0;
    nc_inq_vartype(id_, v, &type);
    if (type != NC_CHAR || d.size() != 2)
      fail(path_, "variable " + name + ": expected a (label, string) character array");
    std::vector<char> buf(checked_size(name, 1));
    if (nc_get_var_text(id_, v, buf.data()) != NC_NOERR)
      fail(path_, "variable " + name + ": unreadable");
    std::vector<std::string> out;
    for (std::size_t i = 0; i < d[0].second; ++i) {
      std::string s(buf.data() + i * d[1].second, d[1].second);
      s.erase(std::find(s.begin(), s.end(), '\0'), s.end());
      while (!s.empty() && s.back() == ' ') s.pop_back();
      out.push_back(s);
    }
    return out;
  }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
  int id_ = -1;
  bool classic_ = false;
  std::uintmax_t file_size_ = 0;
};

// The heave dof: "Heave", or in a multi-body file the first body's "BODY__Heave". `body` is
// set by the first call (empty for "Heave") and required by the second, so that the
// coefficients, C33 and the excitation are all the same body's.
std::size_t heave_index(const NcFile& f, const std::string& coord, std::string& body, bool first) {
  const std::vector<std::string> l = f.labels(coord);
  const std::string suffix = "__Heave";
  for (std::size_t i = 0; i < l.size(); ++i) {
    std::string name;
    if (l[i] == "Heave") {
      name.clear();
    } else if (l[i].size() > suffix.size() && l[i].ends_with(suffix)) {
      name = l[i].substr(0, l[i].size() - suffix.size());
    } else {
      continue;
    }
    if (first) {
      body = name;
      return i;
    }
    if (name == body) return i;
  }
  fail(f.path(), "variable " + coord + ": no 'Heave' dof" +
                     (first || body.empty() ? std::string() : " of body '" + body + "'"));
}

void expect_dims(const NcFile& f, const std::string& name,
                 const std::vector<std::string>& expected) {
  const auto d = f.dims(name);
  std::string want, got;
  for (const auto& e : expected) want += (want.empty() ? "" : ", ") + e;
  for (const auto& e : d) got += (got.empty() ? "" : ", ") + e.first;
  if (d.size() != expected.size())
    fail(f.path(), "variable " + name + ": expected " + std::to_string(expected.size()) +
                       " dimensions (" + want + "), found (" + got + ")");
  for (std::size_t i = 0; i < d.size(); ++i)
    if (d[i].first != expected[i])
      fail(f.path(),
           "variable " + name + ": expected dimensions (" + want + "), found (" + got + ")");
}

}  // namespace

HeaveDatabase read_nc(const std::string& path) {
  const NcFile f(path);
  HeaveDatabase db;
  db.source = path;
  db.format = "capytaine-nc";
  db.rho = f.has("rho") ? f.scalar("rho") : 1000.0;
  db.g = f.has("g") ? f.scalar("g") : 9.81;
  if (!(std::isfinite(db.rho) && db.rho > 0.0) || !(std::isfinite(db.g) && db.g > 0.0))
    fail(path, "variables rho = " + std::to_string(db.rho) + ", g = " + std::to_string(db.g) +
                   ": must be positive (a truncated or damaged file?)");
  if (f.has("water_depth")) {
    db.depth = f.scalar("water_depth");
    if (!std::isfinite(db.depth)) db.depth = 0.0;  // Capytaine writes inf for deep water
  }
  db.omega = f.doubles("omega");
  const std::size_t nw = db.omega.size();
  std::string body;
  const std::size_t ir = heave_index(f, "radiating_dof", body, true);
  const std::size_t ii = heave_index(f, "influenced_dof", body, false);
  if (!body.empty())
    db.note += (db.note.empty() ? "" : "; ") + std::string("multi-body file: body '") + body +
               "' used (its coefficients, C33 and excitation)";
  for (const char* name : {"added_mass", "radiation_damping"}) {
    expect_dims(f, name, {"omega", "radiating_dof", "influenced_dof"});
    const auto d = f.dims(name);
    const std::vector<double> v = f.doubles(name);
    std::vector<double>& out = std::string(name) == "added_mass" ? db.added_mass : db.damping;
    out.resize(nw);
    for (std::size_t k = 0; k < nw; ++k) out[k] = v[(k * d[1].second + ir) * d[2].second + ii];
  }
  if (f.has("hydrostatic_stiffness")) {
    expect_dims(f, "hydrostatic_stiffness", {"influenced_dof", "radiating_dof"});
    const auto d = f.dims("hydrostatic_stiffness");
    db.stiffness = f.doubles("hydrostatic_stiffness")[ii * d[1].second + ir];
    if (!std::isfinite(db.stiffness))
      fail(path, "variable hydrostatic_stiffness: the heave entry is not finite");
  }
  if (f.has("disp_vol")) {
    db.volume = f.scalar("disp_vol");
    if (!std::isfinite(db.volume)) fail(path, "variable disp_vol: not finite");
  }
  if (f.has("wave_direction")) db.headings = f.doubles("wave_direction");  // radians
  auto forces = [&](const char* name) {
    std::vector<std::vector<std::complex<double>>> x;
    if (!f.has(name)) return x;
    expect_dims(f, name, {"complex", "omega", "wave_direction", "influenced_dof"});
    const auto d = f.dims(name);
    const std::size_t nh = d[2].second, nd = d[3].second;
    if (d[0].second != 2) fail(path, std::string("variable ") + name + ": complex dimension != 2");
    const std::vector<double> v = f.doubles(name);
    x.assign(nh, std::vector<std::complex<double>>(nw));
    const std::size_t half = nw * nh * nd;
    for (std::size_t h = 0; h < nh; ++h)
      for (std::size_t k = 0; k < nw; ++k) {
        const std::size_t i = (k * nh + h) * nd + ii;
        // e^{-i omega t} -> e^{+i omega t}: the complex conjugate.
        x[h][k] = std::complex<double>(v[i], -v[half + i]);
      }
    return x;
  };
  db.excitation = forces("excitation_force");
  db.froude_krylov = forces("Froude_Krylov_force");
  db.diffraction = forces("diffraction_force");
  if (db.headings.empty() && !db.excitation.empty()) db.headings.assign(db.excitation.size(), 0.0);
  finish(db);
  return db;
}

}  // namespace wavebuoy::bem_detail

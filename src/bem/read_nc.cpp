// docs/model.md §14.2: the Capytaine NetCDF database (netCDF C API). Capytaine stores dimensional
// coefficients; complex forces carry a leading `complex` dimension [re, im] and use the
// e^{-i omega t} convention, conjugated here to WAMIT's / BEMIO's e^{+i omega t}. The Heave dof is
// found by its label in the radiating_dof / influenced_dof coordinates.
#include <netcdf.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <complex>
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
  // A label coordinate: its labels. Capytaine writes them as a (label, strlen) character array
  // in NetCDF-3 (2.x) and as a variable-length string array in NetCDF-4 (1.x), and a scalar name
  // (body_name) as a 1-D character array or a string scalar.
  [[nodiscard]] std::vector<std::string> labels(const std::string& name) const {
    const auto d = dims(name);
    const int v = var(name);
    nc_type type = 0;
    nc_inq_vartype(id_, v, &type);
    std::vector<std::string> out;
    auto trim = [](std::string s) {
      s.erase(std::find(s.begin(), s.end(), '\0'), s.end());
      while (!s.empty() && s.back() == ' ') s.pop_back();
      return s;
    };
    if (type == NC_STRING && d.size() <= 1) {
      const std::size_t n = d.empty() ? 1 : checked_size(name, 1);
      std::vector<char*> buf(n, nullptr);
      if (nc_get_var_string(id_, v, buf.data()) != NC_NOERR)
        fail(path_, "variable " + name + ": unreadable");
      for (char* p : buf) out.push_back(trim(p ? std::string(p) : std::string()));
      nc_free_string(n, buf.data());
      return out;
    }
    if (type != NC_CHAR || d.empty() || d.size() > 2)
      fail(path_, "variable " + name +
                      ": expected labels (a (label, string) character array or a string array)");
    std::vector<char> buf(checked_size(name, 1));
    if (!buf.empty() && nc_get_var_text(id_, v, buf.data()) != NC_NOERR)
      fail(path_, "variable " + name + ": unreadable");
    if (d.size() == 1) return {trim(std::string(buf.data(), buf.size()))};
    for (std::size_t i = 0; i < d[0].second; ++i)
      out.push_back(trim(std::string(buf.data() + i * d[1].second, d[1].second)));
    return out;
  }
  // A global text attribute, or "" when the file has none.
  [[nodiscard]] std::string text_attribute(const std::string& name) const {
    nc_type type = 0;
    std::size_t len = 0;
    if (nc_inq_att(id_, NC_GLOBAL, name.c_str(), &type, &len) != NC_NOERR) return {};
    if (type == NC_CHAR) {
      if (len > (std::size_t{1} << 16)) fail(path_, "attribute " + name + ": too long");
      std::string s(len, '\0');
      if (len > 0 && nc_get_att_text(id_, NC_GLOBAL, name.c_str(), s.data()) != NC_NOERR)
        fail(path_, "attribute " + name + ": unreadable");
      s.erase(std::find(s.begin(), s.end(), '\0'), s.end());
      return s;
    }
    if (type == NC_STRING && len == 1) {
      char* p = nullptr;
      if (nc_get_att_string(id_, NC_GLOBAL, name.c_str(), &p) != NC_NOERR)
        fail(path_, "attribute " + name + ": unreadable");
      std::string s = p ? p : "";
      nc_free_string(1, &p);
      return s;
    }
    fail(path_, "attribute " + name + ": expected text");
  }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
  int id_ = -1;
  bool classic_ = false;
  std::uintmax_t file_size_ = 0;
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// docs/model.md §14.8: the bodies of a file, from its dof labels: "Heave" (any case: WecOptTool
// names it "HEAVE") for one body, "BODY__Heave" for each body of a multi-body file, in the order
// of the labels.
std::vector<std::string> heave_bodies(const std::vector<std::string>& l) {
  std::vector<std::string> bodies;
  bool single = false;
  for (const std::string& x : l) {
    const std::string s = lower(x);
    if (s == "heave") {
      single = true;
    } else if (s.size() > 7 && s.ends_with("__heave")) {
      bodies.push_back(x.substr(0, x.size() - 7));
    }
  }
  if (single && bodies.empty()) bodies.emplace_back();
  return bodies;
}

// The index of body `body`'s heave among the labels of `coord`.
std::size_t heave_index(const NcFile& f, const std::string& coord, const std::string& body) {
  const std::vector<std::string> l = f.labels(coord);
  for (std::size_t i = 0; i < l.size(); ++i) {
    const std::string s = lower(l[i]);
    if (body.empty() ? s == "heave"
                     : l[i].size() == body.size() + 7 && s.ends_with("__heave") &&
                           l[i].compare(0, body.size(), body) == 0)
      return i;
  }
  fail(f.path(), "variable " + coord + ": no 'Heave' dof" +
                     (body.empty() ? std::string() : " of body '" + body + "'"));
}

// The flat index of the value at `at` (dimension name -> index) in a variable whose dimensions
// are those of `at`, in any order (Capytaine's order changed between versions); a dimension
// named in `aliases` (old name -> new) is taken under its new name, and any further dimension
// must have length 1.
std::size_t flat_index(const NcFile& f, const std::string& name,
                       const std::vector<std::pair<std::string, std::size_t>>& at,
                       std::vector<std::pair<std::string, std::size_t>>* extents = nullptr) {
  const auto d = f.dims(name);
  std::size_t index = 0;
  std::vector<bool> found(at.size(), false);
  for (const auto& [dim_raw, len] : d) {
    const std::string dim = dim_raw == "angle" ? std::string("wave_direction") : dim_raw;
    std::size_t i = 0;
    if (const auto it =
            std::find_if(at.begin(), at.end(), [&](const auto& p) { return p.first == dim; });
        it != at.end()) {
      const auto k = static_cast<std::size_t>(it - at.begin());
      found[k] = true;
      i = it->second;
      if (i >= len)
        fail(f.path(), "variable " + name + ": dimension " + dim + " has " + std::to_string(len) +
                           " entries, entry " + std::to_string(i) + " wanted");
    } else if (len != 1) {
      fail(f.path(), "variable " + name + ": unexpected dimension " + dim + " of length " +
                         std::to_string(len));
    }
    index = index * len + i;
  }
  for (std::size_t k = 0; k < at.size(); ++k)
    if (!found[k]) fail(f.path(), "variable " + name + ": no dimension " + at[k].first);
  if (extents) {
    extents->clear();
    for (const auto& [dim_raw, len] : d)
      extents->emplace_back(dim_raw == "angle" ? std::string("wave_direction") : dim_raw, len);
  }
  return index;
}

// The stride of dimension `dim` in variable `name` (its dimensions as flat_index found them).
std::size_t stride(const std::vector<std::pair<std::string, std::size_t>>& extents,
                   const std::string& dim) {
  std::size_t s = 1;
  for (std::size_t i = extents.size(); i-- > 0;) {
    if (extents[i].first == dim) return s;
    s *= extents[i].second;
  }
  return 0;
}

std::size_t extent(const std::vector<std::pair<std::string, std::size_t>>& extents,
                   const std::string& dim) {
  for (const auto& e : extents)
    if (e.first == dim) return e.second;
  return 1;
}

}  // namespace

HeaveDatabase read_nc(const std::string& path, std::size_t body) {
  const NcFile f(path);
  HeaveDatabase db;
  db.source = path;
  db.format = "capytaine-nc";
  const std::string version = f.text_attribute("capytaine_version");
  db.producer = version.empty() ? std::string("capytaine") : "capytaine " + version;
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
  // docs/model.md §14.8: the bodies, from the radiating dofs' labels.
  const std::vector<std::string> rlabels = f.labels("radiating_dof");
  std::vector<std::string> bodies = heave_bodies(rlabels);
  if (bodies.empty()) {
    std::string list;
    for (const auto& l : rlabels) list += (list.empty() ? "'" : ", '") + l + "'";
    fail(path, "variable radiating_dof: no 'Heave' dof (labels: " + list + ")");
  }
  const bool single = bodies.size() == 1 && bodies[0].empty();
  std::vector<std::string> names = bodies;
  if (single && f.has("body_name")) {
    const std::vector<std::string> n = f.labels("body_name");
    if (n.size() == 1) names[0] = n[0];
  }
  const std::size_t b = choose_body(db, body, bodies.size(), names);
  const std::string prefix = single ? std::string() : bodies[b - 1];
  const std::size_t ir = heave_index(f, "radiating_dof", prefix);
  const std::size_t ii = heave_index(f, "influenced_dof", prefix);
  std::vector<std::pair<std::string, std::size_t>> ext;
  for (const char* name : {"added_mass", "radiation_damping"}) {
    const std::size_t base =
        flat_index(f, name, {{"omega", 0}, {"radiating_dof", ir}, {"influenced_dof", ii}}, &ext);
    if (extent(ext, "omega") != nw)
      fail(path, std::string("variable ") + name + ": not one value per frequency");
    const std::size_t so = stride(ext, "omega");
    const std::vector<double> v = f.doubles(name);
    std::vector<double>& out = std::string(name) == "added_mass" ? db.added_mass : db.damping;
    out.resize(nw);
    for (std::size_t k = 0; k < nw; ++k) out[k] = v[base + k * so];
  }
  if (f.has("hydrostatic_stiffness")) {
    const std::size_t at =
        flat_index(f, "hydrostatic_stiffness", {{"influenced_dof", ii}, {"radiating_dof", ir}});
    db.stiffness = f.doubles("hydrostatic_stiffness")[at];
    if (!std::isfinite(db.stiffness))
      fail(path, "variable hydrostatic_stiffness: the heave entry is not finite");
  } else {
    db.note += (db.note.empty() ? "" : "; ") +
               std::string("no hydrostatics in the file: C33 comes from the hull");
  }
  if (f.has("disp_vol") && f.dims("disp_vol").empty()) {
    db.volume = f.scalar("disp_vol");
    if (!std::isfinite(db.volume)) fail(path, "variable disp_vol: not finite");
  }
  // docs/model.md §14.2, §14.8: the excitation convention. Capytaine's phasors are e^{-i omega t}:
  // a Capytaine 2.x file (no incoming_waves_convention attribute) holds the complex conjugates of
  // WAMIT's forces, conjugated here (the OES sphere's 2.3.1 file against its WAMIT run). Capytaine
  // 1.x wrote the attribute: "nemoh" (its default) forces are WAMIT's phasors as they stand (the
  // WaveBot's 1.4 file against its WAMIT run: tests/unit/test_bem_hulls.cpp), kept; its "wamit"
  // potential is minus the conjugate of the "nemoh" one, so its forces are the conjugates of
  // those: conjugated, like 2.x's.
  const std::string conv = lower(f.text_attribute("incoming_waves_convention"));
  bool conjugate = true;
  if (conv.empty()) {
    db.convention = "capytaine";
  } else if (conv == "nemoh") {
    db.convention = "nemoh";
    conjugate = false;
  } else if (conv == "wamit") {
    db.convention = "wamit";
  } else {
    fail(path, "attribute incoming_waves_convention = '" + conv +
                   "': expected 'nemoh' or 'wamit' (Capytaine 1.x)");
  }
  for (const char* hname : {"wave_direction", "angle"})
    if (db.headings.empty() && f.has(hname)) db.headings = f.doubles(hname);  // radians
  std::size_t ire = 0, iim = 1;
  if (f.has("complex")) {
    const std::vector<std::string> c = f.labels("complex");
    if (c.size() != 2 || !((c[0] == "re" && c[1] == "im") || (c[0] == "im" && c[1] == "re")))
      fail(path, "variable complex: expected the labels 're', 'im'");
    if (c[0] == "im") std::swap(ire, iim);
  }
  auto forces = [&](const char* name) {
    std::vector<std::vector<std::complex<double>>> x;
    if (!f.has(name)) return x;
    bool has_direction = false;
    for (const auto& d : f.dims(name))
      if (d.first == "wave_direction" || d.first == "angle") has_direction = true;
    std::vector<std::pair<std::string, std::size_t>> at = {
        {"complex", 0}, {"omega", 0}, {"influenced_dof", ii}};
    if (has_direction) at.emplace_back("wave_direction", 0);
    const std::size_t base = flat_index(f, name, at, &ext);
    if (extent(ext, "complex") != 2)
      fail(path, std::string("variable ") + name + ": complex dimension != 2");
    if (extent(ext, "omega") != nw)
      fail(path, std::string("variable ") + name + ": not one value per frequency");
    const std::size_t nh = extent(ext, "wave_direction");
    const std::size_t sc = stride(ext, "complex"), sw = stride(ext, "omega"),
                      sh = has_direction ? stride(ext, "wave_direction") : 0;
    const std::vector<double> v = f.doubles(name);
    x.assign(nh, std::vector<std::complex<double>>(nw));
    for (std::size_t h = 0; h < nh; ++h)
      for (std::size_t k = 0; k < nw; ++k) {
        const std::size_t i = base + k * sw + h * sh;
        const std::complex<double> z(v[i + ire * sc], v[i + iim * sc]);
        x[h][k] = conjugate ? std::conj(z) : z;
      }
    return x;
  };
  db.excitation = forces("excitation_force");
  db.froude_krylov = forces("Froude_Krylov_force");
  db.diffraction = forces("diffraction_force");
  if (db.excitation.empty() && !db.froude_krylov.empty() &&
      db.froude_krylov.size() == db.diffraction.size()) {
    // Capytaine 1.x writes no excitation_force: the sum of its two parts.
    db.excitation = db.froude_krylov;
    for (std::size_t h = 0; h < db.excitation.size(); ++h)
      for (std::size_t k = 0; k < nw; ++k) db.excitation[h][k] += db.diffraction[h][k];
    db.note += (db.note.empty() ? "" : "; ") +
               std::string(
                   "excitation = Froude_Krylov_force + diffraction_force (the file has no "
                   "excitation_force)");
  }
  if (db.headings.empty() && !db.excitation.empty()) db.headings.assign(db.excitation.size(), 0.0);
  if (!db.excitation.empty() && db.headings.size() != db.excitation.size())
    fail(path, "variable wave_direction: " + std::to_string(db.headings.size()) +
                   " directions, but the forces have " + std::to_string(db.excitation.size()));
  finish(db);
  return db;
}

}  // namespace wavebuoy::bem_detail

// docs/model.md §14.2: the WAMIT .out report. WAMIT prints nondimensional coefficients with the
// length scale L = ULEN ("Length scale") and the gravity g of the run: for heave,
//   A = Abar rho L^3,  B = Bbar rho omega L^3,  X = Xbar rho g L^2 (per metre of wave amplitude),
//   C33 = Cbar rho g L^2, volume = VOL L^3;
// the report does not name rho: rho = 1000 kg/m^3 is taken. "Wave period = zero" is the
// infinite-frequency limit (A_inf), "Wave period = infinite" the zero-frequency one (A(0), not
// kept). Excitation (mode, modulus, phase in degrees) is e^{+i omega t}.
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>

#include "bem_detail.hpp"
#include "wavebuoy/io/files.hpp"

namespace wavebuoy {
namespace bem_detail {
namespace {

bool contains(const std::string& s, const std::string& p) {
  return s.find(p) != std::string::npos;
}

double number_after(const std::string& file, int line_no, const std::string& line,
                    const std::string& key) {
  const std::size_t at = line.find(key);
  if (at == std::string::npos) fail(file + ":" + std::to_string(line_no), "no '" + key + "'");
  std::istringstream in(line.substr(at + key.size()));
  double v = 0.0;
  if (!(in >> v))
    fail(file + ":" + std::to_string(line_no), "expected a number after '" + key + "'");
  return v;
}

}  // namespace

HeaveDatabase read_wamit(const std::string& path, std::size_t body) {
  return parse_wamit_out(read_text_input(path), path, body);
}

}  // namespace bem_detail

using bem_detail::choose_body;
using bem_detail::contains;
using bem_detail::fail;
using bem_detail::finish;
using bem_detail::number_after;

HeaveDatabase parse_wamit_out(const std::string& text, const std::string& path, std::size_t body) {
  HeaveDatabase db;
  db.source = path;
  db.format = "wamit-out";
  db.producer = "wamit";
  db.convention = "wamit";
  db.rho = 1000.0;
  // docs/model.md §14.8: a run of N bodies prints N blocks of hydrostatics (each with its
  // "Volumes (VOLX,VOLY,VOLZ):" line) and the modes 1 ... 6N; body k's heave is mode 6 (k - 1) + 3.
  std::size_t listed_bodies = 0;
  {
    const std::string key = "Volumes (VOLX,VOLY,VOLZ):";
    std::size_t at = 0;
    while ((at = text.find(key, at)) != std::string::npos) {
      ++listed_bodies;
      at += key.size();
    }
  }
  const std::size_t chosen = choose_body(db, body, std::max<std::size_t>(listed_bodies, 1), {});
  const int heave = static_cast<int>(6 * (chosen - 1) + 3);
  std::istringstream in(text);
  double len = 1.0;
  bool have_gravity = false, have_length = false;
  double c33 = std::numeric_limits<double>::quiet_NaN(), vol = c33, a_inf = c33;
  // Per period block: omega, A33, B33, excitation per heading (diffraction, Froude-Krylov).
  std::vector<double> w, a, b;
  std::map<double, std::size_t> heading_index;
  std::vector<double> headings;
  std::vector<std::map<std::size_t, std::complex<double>>> diff, fk;  // per omega: heading -> X
  enum class Block { none, inf_period, zero_period, period } block = Block::none;
  enum class Table {
    none,
    added,
    added_damping,
    diffraction,
    froude_krylov,
    other
  } table = Table::none;
  std::size_t cur_heading = 0;
  // The header's table of the periods run ("Period  Time  RAD  DIFF"): how many blocks the report
  // must hold. -1 is the infinite period, 0 the zero period.
  enum class Header { before, listing, after } header = Header::before;
  std::size_t listed_periods = 0;
  // Multi-body runs print the hydrostatics of every body: those of the chosen body are kept.
  std::size_t bodies = 0, stiffness_bodies = 0;
  std::string line;
  int no = 0;
  while (std::getline(in, line)) {
    ++no;
    const std::string where = path + ":" + std::to_string(no);
    if (header == Header::listing) {
      std::istringstream s(line);
      double t = 0.0;
      std::string time;
      if (s >> t >> time && time.find(':') != std::string::npos) {
        if (t > 0.0) ++listed_periods;
        continue;
      }
      header = Header::after;
    }
    if (header == Header::before && contains(line, "Period") && contains(line, "Time") &&
        contains(line, "RAD")) {
      header = Header::listing;
      continue;
    }
    if (contains(line, "Gravity:")) {
      db.g = number_after(path, no, line, "Gravity:");
      have_gravity = true;
      if (contains(line, "Length scale:")) {
        len = number_after(path, no, line, "Length scale:");
        have_length = true;
      }
      continue;
    }
    if (contains(line, "Water depth:")) {
      std::istringstream s(line.substr(line.find("Water depth:") + 12));
      std::string word;
      s >> word;
      if (word == "infinite") {
        db.depth = 0.0;
      } else {
        std::istringstream d(word);
        if (!(d >> db.depth) || !std::isfinite(db.depth) || db.depth <= 0.0)
          fail(where, "water depth must be 'infinite' or a positive number, not '" + word + "'");
      }
      continue;
    }
    if (contains(line, "Volumes (VOLX,VOLY,VOLZ):")) {
      std::istringstream s(line.substr(line.find(':') + 1));
      double vx = 0, vy = 0, vz = 0;
      if (!(s >> vx >> vy >> vz)) fail(where, "expected three volumes");
      if (++bodies == chosen) vol = vz;
      continue;
    }
    if (contains(line, "C(3,3),C(3,4),C(3,5):")) {
      const double c = number_after(path, no, line, "C(3,3),C(3,4),C(3,5):");
      if (++stiffness_bodies == chosen) c33 = c;
      continue;
    }
    if (contains(line, "Wave period = infinite")) {
      block = Block::inf_period;
      table = Table::none;
      continue;
    }
    if (contains(line, "Wave period = zero")) {
      block = Block::zero_period;
      table = Table::none;
      continue;
    }
    if (contains(line, "Wave period (sec) =")) {
      const double t = number_after(path, no, line, "Wave period (sec) =");
      if (!(t > 0.0) || !std::isfinite(t)) fail(where, "wave period must be positive");
      if (t < 2.0 * std::numbers::pi / BemLimits::max_omega)
        fail(where, "wave period " + std::to_string(t) + " s: below the " +
                        std::to_string(2.0 * std::numbers::pi / BemLimits::max_omega) +
                        " s accepted (omega above " + std::to_string(BemLimits::max_omega) +
                        " rad/s)");
      block = Block::period;
      table = Table::none;
      w.push_back(2.0 * std::numbers::pi / t);
      a.push_back(std::numeric_limits<double>::quiet_NaN());
      b.push_back(std::numeric_limits<double>::quiet_NaN());
      diff.emplace_back();
      fk.emplace_back();
      continue;
    }
    if (block == Block::none) continue;
    if (contains(line, "ADDED-MASS AND DAMPING COEFFICIENTS")) {
      table = Table::added_damping;
      continue;
    }
    if (contains(line, "ADDED-MASS COEFFICIENTS")) {
      table = Table::added;
      continue;
    }
    if (contains(line, "DIFFRACTION EXCITING FORCES")) {
      table = Table::diffraction;
      continue;
    }
    if (contains(line, "FROUDE-KRYLOV EXCITING FORCES")) {
      table = Table::froude_krylov;
      continue;
    }
    // Every other table ends the one before: Haskind forces, RAOs (their mode-3 rows would
    // otherwise be taken for the excitation's, as in waveBotBuoy.out), pressures, drift forces.
    if (contains(line, "EXCITING FORCES") || contains(line, "MOTIONS") ||
        contains(line, "RESPONSE AMPLITUDE") || contains(line, "HYDRODYNAMIC PRESSURE") ||
        contains(line, "DRIFT") || contains(line, "VELOCITY") || contains(line, "ELEVATION")) {
      table = Table::other;  // not used
      continue;
    }
    if (contains(line, "Wave Heading (deg) :")) {
      const double h = number_after(path, no, line, "Wave Heading (deg) :");
      auto it = heading_index.find(h);
      if (it == heading_index.end()) {
        it = heading_index.emplace(h, headings.size()).first;
        headings.push_back(h);
      }
      cur_heading = it->second;
      continue;
    }
    if (table == Table::none || table == Table::other) continue;
    std::istringstream s(line);
    if (table == Table::added || table == Table::added_damping) {
      int i = 0, j = 0;
      double av = 0.0, bv = 0.0;
      if (!(s >> i >> j >> av)) continue;  // headers, blank lines
      if (i != heave || j != heave) continue;
      if (table == Table::added_damping && !(s >> bv)) fail(where, "expected I J A(I,J) B(I,J)");
      if (block == Block::zero_period) a_inf = av;
      if (block == Block::period) {
        a.back() = av;
        if (table == Table::added_damping) b.back() = bv;
      }
    } else if (block == Block::period) {
      int i = 0;
      double mod = 0.0, pha = 0.0;
      if (!(s >> i >> mod >> pha)) continue;
      if (i != heave) continue;
      if (!(std::isfinite(mod) && mod >= 0.0 && std::isfinite(pha) && std::abs(pha) <= 360.0))
        fail(where, "expected a modulus >= 0 and a phase in degrees");
      auto& m = table == Table::diffraction ? diff.back() : fk.back();
      m[cur_heading] = std::polar(mod, pha * std::numbers::pi / 180.0);
    }
  }
  if (w.empty()) fail(path, "no 'Wave period (sec) =' block: not a WAMIT .out report");
  if (listed_periods > 0 && w.size() < listed_periods)
    fail(path, "the header lists " + std::to_string(listed_periods) +
                   " wave periods, but the report holds " + std::to_string(w.size()) +
                   " 'Wave period (sec) =' blocks: a truncated file");
  if (!have_gravity || !have_length)
    fail(path, "no 'Gravity: ... Length scale: ...' line in the header");
  if (!(std::isfinite(db.g) && db.g > 0.0 && std::isfinite(len) && len > 0.0))
    fail(path, "the gravity and the length scale must be positive");
  const double rho = db.rho, g = db.g;
  const double l3 = len * len * len, l2 = len * len;
  for (std::size_t k = 0; k < w.size(); ++k) {
    if (!std::isfinite(a[k]) || !std::isfinite(b[k]))
      fail(path, "period block " + std::to_string(k + 1) + " (omega = " + std::to_string(w[k]) +
                     " rad/s): no heave (" + std::to_string(heave) + " " + std::to_string(heave) +
                     ") added mass and damping");
    db.omega.push_back(w[k]);
    db.added_mass.push_back(a[k] * rho * l3);
    db.damping.push_back(b[k] * rho * w[k] * l3);
  }
  if (std::isfinite(a_inf)) db.added_mass_inf = a_inf * rho * l3;
  db.stiffness = c33 * rho * g * l2;
  db.volume = vol * l3;
  if (std::isinf(db.stiffness) || std::isinf(db.volume) || std::isinf(db.added_mass_inf))
    fail(path, "C33, the volume or A_inf overflows");
  for (double& h : headings) h *= std::numbers::pi / 180.0;
  auto gather = [&](const std::vector<std::map<std::size_t, std::complex<double>>>& src) {
    std::vector<std::vector<std::complex<double>>> x;
    for (const auto& m : src)
      if (m.size() != headings.size()) return x;  // incomplete: none
    if (headings.empty()) return x;
    x.assign(headings.size(), std::vector<std::complex<double>>(src.size()));
    for (std::size_t k = 0; k < src.size(); ++k)
      for (const auto& [h, v] : src[k]) {
        x[h][k] = v * rho * g * l2;
        if (!std::isfinite(x[h][k].real()) || !std::isfinite(x[h][k].imag()))
          fail(path, "an excitation modulus overflows");
      }
    return x;
  };
  db.excitation = gather(diff);
  db.froude_krylov = gather(fk);
  if (!db.froude_krylov.empty() && !db.excitation.empty()) {
    db.diffraction = db.excitation;
    for (std::size_t h = 0; h < db.diffraction.size(); ++h)
      for (std::size_t k = 0; k < db.diffraction[h].size(); ++k)
        db.diffraction[h][k] -= db.froude_krylov[h][k];
  }
  if (!db.excitation.empty()) db.headings = headings;
  finish(db);
  return db;
}

}  // namespace wavebuoy

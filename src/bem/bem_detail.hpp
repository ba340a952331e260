// docs/model.md §14: what the BEM readers share (not installed).
#pragma once

#include <string>
#include <vector>

#include "wavebuoy/bem/database.hpp"
#include "wavebuoy/errors.hpp"

namespace wavebuoy::bem_detail {

// A ConfigError "FILE: message".
[[noreturn]] void fail(const std::string& file, const std::string& message);
// The readers' common last step: sort by omega, drop omega <= 0 or non-finite entries, and
// compute K(t) (from B) and A_inf (BEMIO's way) where the source has none.
void finish(HeaveDatabase& db);
// docs/model.md §14.2, "Checks on reading": the checks of check_database on a finished database;
// the accepted oddities go to *warnings (when not null).
void check_arrays(const HeaveDatabase& db, std::vector<std::string>* warnings);
// Refuses a frequency grid whose K(t) from B (default_irf_grid) would exceed
// BemLimits::max_kernel_work.
void check_kernel_work(const HeaveDatabase& db);
// K(t) = 2/pi int B cos(omega t) d omega over [omega.front(), omega.back()], B linear between
// the samples, integrated exactly (the limit of BEMIO's trapezoid on a fine omega grid).
std::vector<double> kernel_from_damping(const std::vector<double>& omega,
                                        const std::vector<double>& damping,
                                        const std::vector<double>& t);
// The time grid for a computed K(t): dt = pi / (8 omega_max); t_end the time where K has decayed
// to 0.1 % of its peak (times 1.5), at most half the period 2 pi / d omega the omega grid aliases
// at, and at most 100 s (BEMIO's default).
std::vector<double> default_irf_grid(const std::vector<double>& omega,
                                     const std::vector<double>& damping);

// docs/model.md §14.8, "Body choice": `asked` (0 = not given) of the `count` bodies of db's file
// (names: one per body, or empty): the 1-based body to read; records db.body, db.bodies and the
// note. Refuses a body beyond the file's (ConfigError, key hydro.bem_body, naming the file).
std::size_t choose_body(HeaveDatabase& db, std::size_t asked, std::size_t count,
                        const std::vector<std::string>& names);

HeaveDatabase read_h5(const std::string& path, std::size_t body);
HeaveDatabase read_nc(const std::string& path, std::size_t body);
HeaveDatabase read_wamit(const std::string& path, std::size_t body);

}  // namespace wavebuoy::bem_detail

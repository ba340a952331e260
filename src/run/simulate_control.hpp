// docs/model.md §17 (private header): one run of the linear PTO under its control policy, for the
// Cummins systems' room of NX extra states (simulate_control.cpp instantiates the four of
// simulate_cummins_params).
#pragma once

#include <cstddef>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/model/buoy_system.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace wavebuoy::detail {

template <std::size_t NX>
Result simulate_linear_pto(const Config& config, BuoyParams params, const CumminsParams& cp,
                           const RunOptions& options);

}  // namespace wavebuoy::detail

// wavebuoy, all of it: one include for a program that uses the whole library (wavebuoy::core).
// The layers, bottom to top (README "Layout"): the model (physics pieces, hybrid systems,
// integrators) and the sea, the configuration, one run, the studies; files at the side. A program
// that embeds only the model includes the headers it needs and links wavebuoy::model.
#pragma once

#include "wavebuoy/errors.hpp"
#include "wavebuoy/version.hpp"

// The model: physics pieces, the hybrid systems and the integrators (no configuration).
#include "wavebuoy/model/bench_system.hpp"
#include "wavebuoy/model/buoy_system.hpp"
#include "wavebuoy/model/drivetrain.hpp"
#include "wavebuoy/model/hydro.hpp"
#include "wavebuoy/model/integrate.hpp"
#include "wavebuoy/model/types.hpp"
#include "wavebuoy/model/waves.hpp"

// Control of the model's actuators (docs/model.md §17): the policies of the linear PTO (as a
// wrapper of a hybrid system), a user-defined controller's interface, the MPC.
#include "wavebuoy/control/controlled.hpp"
#include "wavebuoy/control/controller.hpp"
#include "wavebuoy/control/linear.hpp"
#include "wavebuoy/control/mpc.hpp"
#include "wavebuoy/control/mpc_law.hpp"

// Seas and site data.
#include "wavebuoy/sea/ndbc.hpp"
#include "wavebuoy/sea/spectra.hpp"

// The configuration: schema, TOML/JSON input and output, validation.
#include "wavebuoy/config/config.hpp"

// One run: its inputs, simulate, the summary, the bench, the SIMD batch.
#include "wavebuoy/run/batch.hpp"
#include "wavebuoy/run/bench.hpp"
#include "wavebuoy/run/inputs.hpp"
#include "wavebuoy/run/simulate.hpp"
#include "wavebuoy/run/summary.hpp"

// Files.
#include "wavebuoy/io/files.hpp"
#include "wavebuoy/io/io.hpp"

// Studies (wavebuoy::design): the evaluation engine, the design problem, sweeps, optimizers,
// power matrix and AEP, calibration, the paper's study.
#include "wavebuoy/study/calibrate.hpp"
#include "wavebuoy/study/engine.hpp"
#include "wavebuoy/study/matrix.hpp"
#include "wavebuoy/study/optimize.hpp"
#include "wavebuoy/study/problem.hpp"
#include "wavebuoy/study/site.hpp"
#include "wavebuoy/study/study.hpp"
#include "wavebuoy/study/sweep.hpp"
#include "wavebuoy/study/sweep_files.hpp"

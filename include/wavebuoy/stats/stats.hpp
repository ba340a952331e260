// The statistics of loads (docs/model.md §19): environmental contours, extremes, fatigue.
#pragma once

#include "wavebuoy/stats/contour.hpp"
#include "wavebuoy/stats/extremes.hpp"
#include "wavebuoy/stats/fatigue.hpp"

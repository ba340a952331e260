// The files that every report page embeds, compiled into the library (assets.cpp): plotly.js
// (from Debian's python3-plotly, found by CMake: WAVEBUOY_PLOTLY_JS), the page's style and its
// script (report.css, report.js beside this file).
#pragma once

#include <string_view>

namespace wavebuoy::report::assets {

std::string_view plotly_js();
std::string_view report_css();
std::string_view report_js();

}  // namespace wavebuoy::report::assets

// The report pages' embedded files (report_assets.hpp), included byte for byte with the
// assembler's .incbin: no generated source, no copy of plotly.js in the repository. CMake names
// the files (WAVEBUOY_REPORT_PLOTLY_JS, _CSS, _JS) and rebuilds this file when one changes.
#include "report_assets.hpp"

#include <cstddef>

// Each file as the bytes [NAME, NAME_end), followed by a NUL byte (not counted).
#define WAVEBUOY_INCBIN(name, file)                              \
  __asm__(".section .rodata." #name                              \
          ",\"a\",@progbits\n"                                   \
          ".global " #name "\n.hidden " #name                    \
          "\n"                                                   \
          ".balign 16\n" #name ":\n.incbin \"" file              \
          "\"\n"                                                 \
          ".global " #name "_end\n.hidden " #name "_end\n" #name \
          "_end:\n.byte 0\n"                                     \
          ".previous\n")

WAVEBUOY_INCBIN(wavebuoy_report_plotly_js, WAVEBUOY_REPORT_PLOTLY_JS);
WAVEBUOY_INCBIN(wavebuoy_report_css, WAVEBUOY_REPORT_CSS);
WAVEBUOY_INCBIN(wavebuoy_report_js, WAVEBUOY_REPORT_JS);

extern "C" {
extern const char wavebuoy_report_plotly_js[] __attribute__((visibility("hidden")));
extern const char wavebuoy_report_plotly_js_end[] __attribute__((visibility("hidden")));
extern const char wavebuoy_report_css[] __attribute__((visibility("hidden")));
extern const char wavebuoy_report_css_end[] __attribute__((visibility("hidden")));
extern const char wavebuoy_report_js[] __attribute__((visibility("hidden")));
extern const char wavebuoy_report_js_end[] __attribute__((visibility("hidden")));
}

namespace wavebuoy::report::assets {

namespace {
std::string_view bytes(const char* begin, const char* end) {
  return {begin, static_cast<std::size_t>(end - begin)};
}
}  // namespace

std::string_view plotly_js() {
  return bytes(wavebuoy_report_plotly_js, wavebuoy_report_plotly_js_end);
}
std::string_view report_css() {
  return bytes(wavebuoy_report_css, wavebuoy_report_css_end);
}
std::string_view report_js() {
  return bytes(wavebuoy_report_js, wavebuoy_report_js_end);
}

}  // namespace wavebuoy::report::assets

// gnuplot figures: the data and the script go to temporary files, gnuplot draws into a temporary
// image in the target folder, which is renamed into place only when gnuplot succeeded.
#include "plot.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/io.hpp"

namespace wavebuoy::cli {

namespace {

namespace fs = std::filesystem;

std::string terminal_for(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".png") return "pngcairo size 1200,900 font 'sans,11'";
  if (ext == ".svg") return "svg size 1200,900 dynamic font 'sans,11'";
  throw ConfigError(SourceLocation{"--plot " + path}, "", "the plot file must end in .png or .svg");
}

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += (c == '\'') ? std::string("''") : std::string(1, c);
  return out + "'";
}

// Runs `script` (which reads DATA and writes OUT) through gnuplot.
void run_gnuplot(const std::string& data, const std::string& script_body, const std::string& path) {
  const std::string terminal = terminal_for(path);
  const std::string stem = fmt::format("{}.tmp.{}", path, static_cast<long>(::getpid()));
  const std::string data_file = stem + ".dat", script_file = stem + ".gp";
  const std::string image = stem + fs::path(path).extension().string();
  struct Cleanup {
    std::vector<std::string> files;
    ~Cleanup() {
      for (const auto& f : files) std::remove(f.c_str());
    }
  } cleanup{{data_file, script_file, image}};
  write_file_atomic(data_file, data);
  const std::string script =
      fmt::format("set terminal {}\nset output {}\nDATA = {}\n{}\nunset output\n", terminal,
                  quote(image), quote(data_file), script_body);
  write_file_atomic(script_file, script);
  const std::string cmd = "gnuplot " + quote(script_file) + " 2>&1";
  std::FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) throw IoError("cannot run gnuplot (install the gnuplot-nox package)");
  std::string output;
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) output += buf;
  const int status = ::pclose(pipe);
  if (status != 0 || !fs::exists(image) || fs::file_size(image) == 0) {
    throw IoError(fmt::format("gnuplot failed to draw '{}'{}{}", path, output.empty() ? "" : ": ",
                              output.empty() ? "" : output));
  }
  std::error_code ec;
  fs::rename(image, path, ec);
  if (ec) throw IoError(fmt::format("cannot write '{}': {}", path, ec.message()));
}

}  // namespace

void plot_simulation(const TimeSeries& s, const std::string& path, const std::string& title) {
  fmt::memory_buffer data;
  for (std::size_t i = 0; i < s.size(); ++i) {
    fmt::format_to(std::back_inserter(data), "{} {} {} {} {} {} {}\n", s.t[i], s.eta[i], s.z[i],
                   s.rpm[i], s.tension[i], s.power[i], s.load[i]);
  }
  const std::string body = fmt::format(
      "set multiplot layout 4,1 title {} noenhanced\n"
      "set grid\nset lmargin 12\nset key top right\n"
      "set ylabel 'height [m]'\nplot DATA using 1:2 with lines lw 1.5 title 'wave elevation eta',"
      " DATA using 1:3 with lines lw 1.5 title 'buoy centre z'\n"
      "set ylabel 'shaft speed [RPM]'\nplot DATA using 1:4 with lines lw 1.5 title 'RPM'\n"
      "set ylabel 'cable tension [N]'\nplot DATA using 1:5 with lines lw 1.5 title 'tension T'\n"
      "set ylabel 'power [W]'\nset xlabel 'time t [s]'\n"
      "plot DATA using 1:6 with lines lw 1.5 title 'electrical power P_e'\n"
      "unset multiplot\n",
      quote(title));
  run_gnuplot(fmt::to_string(data), body, path);
}

void plot_bench(const TimeSeries& s, double frequency_hz, int cycles, const std::string& path,
                const std::string& title) {
  const double t_end = s.size() > 0 ? s.t.back() : 0.0;
  const double t_start = std::max(0.0, t_end - cycles / frequency_hz);
  fmt::memory_buffer data;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.t[i] < t_start) continue;
    fmt::format_to(std::back_inserter(data), "{} {} {} {}\n", s.t[i], s.rpm[i], 100.0 * s.z[i],
                   s.load[i]);
  }
  const std::string body = fmt::format(
      "set title {} noenhanced\nset grid\nset key top left\n"
      "set xlabel 'time t [s]'\nset ylabel 'shaft speed [RPM]'\n"
      "set y2label 'platform position [cm]'\nset y2tics\nset ytics nomirror\n"
      "plot DATA using 1:2 with lines lw 2 title 'shaft RPM' axes x1y1,"
      " DATA using 1:3 with lines lw 1.5 dt 2 title 'platform position' axes x1y2,"
      " DATA using 1:($4 > 0.5 ? $2 : 1/0) with points pt 7 ps 0.3 title 'load on' axes x1y1\n",
      quote(title));
  run_gnuplot(fmt::to_string(data), body, path);
}

}  // namespace wavebuoy::cli

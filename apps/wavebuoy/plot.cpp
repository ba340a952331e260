// gnuplot figures: the data and the script go to temporary files, gnuplot draws into a temporary
// image, which goes to the target through write_file_atomic only when gnuplot succeeded.
#include "plot.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <utility>
#include <vector>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/io.hpp"

namespace wavebuoy::cli {

namespace {

namespace fs = std::filesystem;

std::string terminal_for(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".png") return "pngcairo size 1200,900 font 'sans,11'";
  if (ext == ".svg") return "svg size 1200,900 dynamic font 'sans,11'";
  throw ConfigError(SourceLocation{"--plot " + path}, "", "the plot file must end in .png or .svg");
}

}  // namespace

std::string gnuplot_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += (c == '\'') ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string gnuplot_text(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '\n') {
      out += "\\n";
    } else {
      if (c == '"' || c == '\\') out += '\\';
      out += c;
    }
  }
  return out + "\"";
}

// Every occurrence of `from` in `s` replaced by `to`.
std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t k = s.find(from); k != std::string::npos; k = s.find(from, k + to.size())) {
    s.replace(k, from.size(), to);
  }
  return s;
}

// Runs `script` (which reads DATA and writes OUT) through gnuplot. The data, the script and the
// image are temporaries of one name in the system's temporary folder ("wavebuoy-plot.tmp.<pid>.
// <n>.*", removed on every exit, and those of killed processes by the next plot); the image then
// goes to `path` through write_file_atomic like every other output (so a device or FIFO is
// written in place and a directory refused).
void run_gnuplot(const std::string& data, const std::string& script_body, const std::string& path) {
  const std::string terminal = terminal_for(path);
  std::error_code ec;
  const fs::path tmp_dir = fs::temp_directory_path(ec);
  const std::string base = ((ec ? fs::path("/tmp") : tmp_dir) / "wavebuoy-plot").string();
  remove_stale_temporaries(base);
  const std::string stem = temporary_name(base);
  const std::string data_file = stem + ".dat", script_file = stem + ".gp";
  const std::string image = stem + fs::path(path).extension().string();
  struct Cleanup {
    std::vector<std::string> files;
    ~Cleanup() {
      for (const auto& f : files) std::remove(f.c_str());
    }
  } cleanup{{data_file, script_file, image}};
  const std::string script =
      fmt::format("set terminal {}\nset output {}\nDATA = {}\n{}\nunset output\n", terminal,
                  gnuplot_quote(image), gnuplot_quote(data_file), script_body);
  for (const auto& [file, text] :
       {std::pair{&data_file, &data}, std::pair{&script_file, &script}}) {
    std::FILE* f = std::fopen(file->c_str(), "wb");
    bool ok = f != nullptr && std::fwrite(text->data(), 1, text->size(), f) == text->size();
    if (f != nullptr) ok = std::fclose(f) == 0 && ok;
    if (!ok) {
      throw IoError(fmt::format("cannot draw '{}': cannot write in the temporary folder '{}': {}",
                                path, fs::path(base).parent_path().string(), std::strerror(errno)));
    }
  }
  const std::string cmd = "gnuplot " + gnuplot_quote(script_file) + " 2>&1";
  std::FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) throw IoError("cannot run gnuplot (install the gnuplot-nox package)");
  std::string output;
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) output += buf;
  const int status = ::pclose(pipe);
  if (status != 0 || !fs::exists(image, ec) || fs::file_size(image, ec) == 0) {
    // gnuplot's messages name the user's figure, not the temporaries.
    output = replace_all(replace_all(replace_all(output, image, path), data_file, "DATA"),
                         script_file, "the plot script");
    throw IoError(fmt::format("gnuplot failed to draw '{}'{}{}", path, output.empty() ? "" : ": ",
                              output.empty() ? "" : output));
  }
  std::string bytes;
  try {
    bytes = read_file(image);
  } catch (const IoError&) {
    throw IoError(fmt::format("cannot draw '{}': gnuplot's image cannot be read back", path));
  }
  write_file_atomic(path, bytes);
}

void plot_simulation(const TimeSeries& s, const std::string& path, const std::string& title) {
  fmt::memory_buffer data;
  for (std::size_t i = 0; i < s.size(); ++i) {
    fmt::format_to(std::back_inserter(data), "{} {} {} {} {} {} {} {}\n", s.t[i], s.eta[i], s.z[i],
                   s.rpm[i], s.tension[i], s.power[i], s.load[i], static_cast<int>(s.mode[i]));
  }
  // The mode panel's labels follow the Mode enum (stuck, free, coupled, sliding).
  std::string mode_tics;
  for (int m = 0; m < 4; ++m) {
    mode_tics += fmt::format("{}'{}' {}", m ? ", " : "", mode_name(static_cast<Mode>(m)), m);
  }
  const std::string body = fmt::format(
      "set multiplot layout 5,1 title {} noenhanced\n"
      "set grid\nset lmargin 12\nset key top right\n"
      "set ylabel 'height [m]'\nplot DATA using 1:2 with lines lw 1.5 title 'wave elevation eta',"
      " DATA using 1:3 with lines lw 1.5 title 'buoy centre z'\n"
      "set ylabel 'shaft speed [RPM]'\nplot DATA using 1:4 with lines lw 1.5 title 'RPM'\n"
      "set ylabel 'cable tension [N]'\nplot DATA using 1:5 with lines lw 1.5 title 'tension T'\n"
      "set ylabel 'power [W]'\n"
      "plot DATA using 1:6 with lines lw 1.5 title 'electrical power P_e'\n"
      "set ylabel 'drivetrain mode'\nset xlabel 'time t [s]'\nset yrange [-0.5:3.5]\n"
      "set ytics ({})\n"
      "plot DATA using 1:8 with steps lw 1.5 title 'mode'\n"
      "unset multiplot\n",
      gnuplot_quote(title), mode_tics);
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
      gnuplot_quote(title));
  run_gnuplot(fmt::to_string(data), body, path);
}

void plot_sweep(const SweepTable& table, const SweepPlot& p, const std::string& path) {
  if (table.rows == 0 || p.axes.empty() || p.axes.size() > 2) {
    throw ConfigError(SourceLocation{"--plot " + path}, "",
                      "a sweep plot draws 1-D and 2-D sweeps");
  }
  auto column = [&](const std::string& name) {
    try {
      return table.column_index(name);
    } catch (const std::out_of_range&) {
      throw ConfigError(SourceLocation{"--plot-y " + name}, name,
                        "the sweep has no column '" + name + "'");
    }
  };
  std::vector<std::size_t> cols;  // data file columns: the axes, then the y's
  for (const auto& a : p.axes) cols.push_back(column(a));
  for (const auto& y : p.y) cols.push_back(column(y));
  const bool two_d = p.axes.size() == 2;
  // A cell as the sweep's CSV has it (shortest round-trip number).
  auto cell = [&](std::size_t r, std::size_t c) { return fmt::format("{}", table.row(r)[c]); };

  // Data: for curves, one gnuplot data block (index) per value of the second key, in order of
  // first appearance; otherwise the rows in grid order.
  std::vector<std::string> second_values;
  std::vector<std::vector<std::size_t>> blocks;
  for (std::size_t r = 0; r < table.rows; ++r) {
    const std::string v = two_d && !p.heatmap ? cell(r, cols[1]) : std::string();
    auto b = static_cast<std::size_t>(std::find(second_values.begin(), second_values.end(), v) -
                                      second_values.begin());
    if (b == second_values.size()) {
      second_values.push_back(v);
      blocks.emplace_back();
    }
    blocks[b].push_back(r);
  }
  fmt::memory_buffer data;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    if (b > 0) fmt::format_to(std::back_inserter(data), "\n\n");
    for (std::size_t r : blocks[b]) {
      for (std::size_t k = 0; k < cols.size(); ++k) {
        fmt::format_to(std::back_inserter(data), "{}{}", k ? " " : "", cell(r, cols[k]));
      }
      fmt::format_to(std::back_inserter(data), "\n");
    }
  }

  std::string body = fmt::format("set multiplot layout {},1 title {} noenhanced\n", p.y.size(),
                                 gnuplot_text(p.title));
  body += two_d && !p.heatmap ? "set grid\nset lmargin 14\nset key outside right top\n"
                              : "set grid\nset lmargin 14\nunset key\n";
  body += fmt::format("set xlabel {} noenhanced\n", gnuplot_quote(p.axis_labels.at(0)));
  const std::size_t first_y = p.axes.size() + 1;  // 1-based column of the first y
  for (std::size_t i = 0; i < p.y.size(); ++i) {
    const std::size_t c = first_y + i;
    if (!two_d) {
      body += fmt::format("set ylabel {} noenhanced\n", gnuplot_quote(p.y_labels.at(i)));
      body += fmt::format(
          "plot DATA using 1:{} with linespoints lw 2 pt 7 ps 0.6 title {} noenhanced\n", c,
          gnuplot_quote(p.y[i]));
    } else if (!p.heatmap) {
      body += fmt::format("set ylabel {} noenhanced\n", gnuplot_quote(p.y_labels.at(i)));
      std::string clauses;
      for (std::size_t b = 0; b < blocks.size(); ++b) {
        clauses += fmt::format(
            "{}DATA index {} using 1:{} with linespoints lw 2 pt 7 ps 0.6 "
            "title {} noenhanced",
            b ? ", " : "", b, c, gnuplot_quote(p.axes[1] + " = " + second_values[b]));
      }
      body += "plot " + clauses + "\n";
    } else {
      body += fmt::format("set ylabel {} noenhanced\nset cblabel {} noenhanced\n",
                          gnuplot_quote(p.axis_labels.at(1)), gnuplot_quote(p.y_labels.at(i)));
      body +=
          "set palette defined (0 '#440154', 0.25 '#3b528b', 0.5 '#21918c', 0.75 '#5ec962', "
          "1 '#fde725')\nunset key\nset autoscale xfix\nset autoscale yfix\nset autoscale cbfix\n";
      body += fmt::format("plot DATA using 1:2:{} with image title {}\n", c, gnuplot_quote(p.y[i]));
    }
  }
  body += "unset multiplot\n";
  run_gnuplot(fmt::to_string(data), body, path);
}

}  // namespace wavebuoy::cli

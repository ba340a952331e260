// wavebuoy._core's loads statistics (docs/guide/loads.md "Python"): environmental contours,
// short-term extremes, rainflow and DEL; NumPy arrays in and out.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/stats/stats.hpp"

namespace py = pybind11;

namespace wavebuoy::python {

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::vector<double> vec(const Array& a, const char* name) {
  if (a.ndim() != 1) {
    throw ConfigError(SourceLocation{name}, "", "expected a one-dimensional array");
  }
  return {a.data(), a.data() + a.size()};
}

py::array_t<double> out(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::dict params(const std::vector<std::pair<std::string, double>>& p) {
  py::dict d;
  for (const auto& [k, v] : p) d[py::str(k)] = v;
  return d;
}

template <class F>
py::object elementwise(const py::object& x, F f) {
  if (py::isinstance<py::float_>(x) || py::isinstance<py::int_>(x)) {
    return py::float_(f(x.cast<double>()));
  }
  const Array a = x.cast<Array>();
  py::array_t<double> r(a.request().shape);
  const double* in = a.data();
  double* o = r.mutable_data();
  for (py::ssize_t i = 0; i < a.size(); ++i) o[i] = f(in[i]);
  return r;
}

}  // namespace

void define_stats(py::module_& mod) {
  py::class_<stats::ExtremeDistribution>(
      mod, "ExtremeDistribution",
      "The distribution of the largest value in the short-term period (docs/model.md §19.2).")
      .def_property_readonly("method",
                             [](const stats::ExtremeDistribution& d) {
                               return std::string(stats::method_name(d.method));
                             })
      .def_property_readonly(
          "parameters", [](const stats::ExtremeDistribution& d) { return params(d.parameters); },
          "The fitted parameters, in scipy.stats' convention (docs/model.md §19.2).")
      .def(
          "cdf",
          [](const stats::ExtremeDistribution& d, const py::object& x) {
            return elementwise(x, [&](double v) { return d.cdf(v); });
          },
          py::arg("x"))
      .def(
          "pdf",
          [](const stats::ExtremeDistribution& d, const py::object& x) {
            return elementwise(x, [&](double v) { return d.pdf(v); });
          },
          py::arg("x"))
      .def(
          "ppf",
          [](const stats::ExtremeDistribution& d, const py::object& q) {
            return elementwise(q, [&](double v) { return d.ppf(v); });
          },
          py::arg("q"))
      .def("most_probable_maximum", &stats::ExtremeDistribution::most_probable_maximum,
           "The mode of the distribution.")
      .def("__repr__", [](const stats::ExtremeDistribution& d) {
        std::string s = "ExtremeDistribution(" + std::string(stats::method_name(d.method));
        for (const auto& [k, v] : d.parameters) s += ", " + k + "=" + std::to_string(v);
        return s + ")";
      });

  py::class_<stats::LongTermExtreme>(mod, "LongTermExtreme",
                                     "MHKiT's full-sea-state long-term extreme: a mixture.")
      .def_property_readonly("weights",
                             [](const stats::LongTermExtreme& l) { return out(l.weights); })
      .def(
          "cdf",
          [](const stats::LongTermExtreme& l, const py::object& x) {
            return elementwise(x, [&](double v) { return l.cdf(v); });
          },
          py::arg("x"))
      .def(
          "ppf",
          [](const stats::LongTermExtreme& l, const py::object& q) {
            return elementwise(q, [&](double v) { return l.ppf(v); });
          },
          py::arg("q"));

  mod.def(
      "environmental_contour",
      [](const Array& hm0, const Array& te, const std::string& method, double return_period,
         double sea_state_duration, std::size_t points, std::size_t bin_size) {
        stats::ContourOptions o;
        o.method = stats::parse_contour_method(method);
        o.return_period_years = return_period;
        o.sea_state_s = sea_state_duration;
        o.points = points;
        o.bin_size = bin_size;
        const auto h = vec(hm0, "hm0"), t = vec(te, "te");
        stats::Contour c;
        {
          py::gil_scoped_release release;
          c = stats::environmental_contour(h, t, o);
        }
        py::dict d;
        d["method"] = std::string(stats::contour_method_name(c.method));
        d["hm0_m"] = out(c.hm0_m);
        d["te_s"] = out(c.te_s);
        d["parameters"] = params(c.parameters);
        return d;
      },
      py::arg("hm0"), py::arg("te"), py::arg("method") = "pca", py::arg("return_period") = 100.0,
      py::arg("sea_state_duration") = 3600.0, py::arg("points") = 1000, py::arg("bin_size") = 250);
  mod.def(
      "sample_contour",
      [](const Array& hm0, const Array& te, std::size_t n) {
        stats::Contour c;
        c.hm0_m = vec(hm0, "hm0_m");
        c.te_s = vec(te, "te_s");
        const auto s = stats::sample_contour(c, n);
        std::vector<double> h, t;
        for (const auto& p : s) {
          h.push_back(p.hm0_m);
          t.push_back(p.te_s);
        }
        return py::make_tuple(out(h), out(t));
      },
      py::arg("hm0_m"), py::arg("te_s"), py::arg("n"));
  mod.def(
      "global_peaks",
      [](const Array& t, const Array& x) {
        std::vector<double> tp;
        const auto p = stats::global_peaks(vec(t, "t"), vec(x, "x"), &tp);
        return py::make_tuple(out(tp), out(p));
      },
      py::arg("t"), py::arg("x"));
  mod.def(
      "short_term_extreme",
      [](const Array& t, const Array& x, const std::string& method, double t_st, double block,
         const std::optional<double>& threshold) {
        const auto tt = vec(t, "t"), xx = vec(x, "x");
        const auto m = stats::parse_extreme_method(method);
        py::gil_scoped_release release;
        return stats::short_term_extreme(
            tt, xx, m, t_st, block, threshold.value_or(std::numeric_limits<double>::quiet_NaN()));
      },
      py::arg("t"), py::arg("x"), py::arg("method"), py::arg("t_short_term"),
      py::arg("block") = 0.0, py::arg("threshold") = py::none());
  mod.def(
      "long_term_extreme",
      [](const std::vector<stats::ExtremeDistribution>& parts, const Array& w) {
        return stats::long_term_extreme(parts, vec(w, "weights"));
      },
      py::arg("distributions"), py::arg("weights"));
  mod.def(
      "automatic_threshold",
      [](const Array& peaks, double sampling_rate, std::tuple<double, double, double> range,
         std::size_t max_refinement) {
        const auto p = vec(peaks, "peaks");
        const stats::ThresholdRange r{std::get<0>(range), std::get<1>(range), std::get<2>(range)};
        py::gil_scoped_release release;
        const auto a = stats::automatic_threshold(p, sampling_rate, r, max_refinement);
        return std::make_tuple(a.threshold, a.threshold_unit);
      },
      py::arg("peaks"), py::arg("sampling_rate"),
      py::arg("initial_threshold_range") = std::make_tuple(0.990, 0.995, 0.001),
      py::arg("max_refinement") = 5);
  mod.def(
      "rainflow",
      [](const Array& x, const std::string& residue, std::size_t load_classes) {
        stats::RainflowOptions o;
        if (residue == "repeat") {
          o.residue = stats::Residue::repeat;
        } else if (residue == "half") {
          o.residue = stats::Residue::half;
        } else {
          throw ConfigError(SourceLocation{"residue"}, "",
                            "unknown residue treatment '" + residue + "': expected repeat or half");
        }
        o.load_classes = load_classes;
        const auto c = stats::rainflow(vec(x, "x"), o);
        std::vector<double> r, mn, n;
        for (const auto& cy : c) {
          r.push_back(cy.range);
          mn.push_back(cy.mean);
          n.push_back(cy.count);
        }
        py::dict d;
        d["range"] = out(r);
        d["mean"] = out(mn);
        d["count"] = out(n);
        return d;
      },
      py::arg("x"), py::arg("residue") = "repeat", py::arg("load_classes") = 0);
  mod.def(
      "damage_equivalent_load",
      [](const Array& x, double m, std::size_t bins, double data_length, double f_eq) {
        return stats::damage_equivalent_load(vec(x, "x"), m, bins, data_length, f_eq);
      },
      py::arg("x"), py::arg("m"), py::arg("bins") = 100, py::arg("data_length") = 600.0,
      py::arg("equivalent_frequency") = 1.0);
  mod.def(
      "miner_damage",
      [](const Array& range, const Array& count, double m, double k) {
        const auto r = vec(range, "range"), n = vec(count, "count");
        if (r.size() != n.size()) {
          throw ConfigError(SourceLocation{"miner_damage"}, "", "range and count differ in length");
        }
        std::vector<stats::Cycle> c;
        for (std::size_t i = 0; i < r.size(); ++i) c.push_back({r[i], 0.0, n[i]});
        return stats::miner_damage(c, m, k);
      },
      py::arg("range"), py::arg("count"), py::arg("m"), py::arg("k"));
}

}  // namespace wavebuoy::python

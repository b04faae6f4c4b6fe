#include "motioncue/tools/omct_report.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <stdexcept>

#include "motioncue/tools/gnuplot.hpp"

namespace motioncue {

namespace fs = std::filesystem;

namespace {

constexpr double kRad2Deg = 180.0 / M_PI;

double wrap180(double deg) {
  double d = std::fmod(deg + 180.0, 360.0);
  if (d <= 0.0) d += 360.0;
  return d - 180.0;
}

// The dense grid of the model curves: 0.08 to 20 rad/s, 40 points per decade, plus the
// twelve OMCT frequencies.
std::vector<double> model_grid() {
  std::vector<double> w;
  for (int i = 0; i <= 96; ++i) w.push_back(0.08 * std::pow(10.0, i / 40.0));
  for (int k = 0; k < kOmctFrequencies; ++k) w.push_back(omct_frequency(k));
  std::sort(w.begin(), w.end());
  return w;
}

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream f(file);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + file.string());
}

// What a simulator moving 1:1 with the vehicle would give (the vehicle's own response at
// the head), as a constant gain, or 0 where it is zero.
double vehicle_gain(const OmctTest& t, const OmctOptions& o, double g) {
  if (t.input == t.output) return 1.0;
  if (is_rotation(t.input) && !is_rotation(t.output) && o.rotation_tilts_gravity) return g;  // |f| = g sin(angle)
  return 0.0;
}

std::string unit_of(OmctAxis a) { return is_rotation(a) ? "rad" : "m/s²"; }

}  // namespace

double omct_phase_near(std::complex<double> measured, double reference_deg) {
  return reference_deg + wrap180(std::arg(measured) * kRad2Deg - reference_deg);
}

double omct_model_phase(const OmctLinearModel& model, const OmctTest& test, double omega,
                        const OmctOptions& options) {
  // Unwrap along a fine grid from the lowest OMCT frequency (or from ω if lower).
  const double w0 = std::min(omct_frequency(0), omega);
  double phase = std::arg(model.response(test, w0, options)) * kRad2Deg;
  const int steps = std::max(1, int(std::ceil(std::log10(omega / w0) * 400.0)));
  for (int i = 1; i <= steps; ++i) {
    const double w = w0 * std::pow(omega / w0, double(i) / steps);
    phase = omct_phase_near(model.response(test, w, options), phase);
  }
  return phase;
}

std::string write_omct_report(const std::vector<OmctPoint>& points, const EngineConfig& config,
                              const OmctOptions& options, const fs::path& out_dir, bool figures) {
  fs::create_directories(out_dir);
  const fs::path tmp = out_dir / (".motioncue-partial-omct-" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  struct Cleanup {
    fs::path p;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(p, ec);
    }
  } cleanup{tmp};

  const EngineConfig c = omct_engine_config(config);
  const OmctLinearModel linear(c);
  const double g = c.washout.gravity;
  // Tests in the order of `points`.
  std::vector<const OmctTest*> tests;
  for (const OmctPoint& p : points)
    if (std::find(tests.begin(), tests.end(), p.test) == tests.end()) tests.push_back(p.test);

  // The model curves, unwrapped along the grid; their phase at each OMCT frequency anchors
  // the measured phases.
  const std::vector<double> grid = model_grid();
  std::map<const OmctTest*, std::map<double, double>> model_phase;
  std::string model = "test,frequency_radps,gain,phase_deg\n";
  for (const OmctTest* t : tests) {
    double phase = 0.0;
    for (std::size_t i = 0; i < grid.size(); ++i) {
      const std::complex<double> H = linear.response(*t, grid[i], options);
      phase = i == 0 ? omct_model_phase(linear, *t, grid[i], options) : omct_phase_near(H, phase);
      model_phase[t][grid[i]] = phase;
      model += std::string(t->name) + "," + num(grid[i]) + "," + num(std::abs(H)) + "," + num(phase) + "\n";
    }
  }
  write_text(tmp / "omct_model.csv", model);

  std::string csv = "test,input,output,chain,frequency_radps,amplitude,gain,phase_deg,limit_touched\n";
  for (const OmctTest* t : tests)
    for (int chain = 0; chain < 2; ++chain) {
      for (const OmctPoint& p : points) {
        if (p.test != t || (chain == 1 && !p.has_whole)) continue;
        const std::complex<double> H = chain == 0 ? p.cueing : p.whole;
        const double ref = model_phase[t][p.omega];
        csv += std::string(t->name) + "," + omct_input_name(t->input) + "," + omct_output_name(t->output) + "," +
               (chain == 0 ? "cueing" : "whole") + "," + num(p.omega) + "," + num(p.amplitude) + "," +
               num(std::abs(H)) + "," + num(omct_phase_near(H, ref)) + "," +
               omct_limit_names(chain == 0 ? p.cueing_limits : p.whole_limits) + "\n";
      }
    }
  write_text(tmp / "omct.csv", csv);

  std::string err;
  if (figures) {
    std::string gp =
        "set datafile separator ','\nset grid\nset logscale x\nset xrange [0.08:20]\n"
        "set key outside right top\nset offsets 0, 0, graph 0.08, graph 0.08\nset terminal pngcairo size 1200,900 font 'Sans,11' noenhanced\nset lmargin 12\nset rmargin 34\n";
    for (const OmctTest* t : tests) {
      const std::string name = t->name;
      std::string data = "# frequency_radps,cueing_gain,cueing_phase_deg,whole_gain,whole_phase_deg,limited\n";
      std::string limited;
      for (const OmctPoint& p : points) {
        if (p.test != t) continue;
        const double ref = model_phase[t][p.omega];
        data += num(p.omega) + "," + num(std::abs(p.cueing)) + "," + num(omct_phase_near(p.cueing, ref)) + "," +
                (p.has_whole ? num(std::abs(p.whole)) + "," + num(omct_phase_near(p.whole, ref)) : std::string("NaN,NaN")) +
                "," + ((p.whole_limits != kOmctNone) ? "1" : "0") + "\n";
        if (p.whole_limits != kOmctNone)
          limited += (limited.empty() ? "" : ", ") + num(p.omega) + " (" + omct_limit_names(p.whole_limits) + ")";
      }
      write_text(tmp / ("omct_plot_" + name + ".csv"), data);
      std::string mdl;
      for (double w : grid) {
        const std::complex<double> H = linear.response(*t, w, options);
        mdl += num(w) + "," + num(std::abs(H)) + "," + num(model_phase[t][w]) + "\n";
      }
      write_text(tmp / ("omct_model_" + name + ".csv"), mdl);
      const std::string units = "[" + (is_rotation(t->output) ? std::string("rad") : std::string("m/s²")) + " per " +
                                unit_of(t->input) + "]";
      const double vg = vehicle_gain(*t, options, g);
      gp += "set output 'omct_" + name + ".png'\nset multiplot layout 2,1 title " +
            report::gp_quote("OMCT " + name + ": " + omct_input_name(t->input) + " -> " + omct_output_name(t->output) +
                             (limited.empty() ? std::string(" (no limit touched)") : " — limits touched at " + limited + " rad/s")) +
            "\n";
      gp += "set title 'Gain'\nset ylabel " + report::gp_quote("gain " + units) + "\nset logscale y\nset format y '%g'\n";
      gp += "plot 'omct_model_" + name + ".csv' using 1:2 with lines lw 2 lc rgb 'gray40' title 'linear model (exact discrete)', \\\n"
            "     'omct_plot_" + name + ".csv' using 1:2 with points pt 7 ps 1.3 lc 1 title 'cueing (commanded)', \\\n"
            "     'omct_plot_" + name + ".csv' using 1:4 with linespoints pt 5 ps 1.0 lw 1 lc 2 title 'whole (actual, plant)'";
      if (vg > 0.0) gp += ", \\\n     " + num(vg) + " with lines dt 2 lc rgb 'black' title 'vehicle (1:1)'";
      gp += "\n";
      gp += "set title 'Phase'\nset ylabel 'phase [deg]'\nunset logscale y\nset xlabel 'frequency [rad/s]'\n";
      gp += "plot 'omct_model_" + name + ".csv' using 1:3 with lines lw 2 lc rgb 'gray40' title 'linear model (exact discrete)', \\\n"
            "     'omct_plot_" + name + ".csv' using 1:3 with points pt 7 ps 1.3 lc 1 title 'cueing (commanded)', \\\n"
            "     'omct_plot_" + name + ".csv' using 1:5 with linespoints pt 5 ps 1.0 lw 1 lc 2 title 'whole (actual, plant)'\n";
      gp += "unset xlabel\nunset multiplot\n";
    }
    err = report::run_gnuplot(tmp / "omct.gp", gp);
    for (const OmctTest* t : tests) {
      fs::remove(tmp / ("omct_plot_" + std::string(t->name) + ".csv"));
      fs::remove(tmp / ("omct_model_" + std::string(t->name) + ".csv"));
    }
  }
  for (const auto& e : fs::directory_iterator(tmp)) {
    const fs::path dst = out_dir / e.path().filename();
    fs::remove_all(dst);
    fs::rename(e.path(), dst);
  }
  return err;
}

}  // namespace motioncue

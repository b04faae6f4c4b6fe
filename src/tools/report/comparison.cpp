#include "motioncue/tools/comparison.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "motioncue/tools/gnuplot.hpp"

namespace motioncue::report {

namespace fs = std::filesystem;

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// The false-cue time summed over the six perceived axes, s.
double false_cue_time_s(const PerceptionScores& p) {
  double t = 0.0;
  for (const auto& a : p.axes) t += a.false_cue_time;
  return t;
}

// The largest peak perceived angular-rate error of ω_x, ω_y, ω_z, rad/s.
double peak_rate_error_radps(const PerceptionScores& p) {
  double m = 0.0;
  for (int k = 3; k < kPerceptionAxes; ++k) m = std::max(m, p.axes[std::size_t(k)].peak_error);
  return m;
}

std::string num(double x, const char* f) {
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

// The labels in the order they first appear.
std::vector<std::string> labels(const std::vector<ComparisonRun>& runs, std::string ComparisonRun::*field) {
  std::vector<std::string> out;
  for (const auto& r : runs)
    if (std::find(out.begin(), out.end(), r.*field) == out.end()) out.push_back(r.*field);
  return out;
}

const ComparisonRun* find(const std::vector<ComparisonRun>& runs, const std::string& config, const std::string& drive) {
  for (const auto& r : runs)
    if (r.config == config && r.drive == drive) return &r;
  return nullptr;
}

double peak_stroke(const ReplaySummary& s) { return s.peak_stroke_use.maxCoeff(); }

void write_text(const fs::path& file, const std::string& text) {
  fs::path tmp = file;
  tmp += ".tmp";
  {
    std::ofstream f(tmp);
    f << text;
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, file);
}

}  // namespace

std::string comparison_markdown(const std::vector<ComparisonRun>& runs) {
  const auto configs = labels(runs, &ComparisonRun::config), drives = labels(runs, &ComparisonRun::drive);
  std::string t = "# Comparison: " + std::to_string(configs.size()) + " configuration(s) on " +
                  std::to_string(drives.size()) + " drive(s)\n\n";
  t += "Each run's report is in CONFIGURATION/DRIVE/ (summary.json, the figures). The error index is "
       "√(mean over the six perceived axes of (RMS error / threshold)²), dimensionless, lower is better "
       "(docs/evaluation.md); false cues are summed over the six axes; the peak perceived angular-rate "
       "error is the worst of ω_x, ω_y, ω_z; peak stroke use is the largest excursion of a leg's command "
       "from neutral as a fraction of the stroke on that side (1: a stroke end).\n\n";
  t += "| drive | configuration | error index | false-cue time (s) | peak perceived ω error (°/s) | peak stroke use | "
       "guard active (s) | max leg force (N) |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& d : drives)
    for (const auto& c : configs) {
      const ComparisonRun* r = find(runs, c, d);
      if (!r) continue;
      t += "| " + d + " | " + c + " | ";
      if (!r->summary) {
        t += "failed (its error is above) | | | | | |\n";
        continue;
      }
      const ReplaySummary& s = *r->summary;
      t += num(s.perception.error_index, "%.3f") + " | " + num(false_cue_time_s(s.perception), "%.2f") + " | " +
           num(peak_rate_error_radps(s.perception) * kRadToDeg, "%.2f") + " | " + num(peak_stroke(s), "%.4f") + " | " +
           num(s.guard_active_s, "%.3f") + " | " + num(s.max_leg_force_N, "%.0f") + " |\n";
    }
  t += "\n| configuration | mean error index over the " + std::to_string(drives.size()) + " drive(s) |\n|---|---|\n";
  for (const auto& c : configs) {
    double sum = 0.0;
    int n = 0;
    bool all = true;
    for (const auto& d : drives) {
      const ComparisonRun* r = find(runs, c, d);
      if (!r || !r->summary) {
        all = false;
        continue;
      }
      sum += r->summary->perception.error_index;
      ++n;
    }
    t += "| " + c + " | " + (all && n > 0 ? num(sum / n, "%.3f") : std::string("– (a run failed or is missing)")) + " |\n";
  }
  return t;
}

std::string write_comparison(const fs::path& dir, const std::vector<ComparisonRun>& runs, bool figures) {
  fs::create_directories(dir);
  write_text(dir / "comparison.md", comparison_markdown(runs));
  std::error_code ec;
  if (!figures) {
    fs::remove(dir / "comparison.png", ec);
    return {};
  }
  const auto configs = labels(runs, &ComparisonRun::config), drives = labels(runs, &ComparisonRun::drive);
  // comparison.dat: a row per drive; the error index per configuration, then the false-cue
  // time per configuration (NaN: the run failed, no bar).
  std::string dat = "# drive";
  for (const auto& c : configs) dat += " " + gp_quote("error index: " + c);
  for (const auto& c : configs) dat += " " + gp_quote("false-cue time s: " + c);
  dat += "\n";
  for (const auto& d : drives) {
    dat += gp_quote(d);
    for (int panel = 0; panel < 2; ++panel)
      for (const auto& c : configs) {
        const ComparisonRun* r = find(runs, c, d);
        const double v = !r || !r->summary ? NAN
                         : panel == 0       ? r->summary->perception.error_index
                                            : false_cue_time_s(r->summary->perception);
        dat += std::isfinite(v) ? " " + num(v, "%.6g") : std::string(" NaN");
      }
    dat += "\n";
  }
  write_text(dir / "comparison.dat", dat);
  const int width = std::clamp(300 + int(drives.size() * configs.size()) * 60, 900, 2400);
  std::string gp = "# motioncue replay: the comparison's figure (gnuplot comparison.gp redraws it)\n";
  gp += "set terminal pngcairo size " + std::to_string(width) + ",520 font ',10'\n";
  gp += "set output 'comparison.tmp.png'\nset datafile missing 'NaN'\n";
  gp += "set style data histograms\nset style histogram clustered gap 1\nset style fill solid 0.85 border -1\n";
  gp += "set boxwidth 0.9\nset yrange [0:*]\nset offsets 0, 0, graph 0.2, 0\nset grid ytics\nset xtics noenhanced rotate by -20\n";
  gp += "set key noenhanced top left\nset multiplot layout 1,2 title " +
        gp_quote("perception on the simulator against the vehicle, per drive (lower is better)") + "\n";
  for (int panel = 0; panel < 2; ++panel) {
    gp += panel == 0 ? "set title 'error index'\nset ylabel 'error index (dimensionless)'\n"
                     : "set title 'false-cue time, all six axes'\nset ylabel 'false-cue time (s)'\n";
    gp += "plot ";
    for (std::size_t k = 0; k < configs.size(); ++k) {
      const std::size_t col = 2 + std::size_t(panel) * configs.size() + k;
      gp += (k ? ", '' " : "'comparison.dat' ") + std::string("using ") + std::to_string(col) +
            (k == 0 ? ":xtic(1)" : "") + " title " + gp_quote(configs[k]);
    }
    gp += "\n";
  }
  gp += "unset multiplot\n";
  const std::string err = run_gnuplot(dir / "comparison.gp", gp);
  if (!err.empty()) {
    fs::remove(dir / "comparison.tmp.png", ec);
    return err;
  }
  fs::rename(dir / "comparison.tmp.png", dir / "comparison.png");
  return {};
}

}  // namespace motioncue::report

#pragma once
/// \file
/// The OMCT report (docs/evaluation.md): DIR/omct.csv (one row per test, chain and
/// frequency), DIR/omct_model.csv (the exact discrete response of the configured linear
/// cueing filters, omct_linear_response(), on a dense frequency grid) and a Bode plot per
/// test, DIR/omct_<test>.png (gnuplot). Written to a private temporary folder and moved
/// into DIR only when everything succeeded. Offline; throws on I/O errors.
///
/// omct.csv columns: test, input, output, chain (cueing | whole), frequency_radps,
/// amplitude (input amplitude, in the unit of `input`), gain (SI output unit per SI input
/// unit), phase_deg (unwrapped: on the branch nearest the linear model's phase, so that it
/// is continuous along frequency), limit_touched (omct_limit_names()).

#include <filesystem>
#include <string>
#include <vector>

#include "motioncue/config/engine_config.hpp"
#include "motioncue/cueing/classical_washout.hpp"
#include "motioncue/tools/omct.hpp"

namespace motioncue {

/// Phase in degrees of `measured`, on the 360° branch nearest `reference_deg`.
double omct_phase_near(std::complex<double> measured, double reference_deg);

/// The linear model's phase (deg) at ω, unwrapped continuously from the lowest OMCT
/// frequency up (starting in (−180°, 180°]).
double omct_model_phase(const OmctLinearModel& model, const OmctTest& test, double omega,
                        const OmctOptions& options);

/// Writes the report of `points` (from run_omct with `config` and `options`) into `out_dir`.
/// Returns an empty string, or why the figures could not be drawn (the CSV files are
/// written either way).
std::string write_omct_report(const std::vector<OmctPoint>& points, const EngineConfig& config,
                              const OmctOptions& options, const std::filesystem::path& out_dir, bool figures);

}  // namespace motioncue

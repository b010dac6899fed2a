// airtube-model-compare: the seed paper's Fig. 2 check as CSV files.
//
// Runs a tilt manoeuvre through the linear and the nonlinear model and writes
//   <out>/trajectory.csv  one manoeuvre, both models, sample by sample
//   <out>/sweep.csv       peak tilt against the worst position error, over a range of peaks
// tools/compare-models runs this and plots both with tools/plot_model_comparison.py.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "airtube/cli/command_line.hpp"
#include "airtube/firmware/units.hpp"
#include "airtube/sim/model_comparison.hpp"

namespace {

using airtube::sim::ComparisonSample;

void writeTrajectory(const std::filesystem::path& path,
                     const std::vector<ComparisonSample>& samples) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out << "time_s,lin_x_m,lin_y_m,lin_z_m,nl_x_m,nl_y_m,nl_z_m,lin_roll_deg,lin_pitch_deg,"
         "nl_roll_deg,nl_pitch_deg,f1_n,f2_n,f3_n,f4_n,position_error_m,horizontal_error_m,"
         "vertical_error_m\n";
  const double r2d = airtube::kRadToDeg;
  for (const auto& s : samples) {
    out << s.time_s;
    for (int i = 0; i < 3; ++i) out << ',' << s.linear(i);
    for (int i = 0; i < 3; ++i) out << ',' << s.nonlinear(i);
    out << ',' << s.linear(6) * r2d << ',' << s.linear(7) * r2d << ',' << s.nonlinear(6) * r2d
        << ',' << s.nonlinear(7) * r2d;
    for (int i = 0; i < 4; ++i) out << ',' << s.forces_n(i);
    out << ',' << s.position_error_m << ',' << s.horizontal_error_m << ',' << s.vertical_error_m
        << '\n';
  }
}

}  // namespace

int main(int argc, char** argv) {
  airtube::cli::CommandLine app{
      "airtube-model-compare: the Fig. 2 check of the seed paper, the same inputs through the "
      "linear and the "
      "nonlinear quadcopter model, written as CSV."};
  std::string out_dir = "runs/model-compare";
  double peak_deg = 45.0;
  double duration_s = 10.0;
  double sweep_max_deg = 60.0;
  std::string discretization = "zoh";
  bool point_mass_inertia = false;
  app.add_option("--out", out_dir, "output folder")->capture_default_str();
  app.add_option("--peak-deg", peak_deg, "peak pitch of the plotted manoeuvre (deg)")
      ->check(airtube::cli::Range(0.0, 80.0))
      ->capture_default_str();
  app.add_option("--duration-s", duration_s, "manoeuvre duration (s)")
      ->check(airtube::cli::Range(1.0, 600.0))
      ->capture_default_str();
  app.add_option("--sweep-max-deg", sweep_max_deg, "largest peak of the sweep (deg)")
      ->check(airtube::cli::Range(5.0, 80.0))
      ->capture_default_str();
  app.add_option("--discretization", discretization, "linear model discretisation")
      ->check(airtube::cli::IsMember({"zoh", "euler"}))
      ->capture_default_str();
  app.add_flag("--point-mass-inertia", point_mass_inertia,
               "use J = 900/1800 kg m^2 (motor point masses) instead of Table 1");
  if (const auto exit_code = app.parse(argc, argv)) return *exit_code;

  try {
    const auto params = airtube::sim::Params::withInertia(
        point_mass_inertia ? airtube::model::InertiaSet::kMotorPointMasses
                           : airtube::model::InertiaSet::kTable1);
    airtube::sim::TiltManoeuvre m;
    m.peak_pitch_deg = peak_deg;
    m.duration_s = duration_s;
    m.discretization = discretization == "zoh" ? airtube::model::Discretization::kZeroOrderHold
                                               : airtube::model::Discretization::kForwardEuler;
    std::filesystem::create_directories(out_dir);
    const auto samples = airtube::sim::compareModels(params, m);
    writeTrajectory(std::filesystem::path(out_dir) / "trajectory.csv", samples);

    const auto sweep_path = std::filesystem::path(out_dir) / "sweep.csv";
    std::ofstream sweep(sweep_path);
    if (!sweep) throw std::runtime_error("cannot write " + sweep_path.string());
    sweep << "peak_pitch_deg,max_tilt_deg,max_position_error_m,max_horizontal_error_m,"
             "max_vertical_error_m,displacement_m,relative_error,relative_horizontal_error\n";
    std::cout
        << "peak_deg  max_error_m  horizontal_m  vertical_m  displacement_m  rel_horizontal\n";
    for (double peak = 5.0; peak <= sweep_max_deg + 1e-9; peak += 5.0) {
      m.peak_pitch_deg = peak;
      const auto s = airtube::sim::summarize(m, airtube::sim::compareModels(params, m));
      sweep << s.peak_pitch_deg << ',' << s.max_tilt_deg << ',' << s.max_position_error_m << ','
            << s.max_horizontal_error_m << ',' << s.max_vertical_error_m << ',' << s.displacement_m
            << ',' << s.relative_error << ',' << s.relative_horizontal_error << '\n';
      std::printf("%8.1f  %11.3f  %12.3f  %10.3f  %14.1f  %14.4f\n", peak, s.max_position_error_m,
                  s.max_horizontal_error_m, s.max_vertical_error_m, s.displacement_m,
                  s.relative_horizontal_error);
    }
    std::cout << "wrote " << out_dir << "/trajectory.csv and " << sweep_path.string() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "airtube-model-compare: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

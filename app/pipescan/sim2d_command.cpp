// pipescan sim2d: the paper's 2-D centring experiment, the paper's estimator against ours, with the
// convergence and variance-versus-angle figures as PNG.
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "headless_gui.h"
#include "pipescan/core/centre/sim2d.h"
#include "pipescan/io/io_error.h"
#include "pipescan/viz/plot.h"
#include "pipescan/viz/png_file.h"

namespace pipescan::app {
namespace {

using nlohmann::json;

const QColor kPaperColour(214, 39, 40);
const QColor kOursColour(31, 119, 180);

json estimator_json(const core::Sim2dEstimatorResult& r) {
  return {{"mean_steps", r.mean_steps_to_converge},
          {"median_steps", r.median_steps_to_converge},
          {"max_steps", r.max_steps_to_converge},
          {"runs_converged", r.runs_converged},
          {"steady_state_m", r.mean_steady_state_error_m},
          {"steady_state_rms_m", r.rms_steady_state_error_m},
          {"final_sweep_error_m", r.mean_final_sweep_error_m},
          {"wall_contacts", r.wall_contacts}};
}

viz::Plot convergence_plot(const core::Sim2dResult& r) {
  viz::PlotOptions o;
  o.title = "Distance to the pipe centre, mean of " + std::to_string(r.options.runs) +
            " runs (r = " + QString::number(r.options.radius_m, 'g', 3).toStdString() + " m)";
  o.x_label = "update step (one Ping360 ping)";
  o.y_label = "distance to centre (m)";
  o.y_min = 0.0;
  viz::Plot plot(o);
  auto add = [&](const core::Sim2dEstimatorResult& e, QColor colour) {
    viz::PlotSeries s;
    s.name = e.name + " (mean)";
    s.colour = colour;
    s.width_px = 2.5;
    for (std::size_t k = 0; k < e.mean_distance_m.size(); ++k) {
      s.x.push_back(static_cast<double>(k));
      s.y.push_back(e.mean_distance_m[k]);
    }
    plot.add_series(s);
    if (!e.traces.empty()) {
      viz::PlotSeries t;
      t.name = e.name + " (run 1)";
      t.colour = colour.lighter(150);
      t.width_px = 1.0;
      for (std::size_t k = 0; k < e.traces[0].distance_m.size(); ++k) {
        t.x.push_back(static_cast<double>(k));
        t.y.push_back(e.traces[0].distance_m[k]);
      }
      plot.add_series(t);
    }
  };
  add(r.paper, kPaperColour);
  add(r.ours, kOursColour);
  plot.add_hline(r.options.converge_radius_m, QColor(90, 90, 90), "converged (0.05 m)");
  return plot;
}

viz::Plot variance_plot(const core::Sim2dResult& r) {
  viz::PlotOptions o;
  o.title = "Measurement variance against beam separation";
  o.x_label = "beam separation theta (deg)";
  o.y_label = "variance (m^2)";
  o.x_min = 0.0;
  o.x_max = 360.0;
  o.y_min = 0.0;
  viz::Plot plot(o);
  viz::PlotSeries paper{"paper sigma^2(theta)", {}, {}, kPaperColour};
  viz::PlotSeries ours_x{"ours sigma_x^2", {}, {}, kOursColour};
  viz::PlotSeries ours_z{"ours sigma_z^2", {}, {}, QColor(44, 160, 44)};
  for (const auto& v : r.variance_curve) {
    paper.x.push_back(v.theta_deg);
    paper.y.push_back(v.paper_variance_m2);
    ours_x.x.push_back(v.theta_deg);
    ours_x.y.push_back(v.ours_variance_x_m2);
    ours_z.x.push_back(v.theta_deg);
    ours_z.y.push_back(v.ours_variance_z_m2);
  }
  plot.add_series(paper);
  plot.add_series(ours_x);
  plot.add_series(ours_z);
  return plot;
}

}  // namespace

Command add_sim2d_command(CLI::App& app) {
  struct Args {
    double radius_m = 0.23;
    int runs = 100;
    int sweeps = 3;
    std::uint64_t seed = 2026;
    double noise_m = 0.04;
    std::string out_dir;
    bool json_out = false;
    bool no_odometry = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cli = app.add_subcommand(
      "sim2d",
      "The paper's 2-D experiment: a point robot in a circle, one downward ray and one ray swept in 9 deg "
      "steps,\n"
      "uniform noise on the intersection coordinates, runs from random starts, three sweeps each, moved by "
      "the\n"
      "confidence-weighted controller. Reports mean steps to come within 0.05 m of the centre and the\n"
      "steady-state error for the paper's estimator and ours; writes convergence.png and variance.png.");
  cli->add_option("--radius", args->radius_m, "Circle radius (m); the paper's pipe is 0.23 m")
      ->capture_default_str();
  cli->add_option("--runs", args->runs, "Runs from random starts")->capture_default_str();
  cli->add_option("--sweeps", args->sweeps, "Sweeps per run")->capture_default_str();
  cli->add_option("--noise", args->noise_m, "Half-width of the uniform coordinate noise (m)")
      ->capture_default_str();
  cli->add_option("--seed", args->seed, "Random seed")->capture_default_str();
  cli->add_option("--out", args->out_dir, "Folder for convergence.png and variance.png (none if absent)");
  cli->add_flag("--json", args->json_out, "Print the figures as JSON");
  cli->add_flag("--no-odometry", args->no_odometry, "Give ours depth only (no lateral dead reckoning)");
  auto run = [args]() {
    core::Sim2dOptions o = core::default_sim2d_options(args->radius_m);
    o.runs = args->runs;
    o.sweeps = args->sweeps;
    o.seed = args->seed;
    o.noise_half_width_m = args->noise_m;
    o.ours_lateral_odometry = !args->no_odometry;
    if (auto errors = core::validate(o); !errors.empty()) {
      for (const auto& e : errors) std::cerr << "pipescan sim2d: " << e << "\n";
      return 2;
    }
    const core::Sim2dResult r = core::run_sim2d(o);
    if (!args->out_dir.empty()) {
      const auto gui = make_headless_gui();
      std::filesystem::create_directories(args->out_dir);
      for (const auto& [name, plot] :
           {std::pair{"convergence.png", convergence_plot(r)}, std::pair{"variance.png", variance_plot(r)}}) {
        const auto path = std::filesystem::path(args->out_dir) / name;
        if (auto ok = viz::write_png(plot.render(), path); !ok) {
          std::cerr << "pipescan sim2d: " << io::to_string(ok.error()) << "\n";
          return 1;
        }
      }
    }
    if (args->json_out) {
      json j{{"paper", estimator_json(r.paper)},
             {"ours", estimator_json(r.ours)},
             {"settings",
              {{"radius_m", o.radius_m},
               {"runs", o.runs},
               {"sweeps", o.sweeps},
               {"step_deg", o.step_deg},
               {"noise_half_width_m", o.noise_half_width_m},
               {"seed", o.seed},
               {"steps_per_run", r.steps_per_run},
               {"converge_radius_m", o.converge_radius_m},
               {"ours_lateral_odometry", o.ours_lateral_odometry},
               {"odometry_noise_fraction", o.odometry_noise_fraction}}}};
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << "sim2d r = " << o.radius_m << " m, " << o.runs << " runs x " << o.sweeps
                << " sweeps, noise +-" << o.noise_half_width_m << " m\n";
      for (const auto* e : {&r.paper, &r.ours}) {
        std::cout << "  " << e->name << ": " << e->mean_steps_to_converge << " steps to 0.05 m (median "
                  << e->median_steps_to_converge << ", " << e->runs_converged << "/" << e->runs
                  << " converged), steady-state error " << e->mean_steady_state_error_m << " m\n";
      }
    }
    return 0;
  };
  return {cli, run};
}

}  // namespace pipescan::app

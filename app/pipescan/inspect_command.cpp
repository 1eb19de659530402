// pipescan inspect LOG|SESSION --out DIR: cross-sections, metrics, defects and the wall as PLY.
#include <iostream>
#include <map>

#include "cli_checks.h"
#include "commands.h"
#include "input_spool.h"
#include "inspection_cli.h"
#include "pipescan/io/output/folder_lock.h"
#include "pipescan/io/session/session_folder.h"
#include "session_inputs.h"
#include "pipescan/pipeline/output_folder.h"
#include "pipescan/reports/inspection_analysis.h"
#include "pipescan/reports/inspection_files.h"

namespace pipescan::app {

Command add_inspect_command(CLI::App& app) {
  struct Args {
    std::vector<std::string> inputs;
    std::string out;
    bool ascii = false;
    InspectionArgs inspection;
    SpoolLimits spool;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cli = app.add_subcommand(
      "inspect",
      "Cross-sections along the pipe, their metrics (diameters, ovality, out-of-roundness, deflection,\n"
      "area loss), the defects (constrictions, elliptical deformations, inward bulges, in NASSCO PACP\n"
      "terms) and the wall as PLY. Writes sections.csv, defects.csv, defects.json, summary.json,\n"
      "cloud.ply and mesh.ply into --out.\n"
      "Inputs: Ping Viewer logs (a Ping360 log and optionally a Ping1D log) or one session folder.");
  cli->add_option("inputs", args->inputs, "Ping Viewer logs, or a session folder")
      ->required()
      ->check(log_input());
  cli->add_option("--out", args->out, "Folder for the outputs")->required();
  cli->add_flag("--ply-ascii", args->ascii, "Write ASCII PLY (default binary)");
  add_inspection_options(*cli, args->inspection);
  add_spool_options(*cli, args->spool);
  auto run = [args]() {
    const std::string who = "pipescan inspect: ";
    const std::vector<std::string> original = args->inputs;  // names for messages, before the spool
    InputSpool spool(args->spool);
    if (!spool.take_all(args->inputs, who)) return 1;
    auto options = inspection_options(args->inspection, "inspect");
    if (!options) return 2;
    const auto session = session_of_inputs(args->inputs, original, who);
    if (!session) return 1;
    pipeline::apply_session(*session, *options);
    auto folder_ok = pipeline::check_output_folder(args->out, *session, *options);
    auto lock = folder_ok ? io::FolderLock::acquire(args->out) : tl::unexpected(folder_ok.error());
    if (!lock) {
      std::cerr << who << io::to_string(lock.error()) << "\n";
      return 1;
    }
    reports::FigureDataOptions figures;
    figures.enabled = false;  // no figures here: no waterfall, no kept sweeps
    auto result = reports::analyse_inspection(*session, *options, figures);
    if (!result) {
      std::cerr << who << io::to_string(result.error()) << "\n";
      return 1;
    }
    result->id = session->ping360 ? session->ping360->stem().string() : "inspection";
    for (const auto& w : result->warnings) std::cerr << who << w << "\n";
    if (auto ok = reports::write_inspection_files(
            args->out, *result, args->ascii ? io::PlyEncoding::Ascii : io::PlyEncoding::Binary);
        !ok) {
      std::cerr << who << io::to_string(ok.error()) << "\n";
      return 1;
    }
    std::cout << "wrote " << args->out << ": " << result->sections.size() << " sections ("
              << result->reliable_sections().size() << " reliable), " << result->defects.size()
              << " defects, length " << result->length_m() << " m, base " << result->base.diameter_m
              << " m\n";
    if (const std::string nothing = result->measured_nothing(); !nothing.empty()) {
      std::cerr << who << "failed: " << nothing << "\n";  // the files stay, to show why
      return 1;
    }
    return 0;
  };
  return {cli, run};
}

}  // namespace pipescan::app

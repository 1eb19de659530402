// pipescan-view: review an inspection, label ground truth (docs/viewer.md).
#include <QApplication>
#include <QHashSeed>
#include <cstdlib>
#include <iostream>

#include "cli_main.h"
#include "document.h"
#include "label_panel.h"
#include "main_window.h"
#include "pipescan/viz/png_file.h"
#include "view_args.h"

namespace {

using pipescan::app::kExitFailure;
using pipescan::app::kExitUsage;
namespace view = pipescan::view;
constexpr int kWindowWidthPx = 1600, kWindowHeightPx = 1000;

int screenshot(view::MainWindow& window, view::Document& document, const view::ViewArgs& args) {
  const auto size = view::parse_size(args.size);
  if (!size) {
    std::cerr << "pipescan-view: --size " << args.size << ": not WxH\n";
    return kExitUsage;
  }
  if (args.view != "window" && !window.view(QString::fromStdString(args.view))) {
    std::cerr << "pipescan-view: --view " << args.view << ": no such view\n";
    return kExitUsage;
  }
  document.wait_until_ready();
  if (args.at_s) document.set_cursor(*args.at_s);
  const QImage image = window.render(QString::fromStdString(args.view), QSize(size->first, size->second));
  if (auto ok = pipescan::viz::write_png(image, args.screenshot); !ok) {
    std::cerr << "pipescan-view: " << pipescan::io::to_string(ok.error()) << "\n";
    return kExitFailure;
  }
  for (const QString& p : document.problems()) std::cerr << "pipescan-view: " << p.toStdString() << "\n";
  return document.result() ? 0 : kExitFailure;
}

int run(const view::ViewArgs& args, int& argc, char** argv) {
  const auto base = pipescan::app::inspection_options(args.inspection, "view");
  if (!base) return kExitUsage;
  std::string error;
  const auto labels = args.label_log.empty() ? std::nullopt : view::label_options(args, &error);
  if (!args.label_log.empty() && !labels) {
    std::cerr << "pipescan-view: " << error << "\n";
    return kExitUsage;
  }
  // A scripted screenshot needs no display.
  if (!args.screenshot.empty() && !std::getenv("DISPLAY") && !std::getenv("QT_QPA_PLATFORM"))
    setenv("QT_QPA_PLATFORM", "offscreen", 0);
  QHashSeed::setDeterministicGlobalSeed();
  QApplication app(argc, argv);
  view::Document document;
  view::MainWindow window(document, *base);
  const std::string first = !args.label_log.empty() ? args.label_log
                            : args.paths.empty()    ? ""
                                                    : args.paths.front();
  if (!first.empty() && !window.open_path(QString::fromStdString(first))) {
    for (const QString& p : document.problems()) std::cerr << "pipescan-view: " << p.toStdString() << "\n";
    if (!args.screenshot.empty() || labels) return kExitFailure;
  }
  if (labels) {
    QString why;
    if (!window.enter_labeling().start(args.labels_file, *labels, &why)) {
      std::cerr << "pipescan-view: " << why.toStdString() << "\n";
      return kExitFailure;
    }
  }
  if (!args.screenshot.empty()) return screenshot(window, document, args);
  window.show();
  window.arrange(QSize(kWindowWidthPx, kWindowHeightPx));
  return QApplication::exec();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli("pipescan-view: review Ping360 inspections (logs, session folders) and label ground truth");
  view::ViewArgs args;
  view::add_view_options(cli, args);
  return pipescan::app::cli_main(cli, argc, argv, "pipescan-view", [&] { return run(args, argc, argv); });
}

// pipescan sim2d run as a process: the JSON figures against the goals of issue 4, and the PNGs.
#include <gtest/gtest.h>

#include <QColor>
#include <QImage>
#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace {

std::string run(const std::string& args, int* status) {
  std::string out;
  FILE* pipe = popen((std::string(PIPESCAN_EXE) + " " + args + " 2>/dev/null").c_str(), "r");
  std::array<char, 4096> buffer{};
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) out.append(buffer.data(), n);
  *status = pclose(pipe);
  return out;
}

TEST(Sim2dCommand, MeetsThePapersFiguresAndOursGoalsAtTheDefaultRadius) {
  int status = 0;
  const auto j = nlohmann::json::parse(run("sim2d --json", &status));
  ASSERT_EQ(status, 0);
  // The paper: <= 10 steps to 0.05 m, <= 0.029 m steady state. Ours: <= 6 steps, <= 0.015 m.
  EXPECT_LE(j["paper"]["mean_steps"].get<double>(), 10.0);
  EXPECT_LE(j["paper"]["steady_state_m"].get<double>(), 0.029);
  EXPECT_LE(j["ours"]["mean_steps"].get<double>(), 6.0);
  EXPECT_LE(j["ours"]["steady_state_m"].get<double>(), 0.015);
  EXPECT_EQ(j["settings"]["runs"].get<int>(), 100);
  EXPECT_DOUBLE_EQ(j["settings"]["radius_m"].get<double>(), 0.23);
}

TEST(Sim2dCommand, WritesTheConvergenceAndVarianceFigures) {
  const auto dir = std::filesystem::temp_directory_path() / "pipescan_sim2d_test";
  std::filesystem::remove_all(dir);
  int status = 0;
  run("sim2d --runs 10 --out " + dir.string(), &status);
  ASSERT_EQ(status, 0);
  for (const char* name : {"convergence.png", "variance.png"}) {
    const QImage image(QString::fromStdString((dir / name).string()));
    ASSERT_FALSE(image.isNull()) << name;
    EXPECT_EQ(image.width(), 800);
    EXPECT_EQ(image.height(), 450);
    // Both estimators are drawn: the paper's red and ours' blue appear.
    int red = 0, blue = 0;
    for (int y = 0; y < image.height(); ++y) {
      for (int x = 0; x < image.width(); ++x) {
        const QColor c = image.pixelColor(x, y);
        red += c == QColor(214, 39, 40);
        blue += c == QColor(31, 119, 180);
      }
    }
    EXPECT_GT(red, 200) << name;
    EXPECT_GT(blue, 200) << name;
  }
}

TEST(Sim2dCommand, RejectsAnInvalidRadiusNamingTheField) {
  int status = 0;
  FILE* pipe = popen((std::string(PIPESCAN_EXE) + " sim2d --radius -1 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buffer{};
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) out.append(buffer.data(), n);
  status = pclose(pipe);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("radius_m"), std::string::npos) << out;
}

}  // namespace

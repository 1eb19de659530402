// SIGKILL during labeling: a child process labels in the app while reporting each label it made;
// killed at a random moment, it leaves a labels file that parses and holds every label it reported.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <random>

#include "label_panel.h"
#include "view_fixture.h"

namespace pipescan::view {
namespace {

constexpr int kLabelsBeforeKill = 12;

[[noreturn]] void label_until_killed(const std::filesystem::path& file, int report_fd) {
  auto w = test::open_window(test::kSim / "straight_clean");
  LabelPanel& panel = w->window.enter_labeling();
  QString error;
  pipeline::LabelSessionOptions o;
  o.labeler = "crash";
  if (!panel.start(file, o, &error)) _exit(3);
  for (int made = 1;; ++made) {
    panel.accept();
    QApplication::processEvents();
    if (write(report_fd, &made, sizeof made) != sizeof made) _exit(4);
  }
}

TEST(ViewLabelingCrash, ASigkillLeavesEveryReportedLabelInAnIntactFile) {
  const auto dir = std::filesystem::temp_directory_path() / "view_labeling_crash";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto file = dir / "labels.csv";
  std::mt19937 random(std::random_device{}());
  const int kill_after = kLabelsBeforeKill + static_cast<int>(random() % 20);
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    close(fds[0]);
    label_until_killed(file, fds[1]);
  }
  close(fds[1]);
  int reported = 0, value = 0;
  while (reported < kill_after && read(fds[0], &value, sizeof value) == sizeof value) reported = value;
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  close(fds[0]);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the child ended on its own: " << status;
  ASSERT_EQ(reported, kill_after);
  const auto rows = io::read_range_labels(file);
  ASSERT_TRUE(rows) << io::to_string(rows.error());
  EXPECT_GE(rows->size(), static_cast<std::size_t>(reported));  // one more may have landed before the kill
  EXPECT_LE(rows->size(), static_cast<std::size_t>(reported) + 1);
  for (std::size_t i = 0; i < rows->size(); ++i) EXPECT_EQ((*rows)[i].ping_index, i);
}

}  // namespace
}  // namespace pipescan::view

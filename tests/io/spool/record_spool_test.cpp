// RecordSpool: records spilled to an unnamed scratch file come back intact, in order and by index;
// nothing is left in the directory; without a usable directory they stay in memory.
#include "pipescan/io/spool/record_spool.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pipescan/io/io_error.h"

namespace pipescan::io {
namespace {

struct Rec {
  double t_s;
  float value;
  std::uint32_t flags;
};

Rec make(std::size_t i) {
  return {0.5 * static_cast<double>(i), static_cast<float>(i) * 0.25f, static_cast<std::uint32_t>(i * 7)};
}

// Points TMPDIR at a directory for the test's lifetime.
class ScopedTmpdir {
 public:
  explicit ScopedTmpdir(const std::filesystem::path& dir) {
    if (const char* old = std::getenv("TMPDIR")) old_ = old;
    ::setenv("TMPDIR", dir.c_str(), 1);
  }
  ~ScopedTmpdir() {
    if (old_)
      ::setenv("TMPDIR", old_->c_str(), 1);
    else
      ::unsetenv("TMPDIR");
  }

 private:
  std::optional<std::string> old_;
};

std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("pipescan-spool-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(RecordSpool, SpilledRecordsComeBackInOrderAndByIndexAndLeaveNoFile) {
  const auto dir = fresh_dir("spill");
  {
    ScopedTmpdir tmp(dir);
    Spool<Rec> spool(64);  // 4 records a chunk: most of them go to the file
    constexpr std::size_t kCount = 1003;
    for (std::size_t i = 0; i < kCount; ++i) spool.push_back(make(i));
    EXPECT_TRUE(spool.on_disk());
    EXPECT_EQ(spool.size(), kCount);
    EXPECT_TRUE(std::filesystem::is_empty(dir)) << "the scratch file is unlinked at once";
    std::size_t seen = 0;
    spool.for_each([&](const Rec& r) {
      const Rec want = make(seen++);
      EXPECT_EQ(r.t_s, want.t_s);
      EXPECT_EQ(r.value, want.value);
      EXPECT_EQ(r.flags, want.flags);
    });
    EXPECT_EQ(seen, kCount);
    for (const std::size_t i :
         {std::size_t{0}, std::size_t{3}, std::size_t{4}, std::size_t{517}, kCount - 1}) {
      EXPECT_EQ(spool[i].flags, make(i).flags) << i;
      EXPECT_EQ(spool[i].t_s, make(i).t_s) << i;
    }
    // A block read straddling the file and the in-memory tail (1000 records on the file, 3 after).
    std::vector<Rec> block(6);
    spool.read(kCount - 6, std::span<Rec>(block));
    for (std::size_t k = 0; k < block.size(); ++k) EXPECT_EQ(block[k].flags, make(kCount - 6 + k).flags) << k;
    EXPECT_THROW(spool.read(kCount - 5, std::span<Rec>(block)), std::out_of_range);  // one past the end
    Spool<Rec> moved = std::move(spool);
    EXPECT_EQ(moved.size(), kCount);
    EXPECT_EQ(moved[kCount - 2].flags, make(kCount - 2).flags);
  }
  std::filesystem::remove_all(dir);
}

TEST(RecordSpool, WithoutAUsableDirectoryTheRecordsStayInMemory) {
  const auto dir = fresh_dir("missing");
  std::filesystem::remove_all(dir);  // TMPDIR names a directory that does not exist
  ScopedTmpdir tmp(dir);
  Spool<Rec> spool(64);
  for (std::size_t i = 0; i < 100; ++i) spool.push_back(make(i));
  EXPECT_FALSE(spool.on_disk());
  ASSERT_EQ(spool.size(), 100u);
  std::size_t seen = 0;
  spool.for_each([&](const Rec& r) { EXPECT_EQ(r.flags, make(seen++).flags); });
  EXPECT_EQ(seen, 100u);
  EXPECT_EQ(spool[99].t_s, make(99).t_s);
}

// A scratch file that the disk loses under the run (here cut to nothing through /proc) is an
// environment failure naming the folder, not a programmer error.
TEST(RecordSpool, AScratchFileThatCannotBeReadBackIsAnEnvironmentError) {
  const auto dir = fresh_dir("lost");
  ScopedTmpdir tmp(dir);
  Spool<Rec> spool(64);
  for (std::size_t i = 0; i < 100; ++i) spool.push_back(make(i));
  ASSERT_TRUE(spool.on_disk());
  std::size_t cut = 0;
  for (const auto& fd : std::filesystem::directory_iterator("/proc/self/fd")) {
    std::error_code ec;
    const auto target = std::filesystem::read_symlink(fd.path(), ec).string();
    if (target.find("pipescan-spool-") == std::string::npos || target.find(dir.string()) == std::string::npos)
      continue;
    const int rw = ::open(fd.path().c_str(), O_RDWR);
    ASSERT_GE(rw, 0);
    ASSERT_EQ(::ftruncate(rw, 0), 0);
    ::close(rw);
    ++cut;
  }
  ASSERT_EQ(cut, 1u);
  try {
    (void)spool[0];
    FAIL() << "no error";
  } catch (const EnvironmentError& e) {
    EXPECT_NE(std::string(e.what()).find("could not be read back"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(dir.string()), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(RecordSpool, RefusesRecordsOfAnotherSizeAndIndicesPastTheEnd) {
  RecordSpool spool(8);
  const std::byte three[3]{};
  EXPECT_THROW(spool.append(three), std::invalid_argument);
  std::byte out[8];
  EXPECT_THROW(spool.read(0, out), std::out_of_range);
  EXPECT_THROW(RecordSpool(0), std::invalid_argument);
}

}  // namespace
}  // namespace pipescan::io

// A full disk: every command that writes results fails with exit code 2, a
// message naming the file, and leaves nothing behind (outputs are staged
// under a temporary name and renamed only when complete). The disk is a
// small tmpfs, which needs root; elsewhere the tests are skipped.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace qmocap {
namespace {

namespace fs = std::filesystem;

struct Result {
  int rc = -1;
  std::string err;
};

class FullDisk : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(fs::temp_directory_path() /
                         ("qmocap_full_disk_" + std::to_string(::getpid())));
    fs::remove_all(*root_);
    fs::create_directories(Disk());
    mounted_ = std::system(("mount -t tmpfs -o size=64k tmpfs " +
                            Disk().string() + " > /dev/null 2>&1")
                               .c_str()) == 0;
    if (!mounted_) return;
    // A small sequence and a track of it, on the normal disk.
    const Result synth =
        Run("qmocap-synth " + Scene() + " -o " + Seq().string() +
            " --frames 3 --size 320x240 --quiet");
    ASSERT_EQ(synth.rc, 0) << synth.err;
    const Result track = Run("qmocap-track " + Seq().string() + " -o " +
                             Track().string() + " --particles 20 --quiet");
    ASSERT_EQ(track.rc, 0) << track.err;
  }
  static void TearDownTestSuite() {
    if (mounted_) {
      [[maybe_unused]] const int rc =
          std::system(("umount " + Disk().string()).c_str());
    }
    fs::remove_all(*root_);
    delete root_;
  }
  void SetUp() override {
    if (!mounted_) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
    // Fill the disk but for a few kilobytes.
    std::ofstream(Disk() / "filler") << std::string(60 * 1024, 'x');
  }
  void TearDown() override {
    if (mounted_) fs::remove(Disk() / "filler");
  }

  static fs::path Disk() { return *root_ / "disk"; }
  static fs::path Seq() { return *root_ / "seq"; }
  static fs::path Track() { return *root_ / "track"; }
  static std::string Scene() {
    return std::string(QMOCAP_SOURCE_DIR) + "/scenes/suite/one_arm_plain.yaml";
  }
  static Result Run(const std::string& command) {
    const fs::path err = *root_ / "stderr.txt";
    const std::string cmd = std::string(QMOCAP_BINARY_DIR) + "/bin/" + command +
                            " > /dev/null 2> " + err.string();
    const int rc = std::system(cmd.c_str());
    Result r;
    r.rc = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    std::ifstream f(err);
    std::stringstream s;
    s << f.rdbuf();
    r.err = s.str();
    return r;
  }
  // Nothing but the filler is left on the disk.
  static void ExpectNothingLeft() {
    for (const auto& e : fs::directory_iterator(Disk())) {
      EXPECT_EQ(e.path().filename(), "filler") << "left behind: " << e.path();
    }
  }

  static fs::path* root_;
  static bool mounted_;
};
fs::path* FullDisk::root_ = nullptr;
bool FullDisk::mounted_ = false;

TEST_F(FullDisk, SynthFailsCleanly) {
  const Result r =
      Run("qmocap-synth " + Scene() + " -o " + (Disk() / "seq").string() +
          " --frames 3 --size 320x240 --quiet");
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("disk full"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(Disk().string()), std::string::npos) << r.err;
  ExpectNothingLeft();
}

TEST_F(FullDisk, TrackFailsCleanly) {
  const Result r = Run("qmocap-track " + Seq().string() + " -o " +
                       (Disk() / "track").string() +
                       " --particles 20 --overlay --bvh --quiet");
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("disk full"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(Disk().string()), std::string::npos) << r.err;
  ExpectNothingLeft();
}

TEST_F(FullDisk, EvalFailsCleanly) {
  const Result r =
      Run("qmocap-eval " + Seq().string() + " " + Track().string() +
          " --report " + (Disk() / "report").string());
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("disk full"), std::string::npos) << r.err;
  ExpectNothingLeft();
}

TEST_F(FullDisk, SequenceVideoFailsCleanly) {
  const Result r = Run("qmocap-sequence-video " + Seq().string() + " " +
                       (Disk() / "video").string() + " --codec MJPG --quiet");
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("disk full"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(Disk().string()), std::string::npos) << r.err;
  ExpectNothingLeft();
}

// The bench keeps the logs its message points at (scenes/NAME/synth.log),
// but writes no summary and leaves no staging folder or partial sequence.
TEST_F(FullDisk, BenchFailsWithoutASummary) {
  const fs::path out = Disk() / "bench";
  const Result r = Run("qmocap-bench " + std::string(QMOCAP_SOURCE_DIR) +
                       "/scenes/suite --scene one_arm_plain --particles 20 "
                       "--quiet -o " +
                       out.string());
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("disk full"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "summary.md"));
  for (const auto& e : fs::recursive_directory_iterator(Disk())) {
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos)
        << "left behind: " << e.path();
    if (e.is_regular_file()) {
      EXPECT_TRUE(e.path().filename() == "filler" ||
                  e.path().extension() == ".log")
          << "left behind: " << e.path();
    }
  }
}

}  // namespace
}  // namespace qmocap

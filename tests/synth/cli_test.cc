// qmocap-synth as a command: the bench runner's flags work; bad input (a
// malformed YAML, a missing BVH, a bad mapping, a skeleton the automatic
// mapping cannot map, a negative size, a NaN keyframe, an unknown key) gives
// a message naming the file and the key, exit code 2, and no SEQ_DIR left
// behind; an automatic mapping is logged.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;
const std::string kBinary =
    std::string(QMOCAP_BINARY_DIR) + "/bin/qmocap-synth";
const fs::path kSource = QMOCAP_SOURCE_DIR;

struct Result {
  int code = -1;
  std::string err;
  std::string out;
};

// One folder per test: ctest runs the cases in parallel processes.
fs::path Dir() {
  const fs::path d =
      fs::temp_directory_path() / "qmocap_synth_cli_test" /
      ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::create_directories(d);
  return d;
}

// Runs the command without a display; `env` adds variables (VAR=value ...).
Result RunSynthCli(const std::string& args, const std::string& env = "") {
  const fs::path err = Dir() / "stderr.txt", out = Dir() / "stdout.txt";
  const std::string cmd = "env -u DISPLAY " + env + " " + kBinary + " " + args +
                          " >" + out.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream e(err), o(out);
  r.err.assign(std::istreambuf_iterator<char>(e), {});
  r.out.assign(std::istreambuf_iterator<char>(o), {});
  return r;
}

std::string Write(const std::string& name, const std::string& text) {
  const fs::path p = Dir() / name;
  std::ofstream(p) << text;
  return p.string();
}

// A bad scene: exit 2, the message names `file` and `key`, no output folder.
void ExpectBadInput(const std::string& args, const std::string& file,
                    const std::string& key) {
  const fs::path seq = Dir() / "seq_bad";
  fs::remove_all(seq);
  const Result r = RunSynthCli(args + " -o " + seq.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(key), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(seq));
  for (const auto& e : fs::directory_iterator(Dir())) {
    EXPECT_EQ(e.path().filename().string().find("seq_bad"), std::string::npos)
        << "left behind: " << e.path();
  }
}

TEST(Cli, BenchRunnerFlagsRenderQuietly) {
  const fs::path seq = Dir() / "seq_ok";
  fs::remove_all(seq);
  const std::string scene =
      (kSource / "scenes/suite/one_arm_plain.yaml").string();
  const std::string args = scene + " -o " + seq.string() +
                           " --frames 3 --size 64x48 --quiet --force";
  Result r = RunSynthCli(args);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  for (const char* f :
       {"sequence.yaml", "groundtruth.csv", "joints3d.csv", "joints2d.csv",
        "frames/000002.png", "masks/000002.png", "depth/000002.png"}) {
    EXPECT_TRUE(fs::exists(seq / f)) << f;
  }
  EXPECT_FALSE(fs::exists(seq / "frames/000003.png"));
  // An existing folder needs --force, and is left alone without it.
  r = RunSynthCli(scene + " -o " + seq.string() +
                  " --frames 2 --size 64x48 --quiet");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(seq.string()), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(seq / "frames/000002.png"));
  r = RunSynthCli(scene + " -o " + seq.string() +
                  " --frames 2 --size 64x48 --quiet --force --backend egl");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(seq / "frames/000002.png"));
  fs::remove_all(seq);
}

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(Cli, SameBytesWhateverBackendAndThreadCounts) {
  // Rasteriser threads, writer threads and backend must not change a byte.
  const fs::path a = Dir() / "seq_a", b = Dir() / "seq_b";
  const std::string scene = (kSource / "scenes/suite/distractor.yaml").string();
  const std::string common = " --frames 3 --size 96x72 --quiet --force";
  ASSERT_EQ(RunSynthCli(scene + " -o " + a.string() + common +
                            " --threads 1 --backend osmesa",
                        "LP_NUM_THREADS=0")
                .code,
            0);
  ASSERT_EQ(RunSynthCli(scene + " -o " + b.string() + common +
                            " --threads 4 --backend egl",
                        "LP_NUM_THREADS=2")
                .code,
            0);
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    std::string x = ReadAll(e.path()), y = ReadAll(b / rel);
    if (rel == "sequence.yaml") {  // differs in the backend line only
      x = x.substr(0, x.find("backend:"));
      y = y.substr(0, y.find("backend:"));
    }
    EXPECT_EQ(x, y) << rel;
    ++files;
  }
  EXPECT_EQ(files, 4 + 3 * 3);  // yaml, 3 csv, 3 frames x (rgb, mask, depth)
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Cli, HelpExitsZero) {
  const Result r = RunSynthCli("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--frames"), std::string::npos);
  EXPECT_NE(r.out.find("--backend"), std::string::npos);
}

TEST(Cli, MalformedYaml) {
  const std::string f =
      Write("malformed.yaml", "fps: 15\nlighting: {ambient: [0.3\n");
  ExpectBadInput(f, "malformed.yaml", "");
}

TEST(Cli, UnknownKey) {
  const std::string f =
      Write("unknown.yaml", "fps: 15\nbackground:\n  kind: plain\n");
  ExpectBadInput(f, "unknown.yaml:3", "background.kind");
}

TEST(Cli, MissingBvh) {
  const std::string f =
      Write("nobvh.yaml",
            "motion:\n  type: bvh\n  file: missing.bvh\n  mapping:\n"
            "    right: {shoulder: a, elbow: b, wrist: c}\n"
            "    left: {shoulder: d, elbow: e, wrist: f}\n");
  ExpectBadInput(f, "nobvh.yaml", "motion.file");
}

TEST(Cli, BadMapping) {
  const fs::path bvh = kSource / "scenes" / "motion" / "cmu_102_01.bvh";
  const std::string f =
      Write("badmap.yaml", "motion:\n  type: bvh\n  file: " + bvh.string() +
                               "\n  mapping:\n"
                               "    right: {shoulder: RightArm, elbow: "
                               "RightForeArm, wrist: RightHand}\n"
                               "    left: {shoulder: LeftShoulder, elbow: "
                               "LeftElbow, wrist: LeftWrist}\n");
  ExpectBadInput(f, "badmap.yaml:5", "motion.mapping.right.shoulder");
}

TEST(Cli, UnmappableSkeleton) {
  // No joint is named like an elbow: the automatic mapping gives up.
  Write("plain.bvh",
        "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition "
        "Yposition Zposition Zrotation Yrotation Xrotation\n  JOINT A\n  "
        "{\n    OFFSET 1 5 0\n    CHANNELS 3 Zrotation Yrotation "
        "Xrotation\n    End Site\n    {\n      OFFSET 0 -3 0\n    }\n  "
        "}\n}\nMOTION\nFrames: 1\nFrame Time: 0.05\n0 0 0 0 0 0 0 0 0\n");
  const std::string f =
      Write("nomap.yaml", "fps: 15\nmotion:\n  type: bvh\n  file: plain.bvh\n");
  ExpectBadInput(f, "nomap.yaml:3", "motion.mapping");
  const Result r = RunSynthCli(f + " -o " + (Dir() / "seq").string());
  EXPECT_NE(r.err.find("no right elbow"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(joints: Hips, A)"), std::string::npos) << r.err;
}

TEST(Cli, AutomaticMappingIsLogged) {
  const fs::path bvh = kSource / "scenes" / "motion" / "cmu_102_01.bvh";
  const std::string f = Write(
      "auto.yaml", "fps: 15\nmotion:\n  type: bvh\n  file: " + bvh.string() +
                       "\n  mapping: auto\n");
  const fs::path seq = Dir() / "seq_auto";
  const Result r = RunSynthCli(f + " -o " + seq.string() +
                               " --frames 2 --size 64x48 --force");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("qmocap-synth: detected the joints of " +
                       bvh.lexically_normal().string() +
                       ": mapping: {right: {shoulder: RightShoulder, elbow: "
                       "RightElbow, wrist: RightWrist}, left: {shoulder: "
                       "LeftShoulder, elbow: LeftElbow, wrist: LeftWrist}, "
                       "root: Hips}\n"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("qmocap-synth: retargeted "), std::string::npos)
      << r.err;
  fs::remove_all(seq);
}

TEST(Cli, NegativeSize) {
  const std::string f = Write("negsize.yaml", "size: [640, -480]\n");
  ExpectBadInput(f, "negsize.yaml", "size");
  const std::string ok = Write("ok.yaml", "frames: 2\n");
  ExpectBadInput(ok + " --size -64x48", "--size", "");
  ExpectBadInput(ok + " --size 0x48", "--size", "");
}

TEST(Cli, NanKeyframe) {
  const std::string f = Write("nan.yaml",
                              "motion:\n  dofs:\n    l_elbow_flex:\n"
                              "      keyframes: [[0, 0.2], [1, .nan]]\n");
  ExpectBadInput(f, "nan.yaml:4", "motion.dofs.l_elbow_flex.keyframes[1]");
}

TEST(Cli, MissingSceneAndBadFlags) {
  ExpectBadInput((Dir() / "none.yaml").string(), "none.yaml", "");
  ExpectBadInput(Write("ok2.yaml", "{}\n") + " --frames 0", "--frames", "");
  ExpectBadInput(Write("ok3.yaml", "{}\n") + " --backend vulkan", "--backend",
                 "");
}

}  // namespace

// End-to-end: what every command does with hostile flags, --help and the libraries' noise
// (issue 15): a bad value is refused with a one-line reason naming the flag, that line is the
// first on stderr, and the exit status is 1.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/test_util.h"

namespace roughlabel {
namespace {

using testing_util::CommandResult;
using testing_util::MakeTempDir;
using testing_util::RunRoughlabel;

std::string FirstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

int CountLines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

// `roughlabel <command> --help`: the command's usage and flags, not glog's and Ceres'.
TEST(AppsE2eTest, HelpIsShortAndListsTheCommandsOwnFlags) {
  const std::vector<std::pair<std::string, std::string>> commands = {
      {"inspect", "--json"},        {"label", "--imu_filter"},     {"roughness", "--radius"},
      {"simulate", "--duration_s"}, {"calibrate", "--calib_loss"}, {"evaluate", "--num_classes"},
      {"dataset", "--bracket_kmh"}, {"demo", "--demo_duration_s"}};
  for (const auto& [command, flag] : commands) {
    const CommandResult r = RunRoughlabel(command + " --help");
    EXPECT_EQ(r.exit_code, 0) << command;
    EXPECT_EQ(FirstLine(r.stdout_text).rfind("usage: roughlabel " + command, 0), 0u) << command;
    EXPECT_LT(CountLines(r.stdout_text), 100) << command << ":\n" << r.stdout_text;
    EXPECT_NE(r.stdout_text.find("  " + flag + " ("), std::string::npos) << command;
    EXPECT_NE(r.stdout_text.find("--verbose"), std::string::npos) << command;
    EXPECT_EQ(r.stdout_text.find("--minloglevel"), std::string::npos) << command;  // glog
    EXPECT_EQ(r.stdout_text.find("--stderrthreshold"), std::string::npos) << command;
    EXPECT_TRUE(r.stderr_text.empty()) << command << ": " << r.stderr_text;
  }
  // Another command's flags are not listed; the shared ones a command reads are.
  const CommandResult label = RunRoughlabel("label -h");
  EXPECT_EQ(label.exit_code, 0);
  EXPECT_EQ(label.stdout_text.find("--duration_s"), std::string::npos);
  EXPECT_NE(label.stdout_text.find("  --bag (string, default \"\")"), std::string::npos);
  EXPECT_NE(RunRoughlabel("simulate --help").stdout_text.find("--duration_s (double, default 20)"),
            std::string::npos);
  // --helpfull still lists everything.
  EXPECT_GT(CountLines(RunRoughlabel("simulate --helpfull").stdout_text), 200);
}

struct BadFlag {
  std::string args;      // after the command
  std::string expected;  // start of the first stderr line
};

// Values that crashed (CHECK, SIGSEGV, allocation), hung or were silently accepted.
TEST(AppsE2eTest, HostileFlagValuesAreRefusedNamingTheFlag) {
  const std::string dir = MakeTempDir("apps_flags");
  const std::string sim = "simulate --out " + dir + "/sim ";
  const std::string dataset = "dataset --labels " + dir + " --out " + dir + "/ds ";
  const std::string label = "label --bag b.bag --rig r.yaml --out " + dir + "/lab ";
  const std::vector<BadFlag> cases = {
      {sim + "--camera_pitch_deg nan", "roughlabel simulate: --camera_pitch_deg must be"},
      {sim + "--time_offset_s nan", "roughlabel simulate: --time_offset_s must be"},
      {sim + "--world_margin_m 1e6", "roughlabel simulate: --world_margin_m must be"},
      {sim + "--hill_amplitude_m 1e300", "roughlabel simulate: --hill_amplitude_m must be"},
      {sim + "--roughness_scale 1e300", "roughlabel simulate: --roughness_scale must be"},
      {sim + "--camera_jitter_s 1e300", "roughlabel simulate: --camera_jitter_s must be"},
      {sim + "--camera_fx 1e300", "roughlabel simulate: --camera_fx must be"},
      {sim + "--camera_cx 1e300", "roughlabel simulate: --camera_cx must be"},
      {sim + "--imu_accel_noise_mps2 1e300", "roughlabel simulate: --imu_accel_noise_mps2 must be"},
      {sim + "--min_speed_kmh 1e300", "roughlabel simulate: --min_speed_kmh must be"},
      {sim + "--start_time_s 0", "roughlabel simulate: --start_time_s must be"},
      {sim + "--truth_p2p_radius_m inf", "roughlabel simulate: --truth_p2p_radius_m must be"},
      {sim + "--threads -1", "roughlabel simulate: --threads must be >= 0"},
      {sim + "--seed -1", "roughlabel simulate: --seed must be >= 0"},
      {dataset + "--bracket_kmh nan", "roughlabel dataset: --bracket_kmh must be"},
      {dataset + "--bracket_max_kmh 1e300", "roughlabel dataset: --bracket_max_kmh must be"},
      {dataset + "--resize_width 20000", "roughlabel dataset: --resize_width must be"},
      {dataset + "--patch_size 100000", "roughlabel dataset: --patch_size must be"},
      {label + "--p2p_radius_m nan", "roughlabel label: --p2p_radius_m must be"},
      {label + "--max_sync_gap_s 1e300", "roughlabel label: --max_sync_gap_s must be"},
      {label + "--imu_window 2147483647", "roughlabel label: --imu_window must be"},
      {label + "--max_label_rows -1", "roughlabel label: --max_label_rows must be"},
      {label + "--start_width_px 100000", "roughlabel label: --start_width_px must be"},
      {"calibrate --bag b.bag --rig r.yaml --out c.yaml --calib_pixel_sigma_px 1e300",
       "roughlabel calibrate: --calib_pixel_sigma_px must be"},
      {"calibrate --bag b.bag --rig r.yaml --out c.yaml --calib_max_iterations 1000000",
       "roughlabel calibrate: --calib_max_iterations must be"},
      {"calibrate --bag b.bag --rig r.yaml --out c.yaml --calib_function_tolerance inf",
       "roughlabel calibrate: --calib_function_tolerance must be"},
      {"calibrate --bag b.bag --rig r.yaml --out c.yaml --calib_search_range_s 1e300",
       "roughlabel calibrate: --calib_search_range_s must be"},
      {"calibrate --bag b.bag --rig r.yaml --out c.yaml --calib_klt_window_px 100000",
       "roughlabel calibrate: --calib_klt_window_px must be"},
      {"roughness --input a.xyz --output b.xyz --radius 1e300",
       "roughlabel roughness: --radius must be"},
      {"evaluate --gt a --pred b --threads -5", "roughlabel evaluate: --threads must be >= 0"},
  };
  for (const BadFlag& c : cases) {
    const CommandResult r = RunRoughlabel(c.args);
    EXPECT_EQ(r.exit_code, 1) << c.args << "\n" << r.stderr_text;
    EXPECT_EQ(FirstLine(r.stderr_text).rfind(c.expected, 0), 0u)
        << c.args << "\nfirst stderr line: " << FirstLine(r.stderr_text);
    EXPECT_EQ(CountLines(r.stderr_text), 1) << c.args << "\n" << r.stderr_text;
  }
}

// --threads beyond the machine is capped (256), not an attempt to start 100000 threads.
TEST(AppsE2eTest, HugeThreadCountsAreCapped) {
  const std::string dir = MakeTempDir("apps_threads");
  {
    std::ofstream cloud(dir + "/c.xyz");
    for (int i = 0; i < 20; ++i)
      for (int j = 0; j < 20; ++j)
        cloud << 0.02 * i << " " << 0.02 * j << " " << (i % 3) * 0.01 << "\n";
  }
  const CommandResult r = RunRoughlabel("roughness --input " + dir + "/c.xyz --output " + dir +
                                        "/o.xyz --threads 100000");
  EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
}

// A 3-point PCD whose body holds 2 values: PCL prints two lines of its own before our reason.
void WriteBadPcd(const std::string& path) {
  std::ofstream(path) << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                         "COUNT 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n1 2\n";
}

// A grey PNG with a broken iCCP chunk: libpng warns ("libpng warning: iCCP: ...") on reading.
void WritePngWithBadIccp(const std::string& path, int width) {
  // Built by hand: signature, IHDR, iCCP (name "bad", a deflated non-profile), IDAT, IEND.
  const std::string script =
      "import zlib,struct,sys\n"
      "def ch(t,d):\n"
      "  return struct.pack('>I',len(d))+t+d+struct.pack('>I',zlib.crc32(t+d)&0xffffffff)\n"
      "w=int(sys.argv[2]);h=6\n"
      "raw=b''.join(b'\\x00'+bytes([1]*w) for _ in range(h))\n"
      "o=b'\\x89PNG\\r\\n\\x1a\\n'+ch(b'IHDR',struct.pack('>IIBBBBB',w,h,8,0,0,0,0))\n"
      "o+=ch(b'iCCP',b'bad\\x00\\x00'+zlib.compress(b'not a profile'*4))\n"
      "o+=ch(b'IDAT',zlib.compress(raw))+ch(b'IEND',b'')\n"
      "open(sys.argv[1],'wb').write(o)\n";
  std::ofstream(path + ".py") << script;
  ASSERT_EQ(
      testing_util::RunShell("python3 '" + path + ".py' '" + path + "' " + std::to_string(width))
          .exit_code,
      0);
}

// The libraries' output (PCL, libpng) stays off stderr unless --verbose: the reason is the
// first stderr line.
TEST(AppsE2eTest, TheReasonIsTheFirstStderrLine) {
  const std::string dir = MakeTempDir("apps_noise");
  WriteBadPcd(dir + "/bad.pcd");
  const std::string rough = "roughness --input " + dir + "/bad.pcd --output " + dir + "/o.xyz";
  CommandResult r = RunRoughlabel(rough);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(FirstLine(r.stderr_text).rfind("roughlabel roughness: ", 0), 0u) << r.stderr_text;
  EXPECT_EQ(r.stderr_text.find("pcl::"), std::string::npos) << r.stderr_text;

  testing_util::RunShell("mkdir -p '" + dir + "/gt' '" + dir + "/pred'");
  WritePngWithBadIccp(dir + "/gt/000000.png", 8);
  WritePngWithBadIccp(dir + "/pred/000000.png", 9);  // a size mismatch: evaluate fails
  const std::string eval = "evaluate --gt " + dir + "/gt --pred " + dir + "/pred";
  r = RunRoughlabel(eval);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(FirstLine(r.stderr_text).rfind("roughlabel evaluate: ", 0), 0u) << r.stderr_text;
  EXPECT_EQ(r.stderr_text.find("libpng"), std::string::npos) << r.stderr_text;
  r = RunRoughlabel(eval + " --verbose");
  EXPECT_NE(r.stderr_text.find("libpng warning"), std::string::npos) << r.stderr_text;
}

}  // namespace
}  // namespace roughlabel

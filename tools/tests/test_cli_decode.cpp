// `uav-plan decode` as a user runs it: exit codes, messages, JSON, --dbc.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_runner.hpp"
#include "hal/candump.hpp"
#include "hal/protocol/native.hpp"
#include "mini_json.hpp"
#include "temp_dir.hpp"

namespace {

namespace hn = hal::native;

using uavtest::CliResult;

class CliDecode : public uavtest::TempDirTest {
 protected:
  static CliResult run(const std::string& args) {
    return uavtest::run_cli(UAV_PLAN_BIN, "decode " + args, uavtest::Capture::kSeparate);
  }

  // A clean log: ENG_FAST every 50 ms for 1 s; optionally one frame corrupted.
  std::string write_log(const std::string& name, bool corrupt, const std::string& extra_line = "") const {
    hn::Codec c;
    hn::TxCounters tx;
    std::ostringstream s;
    s << "# fixture written by test_cli_decode\n";
    for (int i = 0; i <= 20; ++i) {
      hal::CanFrame f;
      EXPECT_EQ(c.encode(hn::EngFast{5000.0 + i, 30000.0, 50.0, hn::EngineState::kRunning, hn::PowerSource::kMeasured,
                                     false, false, false, false},
                         tx.next(hn::MsgId::kEngFast), f),
                hn::EncodeStatus::kOk);
      if (corrupt && i == 7) {
        f.data[1] ^= 0x40U;
      }
      std::array<char, hal::candump::kMaxLogLineLen> buf{};
      std::size_t len = 0;
      EXPECT_EQ(hal::candump::format_log_line(1'700'000'000'000'000ULL + static_cast<std::uint64_t>(i) * 50'000ULL,
                                              "vcan0", f, buf, len),
                hal::candump::FormatStatus::kOk);
      s << std::string_view(buf.data(), len) << "\n";
      if (i == 1 && !extra_line.empty()) {
        s << extra_line << "\n";
      }
    }
    std::ofstream(path(name)) << s.str();
    return path(name);
  }
};

TEST_F(CliDecode, CleanLogExitsZero) {
  const CliResult r = run(write_log("clean.log", false));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("ENG_FAST EngineSpeed=5000 rpm"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("result: log is clean"), std::string::npos);
  EXPECT_EQ(r.err, "");  // not a terminal: no progress line
}

TEST_F(CliDecode, IntegrityProblemsExitOne) {
  const CliResult r = run(write_log("bad.log", true));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("[BAD CRC: byte 7 is 0x"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("COUNTER GAP: 6 -> 8, 1 frame lost"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("INTEGRITY PROBLEMS"), std::string::npos);
}

TEST_F(CliDecode, BadInputExitsTwoWithTheLine) {
  const std::string log = write_log("malformed.log", false, "(1700000000.060000) vcan0 310#0102XZ");
  CliResult r = run(log);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(log + ":4: malformed candump line"), std::string::npos) << r.err;
  r = run(path("missing.log"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("cannot open"), std::string::npos) << r.err;
  r = run(write_log("x.log", false) + " --bogus");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown option --bogus"), std::string::npos) << r.err;
  r = run(write_log("y.log", false) + " --id-base 0x310");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("multiple of 0x40"), std::string::npos) << r.err;
  r = run("");
  EXPECT_EQ(r.status, 2);
  std::ofstream(path("broken.dbc")) << "VERSION \"\"\nBO_ 784 ENG_FAST: 8 X\n SG_ A : 0|8@3+ (1,0) [0|1] \"\" X\n";
  r = run(write_log("z.log", false) + " --dbc " + path("broken.dbc"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(path("broken.dbc") + ":3:"), std::string::npos) << r.err;
}

TEST_F(CliDecode, HelpJsonAndDbc) {
  CliResult r = run("--help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("usage: uav-plan decode LOG"), std::string::npos);
  const std::string log = write_log("j.log", true);
  r = run(log + " --json");
  EXPECT_EQ(r.status, 1);
  const minijson::Value v = minijson::parse(r.out);
  EXPECT_EQ(v["frames"].size(), 21U);
  EXPECT_EQ(v["summary"]["bad_crc"].num(), 1.0);
  EXPECT_FALSE(v["healthy"].b);
  EXPECT_EQ(v["frames"][0]["signals"][0]["name"].str(), "EngineSpeed");
  EXPECT_EQ(v["frames"][0]["signals"][0]["value"].num(), 5000.0);
  const CliResult native = run(log);
  const CliResult dbc = run(log + " --dbc " + std::string(UAV_TOOLS_SOURCE_DIR) + "/hal/dbc/uav_native.dbc");
  EXPECT_EQ(dbc.status, 1);
  // Identical apart from the first line, which names the decoder.
  EXPECT_EQ(native.out.substr(native.out.find('\n')), dbc.out.substr(dbc.out.find('\n')));
  r = run(log + " --summary-only");
  EXPECT_EQ(r.out.rfind("summary: 21 frames", 0), 0U) << r.out;
}

}  // namespace

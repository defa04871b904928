#pragma once
// A gtest fixture with a fresh directory per test for the files a test writes
// and the outputs of the programs it runs; removed again after the test.
// Named after the suite, the test and the process, so tests running in
// parallel (ctest -j, several build directories) never share one.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <ios>
#include <iterator>
#include <string>

namespace uavtest {

// The whole file (binary; "" when it cannot be read).
[[nodiscard]] inline std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// `<tmp>/<prefix>_<pid>`, created if needed: one directory per process for
// plain TESTs that share their outputs within one test binary.
[[nodiscard]] inline std::string process_temp_dir(const std::string& prefix) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d.string();
}

class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() / ("uav_" + std::string(info->test_suite_name()) + "_" +
                                                      info->name() + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // `name` inside the test's directory.
  [[nodiscard]] std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // Writes `text` to `name` in the test's directory; returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name), std::ios::binary) << text;
    return path(name);
  }

  std::filesystem::path dir_;
};

}  // namespace uavtest

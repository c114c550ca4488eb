#pragma once
// A file the launch tests write and then read: in the test temp directory, named after the
// running test, so that tests run at once (ctest -j) never share one.

#include <gtest/gtest.h>

#include <fstream>
#include <string>

namespace twr::launch {

inline std::string write_temp(const std::string& name, const std::string& text) {
  const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string test = t != nullptr ? std::string(t->test_suite_name()) + "." + t->name() + "_" : "";
  const std::string path = ::testing::TempDir() + "launch_" + test + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace twr::launch

// Locating the data folder: --data, then TROUPE_DATA, then the defaults.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "base/error.h"
#include "motion/data_folder.h"
#include "test_support.h"

using namespace troupe::motion;

namespace {
// Sets or clears TROUPE_DATA for one test and restores it afterwards.
class EnvGuard {
 public:
  explicit EnvGuard(const char* value) {
    if (const char* old = std::getenv("TROUPE_DATA")) saved_ = old, had_ = true;
    if (value)
      ::setenv("TROUPE_DATA", value, 1);
    else
      ::unsetenv("TROUPE_DATA");
  }
  ~EnvGuard() {
    if (had_)
      ::setenv("TROUPE_DATA", saved_.c_str(), 1);
    else
      ::unsetenv("TROUPE_DATA");
  }

 private:
  std::string saved_;
  bool had_ = false;
};
}  // namespace

TEST(DataFolder, FlagWins) {
  troupe::test::ScratchDir a("flag"), b("env");
  EnvGuard env(b.path().c_str());
  const DataFolder f = locate_data_folder(a.path().string());
  EXPECT_EQ(f.source, "--data");
  EXPECT_EQ(std::filesystem::path(f.path), std::filesystem::canonical(a.path()));
}

TEST(DataFolder, EnvironmentIsNext) {
  troupe::test::ScratchDir b("env");
  EnvGuard env(b.path().c_str());
  const DataFolder f = locate_data_folder("");
  EXPECT_EQ(f.source, "TROUPE_DATA");
}

TEST(DataFolder, MissingFlagFolderIsAnErrorNotAFallback) {
  EnvGuard env(nullptr);
  try {
    locate_data_folder("/nonexistent/troupe-data");
    FAIL() << "expected an error";
  } catch (const troupe::base::Error& e) {
    EXPECT_NE(std::string(e.what()).find("--data"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/troupe-data"), std::string::npos);
  }
}

TEST(DataFolder, MissingEnvironmentFolderIsAnError) {
  EnvGuard env("/nonexistent/troupe-env");
  try {
    locate_data_folder("");
    FAIL() << "expected an error";
  } catch (const troupe::base::Error& e) {
    EXPECT_NE(std::string(e.what()).find("TROUPE_DATA"), std::string::npos);
  }
}

TEST(DataFolder, DefaultsIncludeTheProjectSharedData) {
  const auto d = default_data_folders();
  ASSERT_FALSE(d.empty());
  EXPECT_NE(d.front().find("shared/data"), std::string::npos);
}

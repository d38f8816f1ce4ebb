// Helpers shared by the tests: where the data and the corpus are, a scratch
// folder, running the troupe binary.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace troupe::test {

// The shared data folder: $TROUPE_DATA if set, else ../shared/data beside the project.
inline std::string data_dir() {
  if (const char* e = std::getenv("TROUPE_DATA"); e != nullptr && *e != '\0') return e;
  return TROUPE_TEST_DATA_DIR;
}

// The hand-made test inputs in tests/data.
inline std::string corpus_dir() { return TROUPE_TEST_CORPUS_DIR; }

// The name of a test over a corpus file (a parameter with a `file`
// member): the file name without its extension, every other character
// than a letter or digit an underscore ("bad-header.bvh" → "bad_header").
template <class Param>
std::string corpus_case_name(const ::testing::TestParamInfo<Param>& info) {
  std::string s = info.param.file;
  s = s.substr(0, s.rfind('.'));
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

// The built troupe command.
inline std::string troupe_binary() { return TROUPE_BINARY; }

// Keeps a file a test made (a screenshot) in the build's test-output/
// folder for people to look at; returns where it went ("" if it could not).
inline std::string keep_output(const std::string& file, const std::string& name) {
  std::error_code ec;
  const std::filesystem::path dir = TROUPE_TEST_OUTPUT_DIR;
  std::filesystem::create_directories(dir, ec);
  std::filesystem::copy_file(file, dir / name, std::filesystem::copy_options::overwrite_existing, ec);
  return ec ? "" : (dir / name).string();
}

// A fresh folder under the system temp dir, removed when the object dies.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag) {
    path_ = std::filesystem::temp_directory_path() /
            ("troupe-test-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter()++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  static int& counter() {
    static int c = 0;
    return c;
  }
  std::filesystem::path path_;
};

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr, merged
};

// Runs a shell command line and captures its output.
inline CommandResult run_command(const std::string& command) {
  CommandResult r;
  std::FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int status = ::pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// Runs troupe with the given arguments (already shell-quoted where needed).
inline CommandResult run_troupe(const std::string& args) { return run_command(troupe_binary() + " " + args); }

// Whether a UDP socket is bound to 127.0.0.1:port, from the kernel's table
// (looking does not disturb the process that binds it): tests that start a
// receiver wait for it this way before sending.
inline bool udp_port_bound(unsigned port) {
  std::ifstream table("/proc/net/udp");
  char want[16];
  std::snprintf(want, sizeof want, "0100007F:%04X", port);
  for (std::string line; std::getline(table, line);)
    if (line.find(want) != std::string::npos) return true;
  return false;
}

// Skips the current test when the shared data folder is absent.
#define TROUPE_REQUIRE_DATA()                                                                            \
  do {                                                                                                   \
    if (!std::filesystem::is_directory(::troupe::test::data_dir() + "/mocap"))                           \
      GTEST_FAIL() << "shared data not found at " << ::troupe::test::data_dir() << " (set TROUPE_DATA)"; \
  } while (0)

// What f() throws (its what()), or "(no error)" when it returns.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

inline nlohmann::json parse_json(const std::string& s) {
  const auto start = s.find('{');
  EXPECT_NE(start, std::string::npos) << s;
  return nlohmann::json::parse(s.substr(start == std::string::npos ? 0 : start));
}

}  // namespace troupe::test

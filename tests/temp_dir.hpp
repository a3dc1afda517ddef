#pragma once
// A folder of the test's own, removed at the end (whatever the test's outcome). ctest runs every
// test in its own process, in parallel (-j), and other checkouts and users on the machine run the
// same tests: a fixed name under /tmp is shared by all of them (one run's files read, or deleted,
// by another). The name carries the process id and a random part.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace trenchtrace::testing {

class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("trenchtrace-test-" + std::to_string(::getpid()) + "-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string write(const std::string& name, const std::string& content) const {
    const auto p = path_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << content;
    return p.string();
  }

 private:
  std::filesystem::path path_;
};

}  // namespace trenchtrace::testing

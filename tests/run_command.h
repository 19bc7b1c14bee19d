// Running a program (the hairvk binary, a tool) as a subprocess in a test,
// with the temporary directory and file helpers such tests need.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace hairvk::test {

inline std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void writeFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

inline std::string shellQuoted(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// A fresh directory under /tmp, removed with its contents.
class TemporaryDirectory {
 public:
  TemporaryDirectory() {
    char pattern[] = "/tmp/hairvk-test-XXXXXX";
    if (!mkdtemp(pattern)) throw std::runtime_error("mkdtemp failed for /tmp/hairvk-test-XXXXXX");
    path_ = pattern;
  }
  ~TemporaryDirectory() { std::filesystem::remove_all(path_); }
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

struct RunResult {
  int status = -1;  // exit status, -1 if killed by a signal
  std::string out;
  std::string err;
};

// Runs `program args...` with the {name, value} `environment` variables
// added and stdin from /dev/null. stdout and stderr go to files beside (not
// in) `directory`, so listings of it see only what the program wrote.
inline RunResult runCommand(const std::string& program, const std::vector<std::string>& args,
                            const std::vector<std::pair<std::string, std::string>>& environment,
                            const TemporaryDirectory& directory) {
  const std::filesystem::path out = directory.path().string() + ".stdout";
  const std::filesystem::path err = directory.path().string() + ".stderr";
  std::string command;
  for (const auto& [name, value] : environment) command += name + "=" + shellQuoted(value) + " ";
  command += shellQuoted(program);
  for (const std::string& arg : args) command += " " + shellQuoted(arg);
  command += " >" + shellQuoted(out.string()) + " 2>" + shellQuoted(err.string()) + " </dev/null";
  const int wait = std::system(command.c_str());
  RunResult result;
  result.status = WIFEXITED(wait) ? WEXITSTATUS(wait) : -1;
  result.out = readFile(out);
  result.err = readFile(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return result;
}

}  // namespace hairvk::test

// cli_support.hpp — running the built `rover` binary (MER_ROVER_EXE) from a test and splitting
// what it prints: shared by the CLI tests.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace mer::test::cli {

struct RoverResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// Runs `sh -c "<rover> <args> <redirect>"` and returns the exit code and the captured stream.
inline std::pair<int, std::string> capture(const std::string& args, const std::string& redirect) {
  const std::string command = std::string("'") + MER_ROVER_EXE + "' " + args + " " + redirect;
  // Spawning the binary through the shell is the point of this test; the command is ours.
  std::FILE* pipe = popen(command.c_str(), "r");  // NOLINT(cert-env33-c)
  if (pipe == nullptr) return {-1, {}};
  std::string text;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) text.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
}

// Runs rover twice (it is deterministic), once per stream, so stdout and stderr stay apart.
inline RoverResult rover(const std::string& args) {
  const auto [code, out] = capture(args, "2>/dev/null");
  const auto [code_again, err] = capture(args, "2>&1 >/dev/null");
  EXPECT_EQ(code, code_again) << "rover " << args << " is not deterministic";
  return {code, out, err};
}

inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> result;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) result.push_back(line);
  return result;
}

inline std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> result;
  std::istringstream in(line);
  for (std::string word; in >> word;) result.push_back(word);
  return result;
}

// The table row of `rover params` whose first column is `name`, split on whitespace.
inline std::vector<std::string> param_row(const std::string& table, const std::string& name) {
  for (const std::string& line : lines(table)) {
    std::vector<std::string> w = words(line);
    if (!w.empty() && w[0] == name) return w;
  }
  return {};
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}


}  // namespace mer::test::cli

#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace thrustspace::testing {

struct CliResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// Runs the thrustspace executable with `arguments` (a shell-quoted string), capturing both
// streams separately. `environment` ("NAME=value ...") is set for it alone; a process ended by a
// signal reports 128 + the signal, as a shell does.
inline CliResult RunCli(const std::string& arguments, const std::string& err_file,
                        const std::string& environment = "") {
  const std::string command = (environment.empty() ? "" : "env " + environment + " ") + "'" +
                              THRUSTSPACE_CLI + "' " + arguments + " 2> '" + err_file +
                              "'; exit $?";
  CliResult result;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    result.out.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream err(err_file);
  std::ostringstream text;
  text << err.rdbuf();
  result.err = text.str();
  return result;
}

// RunCli with stderr captured in a file of `dir` (any type with File(name)).
template <typename Dir>
CliResult RunIn(const Dir& dir, const std::string& arguments, const std::string& environment = "") {
  return RunCli(arguments, dir.File("stderr.txt"), environment);
}

}  // namespace thrustspace::testing

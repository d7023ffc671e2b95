// Running the project's programs as a user or a crash would: with extra environment, capturing
// their output, and able to kill them mid-flight.
#pragma once

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace swh::testing {

struct ProgramResult {
  int exit_code = -1;  // the exit status, or minus the signal that ended it
  std::string out, err;
};

inline std::string slurp_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// A program started in the background; its output goes to files read by wait().
class Program {
 public:
  Program(const std::vector<std::string>& argv, const std::vector<std::string>& extra_env = {}) {
    static int counter = 0;
    const std::string stem =
        (std::filesystem::temp_directory_path() /
         ("swh_program_" + std::to_string(::getpid()) + "_" + std::to_string(++counter)))
            .string();
    out_ = stem + ".out";
    err_ = stem + ".err";
    std::vector<std::string> env;
    for (char** e = environ; *e; ++e) env.emplace_back(*e);
    env.insert(env.end(), extra_env.begin(), extra_env.end());
    std::vector<char*> args, envp;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    for (const std::string& e : env) envp.push_back(const_cast<char*>(e.c_str()));
    envp.push_back(nullptr);
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    posix_spawn_file_actions_addopen(&files, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&files, 1, out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&files, 2, err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (posix_spawn(&pid_, args[0], &files, nullptr, args.data(), envp.data()) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&files);
  }
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;
  ~Program() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      wait();
    }
    std::filesystem::remove(out_);
    std::filesystem::remove(err_);
  }
  void signal(int number) const {
    if (pid_ > 0) ::kill(pid_, number);
  }
  bool running() const {
    if (pid_ <= 0) return false;
    int status = 0;
    pid_t done = ::waitpid(pid_, &status, WNOHANG);
    if (done == 0) return true;
    const_cast<Program*>(this)->finish(status);
    return false;
  }
  ProgramResult wait() {
    if (pid_ > 0) {
      int status = 0;
      ::waitpid(pid_, &status, 0);
      finish(status);
    }
    result_.out = slurp_file(out_);
    result_.err = slurp_file(err_);
    return result_;
  }

 private:
  void finish(int status) {
    result_.exit_code = WIFEXITED(status)     ? WEXITSTATUS(status)
                        : WIFSIGNALED(status) ? -WTERMSIG(status)
                                              : -1;
    pid_ = -1;
  }
  pid_t pid_ = -1;
  std::string out_, err_;
  ProgramResult result_;
};

inline ProgramResult run_program(const std::vector<std::string>& argv,
                                 const std::vector<std::string>& extra_env = {}) {
  return Program(argv, extra_env).wait();
}

}  // namespace swh::testing

#include "process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <thread>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::cli {

void Spawn(ChildProcess* c) {
  const int fd = ::open(c->log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw IoError("cannot open log " + c->log_path + ": " + std::strerror(errno));
  std::vector<char*> argv;
  for (auto& a : c->argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fd);
    throw Error("fork failed for " + c->name + ": " + std::strerror(errno));
  }
  if (pid == 0) {
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::close(fd);
    const int null_in = ::open("/dev/null", O_RDONLY);
    if (null_in >= 0) ::dup2(null_in, STDIN_FILENO);
    ::setpgid(0, 0);  // Ctrl-C goes to the runner, which stops its children in order
    ::execv(argv[0], argv.data());
    std::fprintf(stderr, "exec %s failed: %s\n", argv[0], std::strerror(errno));
    ::_exit(127);
  }
  ::close(fd);
  c->pid = pid;
  c->running = true;
  c->started = std::chrono::steady_clock::now();
}

namespace {
void Reap(ChildProcess* c, int status, const rusage& usage) {
  c->running = false;
  c->exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  c->max_rss_kb = usage.ru_maxrss;
  c->wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - c->started).count();
}
}  // namespace

bool Poll(ChildProcess* c) {
  if (!c->running) return false;
  int status = 0;
  rusage usage{};
  const pid_t r = ::wait4(c->pid, &status, WNOHANG, &usage);
  if (r == c->pid) Reap(c, status, usage);
  return c->running;
}

void Signal(ChildProcess* c, int sig) {
  if (c->running) ::kill(c->pid, sig);
}

void Stop(ChildProcess* c, std::chrono::milliseconds grace) {
  if (!c->running) return;
  ::kill(c->pid, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + grace;
  while (Poll(c) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (c->running) {
    ::kill(c->pid, SIGKILL);
    int status = 0;
    rusage usage{};
    ::wait4(c->pid, &status, 0, &usage);
    Reap(c, status, usage);
  }
}

std::string ExecutableDir() {
  return std::filesystem::read_symlink("/proc/self/exe").parent_path().string();
}

}  // namespace rendezvous::cli

#include "crushband/verification/study_jobs.hpp"

#include <fcntl.h>
#include <sched.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <csignal>
#include <cstring>
#include <iostream>
#include <sstream>
#include <thread>

#include "crushband/io/interrupt.hpp"
#include "crushband/io/text_file.hpp"

extern char** environ;

namespace crushband::verification {

namespace fs = std::filesystem;

namespace {

// The cores this process may run on (a Slurm or taskset allotment, not the whole machine).
int cores() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return CPU_COUNT(&set);
  return std::max(1u, std::thread::hardware_concurrency());
}

// This process's environment with OMP_NUM_THREADS set to `threads`.
std::vector<std::string> environment_with_threads(int threads) {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "OMP_NUM_THREADS=", 16) != 0) env.emplace_back(*e);
  env.push_back("OMP_NUM_THREADS=" + std::to_string(threads));
  return env;
}

// argv/envp for posix_spawn: pointers into `words`, ending with a null pointer.
std::vector<char*> c_strings(std::vector<std::string>& words) {
  std::vector<char*> p;
  for (std::string& w : words) p.push_back(w.data());
  p.push_back(nullptr);
  return p;
}

struct Child {
  pid_t pid;
  fs::path dir, log;
  const StudyRun* run;
};

// `program args...` with stdin from /dev/null and stdout and stderr into `log`.
pid_t spawn(const fs::path& program, std::vector<std::string> args, std::vector<std::string> env, const fs::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  args.insert(args.begin(), program.string());
  const std::vector<char*> argv = c_strings(args), envp = c_strings(env);
  pid_t pid = 0;
  const int error = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) throw std::runtime_error(program.string() + ": cannot start a study run: " + std::strerror(error));
  return pid;
}

std::string how_it_ended(int status) {
  return WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status))
                           : "killed by signal " + std::to_string(WTERMSIG(status));
}

// The children of one study and what became of them.
class ChildRuns {
 public:
  ChildRuns(const SuiteOptions& o) : o_(o), env_(environment_with_threads(std::max(1, cores() / o.jobs))) {}

  void start(const StudyRun& run, std::vector<std::string> args) {
    const fs::path dir = run_dir(run.study, run.options), log = dir.string() + ".log";
    fs::create_directories(dir.parent_path());
    if (run.study.fem) args.insert(args.end(), {"--threads", std::to_string(std::max(1, cores() / o_.jobs))});
    running_.push_back({spawn(o_.program, args, env_, log), dir, log, &run});
    std::cerr << "verify: started " << dir.string() << " (output in " << log.string() << ")\n";
  }

  // Waits a moment for children to end; a run that ended unfinished is a failure unless a signal
  // stopped it.
  void reap(bool interrupted) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    for (auto c = running_.begin(); c != running_.end();) {
      int status = 0;
      if (::waitpid(c->pid, &status, WNOHANG) != c->pid) {
        ++c;
        continue;
      }
      const bool finished = run_command(*c->run).empty();
      made_ += finished;
      std::cerr << "verify: " << c->dir.string() << ": " << (finished ? "finished" : how_it_ended(status)) << "\n";
      if (!finished && !interrupted && failure_.empty())
        failure_ = "the run in " + c->dir.string() + " ended unfinished (" + how_it_ended(status) + "); its output is in " +
                   c->log.string();
      if (!finished && interrupted) unfinished_ += (unfinished_.empty() ? "" : ", ") + c->dir.string();
      c = running_.erase(c);
    }
  }

  void pass_on(int signal_number) const {
    for (const Child& c : running_) ::kill(c.pid, signal_number);
  }

  std::size_t running() const { return running_.size(); }
  std::size_t made() const { return made_; }
  const std::string& failure() const { return failure_; }
  const std::string& unfinished() const { return unfinished_; }

 private:
  const SuiteOptions& o_;
  std::vector<std::string> env_;
  std::vector<Child> running_;
  std::size_t made_ = 0;
  std::string failure_, unfinished_;
};

}  // namespace

std::size_t make_runs_in_child_processes(const std::vector<StudyRun>& runs, const SuiteOptions& o) {
  std::vector<std::pair<const StudyRun*, std::vector<std::string>>> todo;
  for (const StudyRun& r : runs)
    if (auto args = run_command(r); !args.empty()) todo.emplace_back(&r, std::move(args));
  const io::InterruptGuard guard;
  ChildRuns children(o);
  bool passed_on = false;
  for (std::size_t next = 0; next < todo.size() || children.running() > 0;) {
    const bool launch = !guard.requested() && children.failure().empty();
    for (; launch && next < todo.size() && children.running() < std::size_t(o.jobs); ++next)
      children.start(*todo[next].first, todo[next].second);
    if (!launch) next = todo.size();  // no more launches; wait for the running ones
    if (guard.requested() && !passed_on) children.pass_on(guard.signal_number()), passed_on = true;
    children.reap(guard.requested());
  }
  if (guard.requested())
    throw StudyInterrupted("interrupted; unfinished: " + (children.unfinished().empty() ? "none" : children.unfinished()) +
                               " (each resumes from its checkpoint, or starts again without one)",
                           guard.signal_number());
  if (!children.failure().empty()) throw std::runtime_error(children.failure());
  return children.made();
}

std::string shell_quoted(const std::string& word) {
  const bool safe = !word.empty() && std::all_of(word.begin(), word.end(), [](unsigned char ch) {
    return std::isalnum(ch) || std::strchr("_-./=+:,@%^", ch) != nullptr;
  });
  if (safe) return word;
  std::string q = "'";
  for (char ch : word) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

std::size_t write_plan(const fs::path& file, const std::vector<StudyRun>& runs, const std::string& program) {
  std::ostringstream text;
  std::size_t lines = 0;
  for (const StudyRun& r : runs) {
    const std::vector<std::string> args = run_command(r);
    if (args.empty()) continue;
    text << shell_quoted(program);
    for (const std::string& a : args) text << ' ' << shell_quoted(a);
    text << '\n';
    ++lines;
  }
  io::write_text_file(file, text.str());
  return lines;
}

}  // namespace crushband::verification

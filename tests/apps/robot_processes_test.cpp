// End to end, one robot per process: `adea world` and 4 `adea-robot` on loopback. Genes sent by
// one process are received and injected by another; a robot killed with SIGKILL leaves the world
// and the others running, and a new process with its id gets its body back. Every process
// started here is in one process group, killed on teardown, and dies with the test (PDEATHSIG).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// Rows of `sql` (one integer) in DIR/results.sqlite; -1 if it cannot be read yet.
long long query(const std::string& dir, const std::string& sql) {
  sqlite3* db = nullptr;
  long long n = -1;
  if (sqlite3_open_v2((dir + "/results.sqlite").c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) ==
      SQLITE_OK) {
    sqlite3_busy_timeout(db, 2000);
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW) {
      n = sqlite3_column_int64(st, 0);
    }
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  return n;
}

class RobotProcesses : public ::testing::Test {
protected:
  void SetUp() override {
    char tmpl[] = "/tmp/adea-robots-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }

  void TearDown() override {
    if (group_ > 0) {
      kill(-group_, SIGKILL);
    }
    for (const pid_t p : pids_) {
      // Bounded: SIGKILL has been sent to the whole group.
      for (int i = 0; i < 100 && waitpid(p, nullptr, WNOHANG) == 0; ++i) {
        std::this_thread::sleep_for(20ms);
      }
    }
    if (HasFailure()) {
      for (const auto& log : logs_) {
        std::ifstream in(log);
        std::stringstream s;
        s << in.rdbuf();
        std::string text = s.str();
        if (text.size() > 2000) {
          text = text.substr(text.size() - 2000);
        }
        std::printf("--- %s\n%s\n", log.c_str(), text.c_str());
      }
    } else {
      std::system(("rm -rf " + dir_).c_str());
    }
  }

  // Starts `argv` in the test's process group, stdout to `stdout_fd` (or the log), stderr to
  // DIR/<name>.log.
  pid_t start(const std::string& name, std::vector<std::string> argv, int stdout_fd = -1) {
    const std::string log = dir_ + "/" + name + ".log";
    logs_.push_back(log);
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid == 0) {
      setpgid(0, group_);
      prctl(PR_SET_PDEATHSIG, SIGKILL); // no stray process if the test itself dies
      if (getppid() != parent) {
        _exit(127);
      }
      const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 2);
      dup2(stdout_fd >= 0 ? stdout_fd : fd, 1);
      std::vector<char*> args;
      for (auto& a : argv) {
        args.push_back(a.data());
      }
      args.push_back(nullptr);
      execv(args[0], args.data());
      _exit(127);
    }
    setpgid(pid, group_); // also here: whichever runs first
    if (group_ == 0) {
      group_ = pid;
    }
    pids_.push_back(pid);
    return pid;
  }

  // `adea world`, returning the port it printed on its first line.
  int start_world() {
    int fds[2];
    EXPECT_EQ(pipe(fds), 0);
    start("world",
          {std::string(ADEA_BIN_DIR) + "/adea", "world", "--listen", "127.0.0.1:0", "--robots", "4",
           "--seed", "3", "--set", "world.ir_range_mm=2000", "--set",
           "world.ir_loss_probability=0"},
          fds[1]);
    close(fds[1]);
    std::string line;
    const auto deadline = Clock::now() + 20s;
    char c = 0;
    while (Clock::now() < deadline) {
      pollfd p{fds[0], POLLIN, 0};
      if (poll(&p, 1, 200) <= 0) {
        continue;
      }
      if (read(fds[0], &c, 1) != 1 || c == '\n') {
        break;
      }
      line += c;
    }
    close(fds[0]); // later lines (none today) would get EPIPE, not block the world
    const auto colon = line.rfind(':', line.find(" robots"));
    EXPECT_EQ(line.rfind("listening 127.0.0.1:", 0), 0u) << line;
    return colon == std::string::npos ? 0 : std::atoi(line.c_str() + colon + 1);
  }

  pid_t start_robot(int id, int port, const std::string& out) {
    return start(std::string("robot") + std::to_string(id) + "-" + out,
                 {std::string(ADEA_BIN_DIR) + "/adea-robot", "--id", std::to_string(id), "--hal",
                  std::string("tcp:127.0.0.1:") + std::to_string(port), "--out", dir_ + "/" + out,
                  "--generations", "0", "--threads", "1", "--sim-rate", "4000", "--seed", "5",
                  "--set", "sim.evaluation_steps=100", "--quiet"});
  }

  std::string out(const std::string& name) const { return dir_ + "/" + name; }

  bool alive(pid_t p) { return waitpid(p, nullptr, WNOHANG) == 0; }

  std::string dir_;
  pid_t group_ = 0;
  std::vector<pid_t> pids_;
  std::vector<std::string> logs_;
};

long long foreign_receptions(const std::string& dir, int id) {
  std::string sql = "SELECT COUNT(*) FROM receptions WHERE receiver=";
  sql += std::to_string(id);
  sql += " AND sender!=";
  sql += std::to_string(id);
  return query(dir, sql);
}

long long count(const std::string& dir, const std::string& table) {
  return query(dir, "SELECT COUNT(*) FROM " + table);
}

TEST_F(RobotProcesses, GenesCrossProcessesAndTheSwarmSurvivesAKilledRobot) {
  const int port = start_world();
  ASSERT_GT(port, 0);
  std::vector<pid_t> robots;
  for (int k = 0; k < 4; ++k) {
    robots.push_back(start_robot(k, port, std::string("r") + std::to_string(k)));
  }

  // Every robot hears genes from another process and injects them into its population.
  bool exchanged = false;
  for (const auto deadline = Clock::now() + 25s; !exchanged && Clock::now() < deadline;) {
    std::this_thread::sleep_for(250ms);
    exchanged = true;
    for (int k = 0; k < 4; ++k) {
      const std::string d = out(std::string("r") + std::to_string(k));
      exchanged = exchanged && foreign_receptions(d, k) > 0 && count(d, "injections") > 0;
    }
  }
  ASSERT_TRUE(exchanged) << "not every robot received and injected another's genes";
  EXPECT_GT(query(out("r1"), "SELECT COUNT(DISTINCT sender) FROM receptions"), 0);

  // SIGKILL robot 0: the world and robots 1..3 carry on.
  kill(robots[0], SIGKILL);
  for (int i = 0; i < 100 && alive(robots[0]); ++i) {
    std::this_thread::sleep_for(20ms);
  }
  std::vector<long long> gens, heard;
  for (int k = 1; k < 4; ++k) {
    gens.push_back(count(out(std::string("r") + std::to_string(k)), "generations"));
    heard.push_back(count(out(std::string("r") + std::to_string(k)), "receptions"));
  }
  const pid_t reborn = start_robot(0, port, "r0-again"); // same id: gets its body back
  bool carried_on = false;
  for (const auto deadline = Clock::now() + 15s; !carried_on && Clock::now() < deadline;) {
    std::this_thread::sleep_for(250ms);
    carried_on = count(out("r0-again"), "generations") > 0;
    for (int k = 1; k < 4; ++k) {
      const std::string d = out(std::string("r") + std::to_string(k));
      carried_on = carried_on && count(d, "generations") > gens[k - 1] &&
                   count(d, "receptions") > heard[k - 1];
    }
  }
  EXPECT_TRUE(carried_on) << "the world or the surviving robots stopped after a robot was killed";
  EXPECT_TRUE(alive(group_)) << "adea world died";
  EXPECT_TRUE(alive(reborn));

  // A clean stop: SIGTERM, motors to zero, exit 0.
  kill(robots[1], SIGTERM);
  int status = -1;
  for (int i = 0; i < 250 && waitpid(robots[1], &status, WNOHANG) == 0; ++i) {
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
  std::ifstream log(dir_ + "/robot1-r1.log");
  std::stringstream s;
  s << log.rdbuf();
  EXPECT_NE(s.str().find("motors at zero"), std::string::npos) << s.str();
}

} // namespace

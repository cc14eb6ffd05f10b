// The virtual swarm end to end, read back from its SQLite file with plain SQL: no genes without
// range, injection of the collected genome in place of the worst only when genes arrived, the
// same database at 1 and 2 threads, the paper's 4-robot scenario, the world keeping bodies apart,
// and a bad configuration refused by name. Its output folder owned: a run killed (SIGKILL, a child
// process) resumes to the uninterrupted run's tables at 1 and 2 threads, a finished run is left
// as it is, another run's folder and a locked one are refused unchanged, and a replay that
// computes other rows than the database's fails.
#include "world/swarm.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hal/virtual_port.hpp"
#include "results/output_folder.hpp"
#include "results/results_db.hpp"
#include "runtime/runtime.hpp"
#include "sim/config_error.hpp"
#include "sim/world_physics.hpp"
#include "tests/results/folder_snapshot.hpp"
#include "tests/results/sqlite_rows.hpp"
#include "world/world_actor.hpp"

namespace adea::world {
namespace {

namespace fs = std::filesystem;
using test_support::SqliteRows;

fs::path temp_dir(const std::string& name) {
  const auto d =
      fs::temp_directory_path() / ("adea_swarm_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  return d;
}

std::string db_file(const fs::path& dir) {
  return (dir / results::ResultsDb::kFileName).string();
}

std::vector<float> parse_genome(const std::string& cell) {
  std::string text = cell.rfind("t:", 0) == 0 ? cell.substr(2) : cell;
  std::vector<float> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    out.push_back(std::strtof(item.c_str(), nullptr));
  }
  return out;
}

SwarmOptions options(std::uint32_t robots, std::uint32_t generations, const fs::path& dir) {
  SwarmOptions o;
  o.robots = robots;
  o.generations = generations;
  o.seed = 11;
  o.threads = 2;
  o.out_dir = dir.string();
  return o;
}

// Every injection row: its replaced_utility is the lowest inherited utility of that robot's
// previous generation after selection (elites keep their own, children inherit their parent's,
// so it is the lowest utility among the top elite_count = 5 of generation g - 1); the injected
// genome is member replaced_member of generation g; each of its genes is the last value that
// robot heard at that index, or its own best of generation g - 1 for genes never heard. And an
// injection happens exactly when genes were received since the previous collection (the end of
// generation g - 2; before the first instantiation, at the end of generation 0, nothing counts).
// Returns the number of injections checked.
std::int64_t check_injections(SqliteRows& db, std::uint32_t robots, std::uint32_t generations) {
  std::int64_t checked = 0;
  for (std::uint32_t r = 0; r < robots; ++r) {
    const std::string R = std::to_string(r);
    std::map<std::uint32_t, double> t_end;
    for (const auto& row :
         db.numbers("SELECT generation, t_end FROM generations WHERE robot = " + R)) {
      t_end[static_cast<std::uint32_t>(row[0])] = row[1];
    }
    if (t_end.size() != generations) {
      ADD_FAILURE() << "robot " << r << " has " << t_end.size() << " generations";
      return checked;
    }
    const auto receptions = db.numbers(
        "SELECT t, gene_index, value FROM receptions WHERE receiver = " + R + " ORDER BY rowid");
    for (std::uint32_t g = 1; g < generations; ++g) {
      const double from = g >= 2 ? t_end[g - 2] : -1.0; // previous collection
      const double to = t_end[g - 1];                   // this collection
      int strictly_inside = 0, inside_or_on_bounds = 0;
      for (const auto& rec : receptions) {
        strictly_inside += rec[0] > from && rec[0] < to;
        inside_or_on_bounds += rec[0] >= from && rec[0] <= to;
      }
      const std::string key = " WHERE robot = " + R + " AND generation = " + std::to_string(g);
      const auto inj = db.rows("SELECT t, genome, replaced_utility, replaced_member FROM "
                               "injections" +
                               key);
      EXPECT_LE(inj.size(), 1u) << "robot " << r << " generation " << g;
      if (strictly_inside > 0) {
        EXPECT_EQ(inj.size(), 1u) << "robot " << r << " received " << strictly_inside
                                  << " genes during generation " << g - 1
                                  << " but injected nothing";
      }
      if (inside_or_on_bounds == 0) {
        EXPECT_EQ(inj.size(), 0u) << "robot " << r << " injected at generation " << g
                                  << " without receiving a gene";
      }
      if (inj.size() != 1) {
        continue;
      }
      ++checked;
      const auto injected = parse_genome(inj[0][1]);
      const double t = std::strtod(inj[0][0].substr(2).c_str(), nullptr);
      EXPECT_EQ(t, to) << "injected at the end of generation " << g - 1;
      const double replaced_utility = std::strtod(inj[0][2].substr(2).c_str(), nullptr);
      const int member = std::atoi(inj[0][3].substr(2).c_str());

      // The lowest utility among the 5 best of generation g - 1.
      auto prev = db.numbers("SELECT utility FROM evaluations WHERE robot = " + R +
                             " AND generation = " + std::to_string(g - 1));
      EXPECT_EQ(prev.size(), 10u);
      std::vector<double> u;
      for (const auto& p : prev) {
        u.push_back(p[0]);
      }
      std::sort(u.begin(), u.end(), std::greater<>());
      EXPECT_EQ(replaced_utility, u.at(4)) << "robot " << r << " generation " << g;

      // Evaluated in generation g as member replaced_member.
      const auto evaluated = db.rows("SELECT genome FROM evaluations WHERE robot = " + R +
                                     " AND generation = " + std::to_string(g) +
                                     " AND member = " + std::to_string(member));
      EXPECT_EQ(evaluated.size(), 1u);
      if (evaluated.size() == 1) {
        EXPECT_EQ(parse_genome(evaluated[0][0]), injected)
            << "robot " << r << " generation " << g << " member " << member;
      }

      // Gene by gene: the last heard before the collection, or the robot's own best (the genome
      // it had just instantiated) where it never heard one. A reception at the very instant of
      // the collection may fall either side of it.
      const auto best = db.rows("SELECT best_genome FROM generations WHERE robot = " + R +
                                " AND generation = " + std::to_string(g - 1));
      EXPECT_EQ(best.size(), 1u);
      if (best.size() != 1) {
        continue;
      }
      const auto own = parse_genome(best[0][0]);
      EXPECT_EQ(injected.size(), 10u);
      EXPECT_EQ(own.size(), 10u);
      if (injected.size() != 10 || own.size() != 10) {
        continue;
      }
      for (int i = 0; i < 10; ++i) {
        std::vector<float> allowed;
        bool heard_before = false;
        float last = 0.0f;
        for (const auto& rec : receptions) {
          if (static_cast<int>(rec[1]) != i) {
            continue;
          }
          if (rec[0] < to) {
            heard_before = true;
            last = static_cast<float>(rec[2]);
          } else if (rec[0] == to) {
            allowed.push_back(static_cast<float>(rec[2]));
          }
        }
        allowed.push_back(heard_before ? last : own[i]);
        EXPECT_NE(std::find(allowed.begin(), allowed.end(), injected[i]), allowed.end())
            << "robot " << r << " generation " << g << " gene " << i << " is " << injected[i];
      }
    }
  }
  return checked;
}

// Every table of both databases, every row in rowid order, equal; and enough in them that the
// comparison means something.
void expect_same_tables(const fs::path& d1, const fs::path& d2) {
  SqliteRows a(db_file(d1));
  SqliteRows b(db_file(d2));
  EXPECT_GT(a.count("receptions"), 0) << "nothing exchanged: a weak comparison";
  EXPECT_GT(a.count("injections"), 0) << "nothing injected: a weak comparison";
  const auto tables = a.rows("SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name");
  EXPECT_EQ(tables, b.rows("SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name"));
  EXPECT_GE(tables.size(), 5u);
  for (const auto& t : tables) {
    const std::string sql = "SELECT * FROM " + t[0].substr(2) + " ORDER BY rowid";
    const auto ra = a.rows(sql);
    const auto rb = b.rows(sql);
    EXPECT_EQ(ra.size(), rb.size()) << t[0];
    EXPECT_TRUE(ra == rb) << "table " << t[0] << " differs between " << d1 << " and " << d2;
  }
}

TEST(Swarm, NoGenesOutOfRangeMeansNoReceptionsAndNoInjections) {
  const auto dir = temp_dir("no_range");
  auto o = options(2, 5, dir);
  o.config.mutable_sim()->set_evaluation_steps(300);
  o.config.mutable_world()->set_ir_range_mm(0.001f);
  const auto summary = run_swarm(o);
  EXPECT_EQ(summary.genes_delivered, 0u);
  {
    SqliteRows db(db_file(dir));
    EXPECT_EQ(db.count("generations"), 10); // the run did happen
    EXPECT_EQ(db.count("evaluations"), 100);
    EXPECT_EQ(db.count("receptions"), 0);
    EXPECT_EQ(db.count("injections"), 0);
    check_injections(db, 2, 5);
  }
  fs::remove_all(dir);
}

TEST(Swarm, InjectionReplacesTheWorstOnlyWhenGenesArrived) {
  const auto dir = temp_dir("inject");
  auto o = options(4, 10, dir);
  o.config.mutable_sim()->set_evaluation_steps(500);
  run_swarm(o);
  {
    SqliteRows db(db_file(dir));
    EXPECT_GT(db.count("receptions"), 0);
    EXPECT_EQ(db.count("receptions WHERE sender = receiver"), 0);
    EXPECT_EQ(db.count("injections WHERE generation = 0"), 0);
    const auto checked = check_injections(db, 4, 10);
    EXPECT_GT(checked, 0) << "no injection to check";
    EXPECT_EQ(checked, db.count("injections"));
  }
  fs::remove_all(dir);
}

// Runs `o` into the fresh folder `first`, then with `change` applied into `second`, and expects
// the same tables in both.
void expect_same_tables_after(SwarmOptions o, const fs::path& first, const fs::path& second,
                              const std::function<void(SwarmOptions&)>& change) {
  o.out_dir = first.string();
  run_swarm(o);
  change(o);
  o.out_dir = second.string();
  run_swarm(o);
  expect_same_tables(first, second);
}

TEST(Swarm, SameDatabaseAtOneAndTwoThreads) {
  const auto d1 = temp_dir("threads1");
  const auto d2 = temp_dir("threads2");
  auto o = options(4, 6, d1);
  o.config.mutable_sim()->set_evaluation_steps(500);
  o.threads = 1;
  expect_same_tables_after(o, d1, d2, [](SwarmOptions& two) { two.threads = 2; });
  { // the world record and the robots' measurements are among the tables compared
    SqliteRows a(db_file(d1));
    EXPECT_GT(a.count("instantiations WHERE world_contacts IS NOT NULL"), 0);
    EXPECT_GT(a.count("poses"), 0);
    EXPECT_GT(a.count("contacts"), 0);
  }
  fs::remove_all(d1);
  fs::remove_all(d2);
}

// The world running every robot's SPI exchange and IR poll inside its tick (the virtual clock's
// default) gives the rows the robots' own timers give (as under the real clock, and on a robot):
// the same frames, commands, genes on the air and receptions, at the same instants.
TEST(Swarm, WorldDrivenRobotsWriteTheRowsTheirOwnTimersWrite) {
  const auto driven = temp_dir("world_driven");
  const auto timed = temp_dir("own_timers");
  auto o = options(6, 5, driven);
  o.config.mutable_sim()->set_evaluation_steps(500);
  o.threads = 1;
  expect_same_tables_after(o, driven, timed,
                           [](SwarmOptions& timers) { timers.drivers_on_timers = true; });
  {
    SqliteRows a(db_file(driven));
    EXPECT_GT(a.count("receptions"), 0);
    EXPECT_GT(a.count("injections"), 0);
    EXPECT_GT(a.count("instantiations WHERE world_contacts IS NOT NULL"), 0);
    EXPECT_GT(a.count("poses"), 0);
  }
  fs::remove_all(driven);
  fs::remove_all(timed);
}

// ga.grounding, as proto/adea/config.proto and the README say: at the end of each instantiation
// the member of the next generation that holds the instantiated genome (its elite copy) is
// ranked by (1 - w) x its embedded utility + w x the world fitness measured while it drove; that
// member only, and nothing else: the evaluations table keeps the embedded utilities, the
// generations table's best and mean are those of the utilities ranked by. Off: nothing changes.
TEST(Swarm, GroundingReplacesExactlyTheInstantiatedMembersUtility) {
  for (const float weight : {1.0f, 0.25f}) {
    const auto dir = temp_dir("grounding");
    auto o = options(3, 6, dir);
    o.config.mutable_sim()->set_evaluation_steps(300);
    o.config.mutable_ga()->set_grounding(true);
    o.config.mutable_ga()->set_grounding_weight(weight);
    run_swarm(o);
    SqliteRows db(db_file(dir));
    const auto grounded = db.numbers(
        "SELECT robot, generation, grounded_member, grounded_from, grounded_to, world_fitness "
        "FROM instantiations WHERE grounded_member IS NOT NULL");
    EXPECT_GE(grounded.size(), 3u * 4u) << "grounding happened too rarely to test";
    std::map<std::pair<int, int>, std::pair<int, float>> by_generation; // (robot, g) -> member
    for (const auto& row : grounded) {
      const int robot = static_cast<int>(row[0]);
      const int g = static_cast<int>(row[1]) + 1; // the generation the genome's copy is in
      const int member = static_cast<int>(row[2]);
      const auto from = static_cast<float>(row[3]);
      const auto to = static_cast<float>(row[4]);
      const auto measured = static_cast<float>(row[5]);
      EXPECT_EQ(to, (1.0f - weight) * from + weight * measured);
      ASSERT_TRUE(by_generation.insert({{robot, g}, {member, to}}).second)
          << "robot " << robot << " generation " << g << " grounded twice";
      const std::string key =
          " WHERE robot = " + std::to_string(robot) + " AND generation = " + std::to_string(g);
      // What was replaced is that member's embedded utility, and it holds the genome driven.
      const auto eval = db.rows("SELECT utility, genome FROM evaluations" + key +
                                " AND member = " + std::to_string(member));
      ASSERT_EQ(eval.size(), 1u);
      EXPECT_EQ(eval[0][0],
                db.rows("SELECT grounded_from FROM instantiations WHERE robot = " +
                        std::to_string(robot) + " AND generation = " + std::to_string(g - 1) +
                        " AND grounded_member IS NOT NULL")[0][0]);
      EXPECT_EQ(eval[0][1],
                db.rows("SELECT genome FROM instantiations WHERE robot = " + std::to_string(robot) +
                        " AND generation = " + std::to_string(g - 1) +
                        " AND grounded_member IS NOT NULL")[0][0]);
    }
    // Every generation's best and mean: of the embedded utilities with the grounded one replaced.
    for (const auto& gen : db.numbers("SELECT robot, generation, best_utility, mean_utility FROM "
                                      "generations")) {
      const int robot = static_cast<int>(gen[0]);
      const int g = static_cast<int>(gen[1]);
      std::vector<float> u;
      for (const auto& e :
           db.numbers("SELECT utility FROM evaluations WHERE robot = " + std::to_string(robot) +
                      " AND generation = " + std::to_string(g) + " ORDER BY member")) {
        u.push_back(static_cast<float>(e[0]));
      }
      const auto it = by_generation.find({robot, g});
      if (it != by_generation.end()) {
        u.at(static_cast<std::size_t>(it->second.first)) = it->second.second;
      }
      double sum = 0.0;
      for (const float x : u) {
        sum += x;
      }
      EXPECT_EQ(static_cast<float>(gen[2]), *std::max_element(u.begin(), u.end()))
          << "robot " << robot << " generation " << g;
      EXPECT_EQ(static_cast<float>(gen[3]),
                static_cast<float>(sum / static_cast<double>(u.size())));
    }
    fs::remove_all(dir);
  }
  // Off (the default): no row grounded.
  const auto dir = temp_dir("ungrounded");
  auto o = options(3, 4, dir);
  o.config.mutable_sim()->set_evaluation_steps(300);
  run_swarm(o);
  SqliteRows db(db_file(dir));
  EXPECT_GT(db.count("instantiations"), 0);
  EXPECT_EQ(db.count("instantiations WHERE grounded_member IS NOT NULL"), 0);
  fs::remove_all(dir);
}

// The paper's scenario: 4 robots, 30 generations, every default.
TEST(Swarm, FourRobotsThirtyGenerationsExchangeAndInject) {
  const auto dir = temp_dir("scenario");
  const auto o = options(4, 30, dir);
  const auto wall0 = std::chrono::steady_clock::now();
  const auto summary = run_swarm(o);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  std::cout << "[ scenario ] 4 robots x 30 generations: " << wall_s << " s wall, "
            << summary.evaluations << " evaluations ("
            << static_cast<double>(summary.evaluations) / wall_s * 3600.0 << " per hour), virtual "
            << summary.virtual_time_s << " s, genes delivered " << summary.genes_delivered
            << ", lost " << summary.genes_lost << ", unheard " << summary.genes_unheard << "\n";
  EXPECT_EQ(summary.evaluations, 4u * 30u * 10u);
  {
    SqliteRows db(db_file(dir));
    for (std::uint32_t r = 0; r < 4; ++r) {
      const std::string R = std::to_string(r);
      EXPECT_GT(db.count("receptions WHERE receiver = " + R), 0) << "robot " << r;
      EXPECT_GT(db.count("receptions WHERE sender = " + R), 0) << "robot " << r;
      EXPECT_GT(db.count("injections WHERE robot = " + R), 0) << "robot " << r;

      const auto gens = db.numbers("SELECT generation, t_start, t_end, simulated_steps FROM "
                                   "generations WHERE robot = " +
                                   R + " ORDER BY generation");
      ASSERT_EQ(gens.size(), 30u) << "robot " << r;
      EXPECT_EQ(gens[0][1], 0.0);
      for (std::size_t g = 0; g < gens.size(); ++g) {
        EXPECT_EQ(gens[g][0], static_cast<double>(g));
        // A generation costs its simulated steps at 150 steps per virtual second.
        EXPECT_NEAR(gens[g][2] - gens[g][1], gens[g][3] / 150.0, 1e-6)
            << "robot " << r << " generation " << g;
        EXPECT_LE(gens[g][2] - gens[g][1], 100.000001); // 10 x 1500 steps / 150
        if (g + 1 < gens.size()) {
          EXPECT_EQ(gens[g][2], gens[g + 1][1]) << "robot " << r << " generation " << g;
        }
      }
    }
    // Transmit phases change from generation to generation, so that no pair of robots is deaf
    // to each other for the whole run (a robot that is sending does not hear).
    EXPECT_GT(db.count("receptions a WHERE EXISTS (SELECT 1 FROM receptions b WHERE "
                       "b.sender = a.receiver AND b.receiver = a.sender)"),
              0)
        << "genes went one way only between every pair";
    EXPECT_GT(db.count("generations WHERE t_end - t_start BETWEEN 90 AND 100.001"), 0)
        << "no converged generation";
    EXPECT_GT(check_injections(db, 4, 30), 0);
  }
  fs::remove_all(dir);
}

// The world actor, driven through the robots' ports as the swarm drives it: bodies on curves of
// every radius meet each other and the wall, and after every tick none overlaps another or
// crosses the wall.
TEST(World, NeverLetsBodiesOverlap) {
  constexpr std::uint32_t kRobots = 10;
  const auto params = sim::make_world_params(proto::WorldConfig{});
  std::vector<std::shared_ptr<hal::VirtualPort>> ports;
  for (std::uint32_t i = 0; i < kRobots; ++i) {
    ports.push_back(std::make_shared<hal::VirtualPort>());
    proto::MotorCommand c;
    c.set_left_steps_s(800);
    c.set_right_steps_s(200 + 60 * static_cast<int>(i)); // 200 .. 740: circles of every size
    ports[i]->exchange(c);
  }
  runtime::Runtime rt({.clock = runtime::ClockKind::virtual_time, .threads = 1});
  WorldActor* world = nullptr;
  rt.spawn("world", [&] {
    auto w = std::make_unique<WorldActor>(WorldActorConfig{params, kRobots, 5, ports, 0, {}, {}});
    world = w.get();
    return w;
  });
  rt.run_for(std::chrono::milliseconds(20));
  ASSERT_NE(world, nullptr);
  const float min_gap = 2 * params.body_radius_mm - 1e-3f;
  const float max_r = params.arena_radius_mm - params.body_radius_mm + 1e-3f;
  int near_contacts = 0, at_wall = 0;
  std::uint64_t last_tick = 0;
  for (int k = 0; k < 1500; ++k) { // 60 s
    rt.run_for(std::chrono::milliseconds(40));
    const auto& ph = world->physics();
    ASSERT_EQ(ph.tick(), last_tick + 1);
    last_tick = ph.tick();
    for (std::uint32_t i = 0; i < kRobots; ++i) {
      const auto p = ph.pose(i).position_mm;
      const float r = std::hypot(p.x, p.y);
      ASSERT_LE(r, max_r) << "robot " << i << " crossed the wall at tick " << k;
      at_wall += r > max_r - 1.0f;
      for (std::uint32_t j = i + 1; j < kRobots; ++j) {
        const auto q = ph.pose(j).position_mm;
        const float d = std::hypot(p.x - q.x, p.y - q.y);
        ASSERT_GE(d, min_gap) << "robots " << i << " and " << j << " overlap at tick " << k;
        near_contacts += d < 2 * params.body_radius_mm + 1.0f;
      }
    }
  }
  // The test means something only if bodies did press on each other and on the wall.
  EXPECT_GT(near_contacts, 0);
  EXPECT_GT(at_wall, 0);
}

TEST(Swarm, BadConfigIsRefusedByName) {
  SwarmOptions o;
  o.robots = 2;
  o.generations = 1;
  o.config.mutable_world()->set_ir_loss_probability(2.0f);
  try {
    run_swarm(o);
    FAIL() << "no ConfigError";
  } catch (const sim::ConfigError& e) {
    EXPECT_EQ(e.field(), "world.ir_loss_probability");
    EXPECT_NE(std::string(e.what()).find("world.ir_loss_probability"), std::string::npos);
  }
}

// --- the output folder: owned, resumed by replay ---

using test_support::snapshot;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

std::int64_t committed_generations(const fs::path& dir) {
  if (!fs::exists(db_file(dir))) {
    return 0;
  }
  SqliteRows db(db_file(dir));
  return db.count("generations");
}

// 4 robots, 6 generations (24 robot-generations) of short evaluations, into `dir`.
SwarmOptions small(const fs::path& dir, unsigned threads) {
  auto o = options(4, 6, dir);
  o.config.mutable_sim()->set_evaluation_steps(500);
  o.threads = threads;
  return o;
}

// Runs `o` in a child process that SIGKILLs itself once `kill_after` generations are reported
// and at least one is committed (from --threads 2 on the database writer may lag behind the
// reports), so that the kill falls amid the run, its last generation's rows uncommitted.
void run_killed(const SwarmOptions& o, std::uint64_t kill_after) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    auto k = o;
    std::uint64_t reported = 0;
    k.on_generation = [&](const proto::GenerationReport&) {
      if (++reported < kill_after) {
        return;
      }
      for (int i = 0; i < 2000 && committed_generations(k.out_dir) == 0; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      kill(getpid(), SIGKILL);
    };
    try {
      run_swarm(k);
    } catch (...) {
    }
    _exit(3); // not killed: the parent sees an exit, not a signal
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "status " << status;
}

// A run killed amid its generations, resumed by the same command, ends with every table, every
// row, of the run done at once: at 1 thread and at 2 (the background database writer).
TEST(Swarm, AKilledRunResumesToTheUninterruptedRunsTables) {
  for (const unsigned threads : {1u, 2u}) {
    const auto whole = temp_dir("whole" + std::to_string(threads));
    const auto killed = temp_dir("killed" + std::to_string(threads));
    auto o = small(killed, threads);
    run_killed(o, 12);
    const auto committed = committed_generations(killed);
    EXPECT_GT(committed, 0);
    EXPECT_LT(committed, 24);
    EXPECT_TRUE(fs::exists(killed / results::FolderLock::kFileName)) << "a killed run's lock file";
    const auto resumed = run_swarm(o);
    EXPECT_EQ(resumed.resumed_generations, static_cast<std::uint64_t>(committed));
    EXPECT_EQ(resumed.generations, 24u);
    EXPECT_FALSE(fs::exists(killed / results::FolderLock::kFileName));
    o.out_dir = whole.string();
    run_swarm(o);
    expect_same_tables(whole, killed);
    fs::remove_all(whole);
    fs::remove_all(killed);
  }
}

// The same run again on a finished folder: nothing is run, no byte changes.
TEST(Swarm, AFinishedRunIsLeftAsItIs) {
  const auto dir = temp_dir("finished");
  const auto o = small(dir, 1);
  run_swarm(o);
  const auto before = snapshot(dir);
  const auto again = run_swarm(o);
  EXPECT_TRUE(again.already_complete);
  EXPECT_EQ(again.generations, 0u);
  EXPECT_EQ(snapshot(dir), before);
  fs::remove_all(dir);
}

// A folder holding another run is refused before anything is written, naming what differs, and
// every file of it stays byte for byte: the killed run's database, its WAL and index, its lock
// file. The same run is then resumed.
TEST(Swarm, AnotherRunsFolderIsRefusedUnchanged) {
  const auto dir = temp_dir("another");
  const auto o = small(dir, 1);
  run_killed(o, 8);
  const auto before = snapshot(dir);
  ASSERT_TRUE(before.count("results.sqlite-wal") && before.count("adea.lock"));
  const auto refused = [&](const std::function<void(SwarmOptions&)>& change,
                           const std::string& why) {
    auto other = o;
    change(other);
    EXPECT_THAT([&] { run_swarm(other); }, ThrowsMessage<results::FolderRefused>(HasSubstr(why)));
    EXPECT_EQ(snapshot(dir), before) << why;
  };
  refused([](SwarmOptions& x) { x.seed = 12; }, "meta 'seed' is 11, this run's is 12");
  refused([](SwarmOptions& x) { x.robots = 3; }, "meta 'robots' is 4, this run's is 3");
  refused([](SwarmOptions& x) { x.generations = 7; }, "meta 'generations' is 6, this run's is 7");
  refused([](SwarmOptions& x) { x.config.mutable_sim()->set_evaluation_steps(400); },
          "meta 'config' differs");
  refused([](SwarmOptions& x) { x.clock = runtime::ClockKind::real_time; },
          "meta 'clock' is virtual, this run's is real");
  const auto committed = static_cast<std::uint64_t>(committed_generations(dir));
  EXPECT_EQ(run_swarm(o).resumed_generations, committed);
  EXPECT_EQ(committed_generations(dir), 24);
  fs::remove_all(dir);
}

// Resuming trusts nothing: a replay that computes another row than the database holds (here one
// changed by hand) fails the run, naming it.
TEST(Swarm, AResumeThatComputesOtherRowsFails) {
  const auto dir = temp_dir("tampered");
  const auto o = small(dir, 1);
  run_killed(o, 8);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(db_file(dir).c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "UPDATE evaluations SET utility = utility + 1 WHERE rowid = 1",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  EXPECT_THAT([&] { run_swarm(o); },
              ThrowsMessage<std::runtime_error>(HasSubstr("resume: generation 0 of robot")));
  fs::remove_all(dir);
}

// While another run holds the folder, a run is refused at once, naming the holder's pid.
TEST(Swarm, ALockedFolderIsRefusedNamingThePid) {
  const auto dir = temp_dir("locked");
  test_support::ForeignLock lock(dir);
  ASSERT_TRUE(lock.held());
  const auto before = snapshot(dir);
  EXPECT_THAT([&] { run_swarm(small(dir, 1)); },
              ThrowsMessage<results::FolderRefused>(
                  HasSubstr("in use by another adea run (pid " + std::to_string(getpid()) + ")")));
  EXPECT_EQ(snapshot(dir), before);
  fs::remove_all(dir);
}

// A --clock real run is not a function of its seed: killed, it cannot be replayed, and its folder
// is refused.
TEST(Swarm, AKilledRealClockRunIsRefused) {
  const auto dir = temp_dir("real");
  auto o = options(2, 4, dir);
  o.config.mutable_sim()->set_evaluation_steps(100);
  o.clock = runtime::ClockKind::real_time;
  o.speed = 100; // its generations paced: about 50 ms of wall time each
  o.threads = 1;
  run_killed(o, 2);
  const auto before = snapshot(dir);
  EXPECT_THAT([&] { run_swarm(o); },
              ThrowsMessage<results::FolderRefused>(HasSubstr("cannot be resumed")));
  EXPECT_EQ(snapshot(dir), before);
  fs::remove_all(dir);
}

// --clock real paces each generation as the virtual clock does (its steps / sim_rate of clock
// time, the clock running --speed times the wall's), so genes flow between the GAs and the run
// takes the virtual run's time. Statistics, not bytes: no generation is shorter than its paced
// cost, none much longer, and every robot hears others' genes and injects them, as under the
// virtual clock.
TEST(Swarm, ARealClockRunIsPacedAsTheVirtualOneAndItsGenesFlow) {
  const auto dir = temp_dir("paced");
  auto o = options(4, 3, dir);
  o.config.mutable_sim()->set_evaluation_steps(100);
  o.config.mutable_world()->set_ir_range_mm(2000);
  o.clock = runtime::ClockKind::real_time;
  o.speed = 10; // generations of 2.5 to 7 clock seconds: a quarter to 0.7 s of wall time
  const auto summary = run_swarm(o);
  ASSERT_EQ(summary.generations, 12u);
  SqliteRows db(db_file(dir));
  const double rate = proto::GaConfig::default_instance().sim_rate_steps_per_s();
  double late = 0.0, paced = 0.0;
  for (const auto& row :
       db.numbers("SELECT t_end - t_start, simulated_steps FROM generations ORDER BY rowid")) {
    const double cost = row[1] / rate;
    EXPECT_GE(row[0], cost * 0.999) << "a generation shorter than its paced cost";
    late += row[0] - cost;
    paced += cost;
  }
  // Timers fire late on a busy host, by milliseconds of wall time: a few percent here.
  EXPECT_LT(late, 0.25 * paced) << "generations took " << late << " s more than their " << paced
                                << " s of paced cost";
  for (int r = 0; r < 4; ++r) {
    const std::string R = std::to_string(r);
    EXPECT_GT(
        db.numbers("SELECT COUNT(*) FROM receptions WHERE receiver = " + R + " AND sender <> " + R)
            .at(0)
            .at(0),
        0)
        << "robot " << r << " heard no other robot's gene";
  }
  EXPECT_GT(db.numbers("SELECT COUNT(*) FROM injections").at(0).at(0), 0);
  fs::remove_all(dir);
}

} // namespace
} // namespace adea::world

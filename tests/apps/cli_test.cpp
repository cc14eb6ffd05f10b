// The command line as a researcher's script sees it: exit codes, error messages, JSON fields,
// and output folders: unusable, locked or another run's refused (exit 2, unchanged), a finished
// run left as it is, a killed adea-robot resumed from its last recorded generation.
#include "run_adea.hpp"
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <google/protobuf/util/json_util.h>

#include "adea/reports.pb.h"
#include "sim/genetic_algorithm.hpp"
#include "sim/rng.hpp"
#include "tests/results/folder_snapshot.hpp"

namespace {

using adea::test_support::Outcome;
Outcome run(const std::string& args) {
  return adea::test_support::run_adea(args);
}

const std::string kGenome = "--genome 0.5,0.5,0.5,-0.5,-0.5,-0.5,1,-1,-1,1";

namespace fs = std::filesystem;

// A fresh directory under the test's temporary directory.
std::string fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(testing::TempDir()) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

// `adea ARGS`, its stdout and stderr apart: what a script parsing stdout sees.
struct Split {
  int status;
  std::string out, err;
};
// The whole of a file ("" if it cannot be read).
std::string file_text(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), {}};
}

Split run_split(const std::string& args) {
  const std::string err_file = testing::TempDir() + "adea_stderr.txt";
  FILE* pipe = popen((std::string(ADEA_BIN_DIR) + "/adea " + args + " 2>" + err_file).c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe != nullptr && std::fgets(buf.data(), buf.size(), pipe) != nullptr) {
    out += buf.data();
  }
  const int status = pipe != nullptr ? pclose(pipe) : -1;
  return {status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, file_text(err_file)};
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(Cli, EvaluateJsonHasTheContractFields) {
  const auto r = run("evaluate " + kGenome + " --seed 3 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  adea::proto::EvaluationReport report;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(r.out, &report).ok()) << r.out;
  for (const char* field : {"\"utility\"", "\"steps_run\"", "\"aborted\"", "\"robots\"", "\"V\"",
                            "\"dv\"", "\"p\"", "\"F\""}) {
    EXPECT_NE(r.out.find(field), std::string::npos) << field;
  }
  EXPECT_EQ(report.robots_size(), 4);
}

// Short evaluations keep it to a few seconds; what is checked is the contract, not the figures.
TEST(Cli, BenchJsonHasTheContractFields) {
  const std::string path = testing::TempDir() + "adea_bench.json";
  const auto r = run("bench --seconds 5 --set sim.evaluation_steps=200 --json " + path);
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string json = file_text(path);
  for (const char* field : {"\"results\"", "\"name\"", "\"threads\"", "\"evaluations_per_hour\"",
                            "\"robot_steps_per_s\"", "\"robot_ticks_per_s\"", "\"speedup\"",
                            "\"runtime_overhead\"", "\"peak_rss_mb\""}) {
    EXPECT_NE(json.find(field), std::string::npos) << field;
  }
  adea::proto::BenchReport report;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(json, &report).ok()) << json;
  const unsigned all = report.hardware_threads();
  std::map<std::string, std::set<unsigned>> seen;
  std::map<unsigned, std::uint64_t> swarm_runs_evaluations; // per run, by thread count
  for (const auto& result : report.results()) {
    seen[result.name()].insert(result.threads());
    ASSERT_GE(result.runs_per_repeat(), 1u) << result.name();
    if (result.name() == "swarm8_runs") {
      swarm_runs_evaluations[result.threads()] = result.evaluations() / result.runs_per_repeat();
    }
    if (result.name() == "swarm8_db") { // one swarm, as swarm8, its database written and removed
      EXPECT_EQ(result.evaluations() / result.runs_per_repeat(), 2400u);
    }
    if (result.name() == "swarm128") { // 128 robots x 10 generations x 10 evaluations
      EXPECT_EQ(result.evaluations() / result.runs_per_repeat(), 12800u);
    }
    // world128 runs no evaluation: its rate is in robot-ticks.
    const bool evaluates = result.name() != "world128";
    EXPECT_EQ(result.evaluations_per_hour() > 0.0, evaluates) << result.name();
    EXPECT_EQ(result.robot_steps_per_s() > 0.0, evaluates) << result.name();
    // Robot-ticks where there is a world: the swarms and world128, not the bare loop nor evolve.
    EXPECT_EQ(result.robot_ticks_per_s() > 0.0,
              result.name().starts_with("swarm") || result.name() == "world128")
        << result.name();
    EXPECT_GE(result.repeats(), 3u) << result.name();
    EXPECT_EQ(result.name() == "swarm8" || result.name() == "swarm128",
              result.virtual_to_wall() > 0.0)
        << result.name();
  }
  // One swarm (8 robots x 30 generations x 10 evaluations) per thread.
  EXPECT_EQ(swarm_runs_evaluations[1], 2400u);
  EXPECT_EQ(swarm_runs_evaluations[all], 2400u * all);
  for (const char* name : {"bare_full", "bare_mix", "bare_mix_stream", "evolve", "swarm8",
                           "swarm8_db", "swarm8_runs", "world128", "swarm128"}) {
    EXPECT_EQ(seen[name], (all > 1 ? std::set<unsigned>{1u, all} : std::set<unsigned>{1u})) << name;
    ASSERT_TRUE(report.speedup().contains(name)) << name;
    EXPECT_GT(report.speedup().at(name), 0.0) << name;
  }
  EXPECT_LT(report.runtime_overhead(), 1.0);
  EXPECT_GT(report.peak_rss_mb(), 1.0);
  EXPECT_NE(r.out.find("speed-up"), std::string::npos) << r.out; // the printed table's summary
}

// adea-robot checks the robot's timing in the WorldConfig as adea swarm does: the same values
// refused, by the same message, before it reaches for its hardware (here a port nobody serves).
TEST(Cli, RobotRefusesTheWorldTimingThatSwarmRefuses) {
  for (const char* bad : {"world.tick_s=5", "world.ir_gene_period_s=0.01",
                          "world.max_wheel_speed_steps_s=0", "world.ir_messages_per_gene=0"}) {
    const std::string field = std::string(bad).substr(0, std::string(bad).find('='));
    const auto robot = adea::test_support::run_program(
        "adea-robot", std::string("--id 0 --hal tcp:127.0.0.1:1 --set ") + bad);
    EXPECT_EQ(robot.status, 2) << bad << ": " << robot.out;
    EXPECT_NE(robot.out.find("bad configuration: " + field), std::string::npos) << robot.out;
    const auto swarm =
        run(std::string("swarm --out ") + testing::TempDir() + "adea_unused --set " + bad);
    EXPECT_EQ(swarm.status, 2) << bad << ": " << swarm.out;
    // The same reason after the program's name.
    EXPECT_EQ(robot.out.substr(robot.out.find("bad configuration")),
              swarm.out.substr(swarm.out.find("bad configuration")));
  }
}

// --cases: only the cases named, world128 alone here (128 robots' reality side, no GA).
TEST(Cli, BenchRunsOnlyTheCasesNamed) {
  const std::string path = testing::TempDir() + "adea_bench_world128.json";
  const auto r = run("bench --seconds 5 --cases world128 --json " + path);
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string json = file_text(path);
  adea::proto::BenchReport report;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(json, &report).ok()) << json;
  const unsigned all = report.hardware_threads();
  std::set<unsigned> threads;
  for (const auto& result : report.results()) {
    EXPECT_EQ(result.name(), "world128");
    threads.insert(result.threads());
    EXPECT_GT(result.robot_ticks_per_s(), 0.0);
    EXPECT_EQ(result.evaluations(), 0u);
  }
  EXPECT_EQ(threads, (all > 1 ? std::set<unsigned>{1u, all} : std::set<unsigned>{1u}));
  ASSERT_TRUE(report.speedup().contains("world128"));
  EXPECT_GT(report.speedup().at("world128"), 0.0);
  EXPECT_EQ(report.speedup().size(), 1u);
  EXPECT_EQ(r.out.find("runtime overhead"), std::string::npos)
      << r.out; // neither evolve nor bare_mix
}

TEST(Cli, BenchRefusesAnUnknownCase) {
  const auto r = run("bench --cases world128,swarm9");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--cases: unknown case 'swarm9'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("world128"), std::string::npos) << r.out; // the cases it knows
}

TEST(Cli, BenchRejectsTooShortABudget) {
  const auto r = run("bench --seconds 1");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--seconds"), std::string::npos) << r.out;
}

TEST(Cli, EvaluateIsDeterministic) {
  EXPECT_EQ(run("evaluate " + kGenome + " --seed 9 --json").out,
            run("evaluate " + kGenome + " --seed 9 --json").out);
}

TEST(Cli, MalformedGenomesAreRejected) {
  const auto few = run("evaluate --genome 1,2,3");
  EXPECT_EQ(few.status, 2);
  EXPECT_NE(few.out.find("expected 10"), std::string::npos) << few.out;
  const auto nan = run("evaluate --genome 0,0,0,0,0,0,0,0,0,abc");
  EXPECT_EQ(nan.status, 2);
  EXPECT_NE(nan.out.find("not a number"), std::string::npos) << nan.out;
  const auto big = run("evaluate --genome 0,0,0,0,0,0,0,0,0,1.5");
  EXPECT_EQ(big.status, 2);
  EXPECT_NE(big.out.find("[-1, 1]"), std::string::npos) << big.out;
  EXPECT_EQ(run("evaluate").status, 2);
}

TEST(Cli, BadConfigNamesTheField) {
  const auto unknown = run("evaluate " + kGenome + " --set sim.no_such_field=1");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.out.find("no_such_field"), std::string::npos) << unknown.out;
  const auto range = run("evaluate " + kGenome + " --set sim.evaluation_steps=0");
  EXPECT_EQ(range.status, 2);
  EXPECT_NE(range.out.find("evaluation_steps"), std::string::npos) << range.out;
  const auto missing = run("evaluate " + kGenome + " --config /nonexistent/x.textproto");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.out.find("/nonexistent/x.textproto"), std::string::npos) << missing.out;
}

TEST(Cli, UnknownOptionsAndCommandsFail) {
  EXPECT_EQ(run("evaluate " + kGenome + " --bogus").status, 2);
  EXPECT_EQ(run("frobnicate").status, 2);
}

TEST(Cli, TraceWritesOneRowPerRobotPerStep) {
  const std::string path = ::testing::TempDir() + "/adea_trace.csv";
  const auto r = run("evaluate " + kGenome + " --seed 3 --json --trace " + path);
  ASSERT_EQ(r.status, 0) << r.out;
  adea::proto::EvaluationReport report;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(r.out, &report).ok());
  std::ifstream in(path);
  std::string line;
  int rows = -1; // the header
  while (std::getline(in, line)) {
    ++rows;
  }
  EXPECT_EQ(rows, static_cast<int>(report.steps_run()) * 4);
}

TEST(Cli, EvolveJsonIsTheSameAtOneAndTwoThreads) {
  const std::string args = "evolve --generations 4 --seed 5 --set sim.evaluation_steps=200 --json";
  const auto one = run(args + " --threads 1");
  const auto two = run(args + " --threads 2");
  ASSERT_EQ(one.status, 0) << one.out;
  adea::proto::EvolveReport a, b;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(one.out, &a).ok()) << one.out;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(two.out, &b).ok()) << two.out;
  a.clear_threads();
  b.clear_threads();
  EXPECT_EQ(a.SerializeAsString(), b.SerializeAsString());
  ASSERT_EQ(a.generations_size(), 4);
  EXPECT_EQ(a.best_genome_size(), 10);
  for (const char* field : {"\"generations\"", "\"generation\"", "\"best\"", "\"mean\"",
                            "\"virtual_time_s\"", "\"best_genome\""}) {
    EXPECT_NE(one.out.find(field), std::string::npos) << field;
  }
}

TEST(Cli, EvolvePrintsAGenomeThatEvaluateAccepts) {
  const auto r = run("evolve --generations 2 --seed 5 --set sim.evaluation_steps=200");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto at = r.out.find("--genome ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::string genome_arg = r.out.substr(at, r.out.find('\n', at) - at);
  EXPECT_EQ(run("evaluate " + genome_arg).status, 0);
}

// --- bad input: exit 2 with a message naming it, before anything runs ---

// Each value overflows what it becomes (a job's cost or a timer in the runtime's int64
// nanoseconds; a tick that rounds to 0 ns, or one that makes a run last hours).
TEST(Cli, DurationsThatOverflowTheClockAreRefusedUpFront) {
  const auto rate = run("evolve --generations 2 --set ga.sim_rate_steps_per_s=1e-30");
  EXPECT_EQ(rate.status, 2) << rate.out;
  EXPECT_TRUE(has(rate.out, "bad configuration: ga.sim_rate_steps_per_s: 1e-30")) << rate.out;
  const std::string swarm =
      "swarm --robots 2 --generations 1 --quiet --out " + fresh_dir("adea_ticks") + "/d --set ";
  for (const std::string bad :
       {"world.tick_s=1e-10", "world.tick_s=1e-6", "world.ir_message_air_time_s=1e-10",
        "ga.sim_rate_steps_per_s=1e-30"}) {
    const auto r = run(swarm + bad);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.out;
    EXPECT_TRUE(has(r.out, "bad configuration: " + bad.substr(0, bad.find('=')))) << r.out;
  }
  // tick_s / speed is a tick's wall period: 4e298 s is no duration a clock holds.
  const auto speed = run("world --listen 127.0.0.1:0 --speed 1e-300");
  EXPECT_EQ(speed.status, 2) << speed.out;
  EXPECT_TRUE(has(speed.out, "--speed: expected a number in [0.001, 1000], got '1e-300'"))
      << speed.out;
  // adea swarm's --speed is the real clock's, checked alike; under the virtual clock it is
  // refused, not ignored.
  const std::string swarm_dir = fresh_dir("adea_swarm_speed");
  const auto swarm_speed =
      run("swarm --clock real --speed 1e-300 --robots 2 --generations 1 --out " + swarm_dir);
  EXPECT_EQ(swarm_speed.status, 2) << swarm_speed.out;
  EXPECT_TRUE(has(swarm_speed.out, "--speed: expected a number in [0.001, 1000], got '1e-300'"))
      << swarm_speed.out;
  const auto virtual_speed = run("swarm --speed 2 --robots 2 --generations 1 --out " + swarm_dir);
  EXPECT_EQ(virtual_speed.status, 2) << virtual_speed.out;
  EXPECT_TRUE(has(virtual_speed.out, "--speed is for --clock real")) << virtual_speed.out;
  EXPECT_FALSE(std::filesystem::exists(swarm_dir + "/results.sqlite"));
}

// The arena-fit check is a function of the config and N: the database is not even created.
TEST(Cli, RobotsThatDoNotFitAreRefusedBeforeAnythingIsBuilt) {
  const std::string dir = fresh_dir("adea_crowd");
  const auto swarm = run("swarm --robots 100000 --generations 1 --quiet --out " + dir);
  EXPECT_EQ(swarm.status, 2) << swarm.out;
  EXPECT_TRUE(has(swarm.out, "100000 bodies of radius 35 mm do not fit")) << swarm.out;
  EXPECT_FALSE(fs::exists(fs::path(dir) / "results.sqlite"));
  const auto world = run("world --listen 127.0.0.1:0 --robots 100000");
  EXPECT_EQ(world.status, 2) << world.out;
  EXPECT_TRUE(has(world.out, "100000 bodies of radius 35 mm do not fit")) << world.out;
}

// `adea experiment` checks every group size and its generations before the first run.
TEST(Cli, ExperimentChecksEveryPointBeforeItsFirstRun) {
  const std::string dir = fresh_dir("adea_exp_checked");
  const std::string head = "base { sim { evaluation_steps: 50 } ";
  const std::string tail = "runs_per_point: 1 generations: 1 seed: 1\n";
  for (const auto& [text, field] : std::vector<std::pair<std::string, std::string>>{
           {head + "} group_sizes: [1, 1000] " + tail, "world.arena_diameter_mm"},
           {head + "ga { sim_rate_steps_per_s: 1e-30 } } group_sizes: [1] " + tail,
            "ga.sim_rate_steps_per_s"}}) {
    const std::string file = dir + "/e.textproto", out = dir + "/out";
    std::ofstream(file) << text;
    fs::remove_all(out);
    const auto r = run("experiment " + file + " --quiet --out " + out);
    EXPECT_EQ(r.status, 2) << text << ": " << r.out;
    EXPECT_TRUE(has(r.out, "bad configuration: " + field)) << r.out;
    EXPECT_FALSE(fs::exists(fs::path(out) / "results.sqlite")) << text;
  }
}

// --set sets the one field it names, with a value of that field's type: never structure.
TEST(Cli, SetTakesOneValueOfTheFieldsType) {
  for (const std::string bad :
       {"'sim.evaluation_steps=50 } ga { population_size: 1'",
        "'sim.fitness=FITNESS_AVERAGE_OF_PRODUCTS evaluation_steps: 7'",
        "'sim.sensor_table_csv=\"a.csv\" } sim { evaluation_steps: 7'", "sim.evaluation_steps=1e3",
        "sim.evaluation_steps=-1", "sim.motor_bias=1e39", "sim.motor_bias=nan", "sim.fitness=2",
        "sim=5", "sim.sensor_table=1", "sim.evaluation_steps.x=1", "sim.nope=1", "nope=1", "=1",
        "sim.clones"}) {
    const auto r = run("evaluate " + kGenome + " --set " + bad);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.out;
    EXPECT_TRUE(has(r.out, "bad configuration: --set")) << bad << ": " << r.out;
  }
  const auto fields = run("evaluate " + kGenome + " --set sim.nope=1");
  EXPECT_TRUE(has(fields.out, "sim has no field 'nope' (its fields: arena_diameter_mm,"))
      << fields.out;
  // Numbers, enum names and strings, bare or quoted, as the field's type reads them.
  const std::string table = fresh_dir("adea_set_table") + "/t.csv";
  std::ofstream(table) << "0,4000\n20,100\n";
  for (const std::string& csv : {table, "'\"" + table + "\"'"}) {
    const auto r = run("evaluate " + kGenome +
                       " --json --set sim.evaluation_steps=40 --set sim.motor_bias=0.25 --set "
                       "sim.fitness=FITNESS_AVERAGE_OF_PRODUCTS --set sim.sensor_table_csv=" +
                       csv);
    ASSERT_EQ(r.status, 0) << csv << ": " << r.out;
    adea::proto::EvaluationReport report;
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(r.out, &report).ok()) << r.out;
    EXPECT_EQ(report.evaluation_steps(), 40u);
    EXPECT_EQ(report.fitness_reading(), "average_of_products");
  }
  const auto missing = run("evaluate " + kGenome + " --set sim.sensor_table_csv=/nonexistent.csv");
  EXPECT_EQ(missing.status, 2) << missing.out;
  EXPECT_TRUE(has(missing.out, "'/nonexistent.csv'")) << missing.out;
}

// evaluate uses only sim.*: the rest is checked as the other commands check it, and named.
TEST(Cli, EvaluateChecksTheFieldsItIgnoresAndNamesThem) {
  for (const std::string bad : {"ga.population_size=1", "world.tick_s=100"}) {
    const auto r = run("evaluate " + kGenome + " --set " + bad);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.out;
    EXPECT_TRUE(has(r.out, "bad configuration: " + bad.substr(0, bad.find('=')))) << r.out;
  }
  const auto r = run_split("evaluate " + kGenome +
                           " --json --set ga.mutation_rate=0.2 --set world.ir_range_mm=200");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_TRUE(has(r.err, "warning: ignoring ga.mutation_rate, world.ir_range_mm: evaluate uses "
                         "only sim.* fields"))
      << r.err;
  adea::proto::EvaluationReport report; // stdout is still one JSON object
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(r.out, &report).ok()) << r.out;
  EXPECT_EQ(run_split("evaluate " + kGenome + " --set sim.evaluation_steps=40").err, "");
}

TEST(Cli, ConfigThatIsADirectoryIsRefused) {
  const std::string dir = fresh_dir("adea_config_dir");
  for (const std::string& args : {"evaluate " + kGenome + " --config " + dir,
                                  "experiment " + dir + " --out " + dir + "/out"}) {
    const auto r = run(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.out;
    EXPECT_TRUE(has(r.out, "cannot read '" + dir + "': it is a directory")) << r.out;
  }
}

TEST(Cli, GenomeWeightsBeyondAFloatAreOutOfRangeNotNaN) {
  for (const char* big : {"1e309", "-1e39", "inf"}) {
    const auto r = run(std::string("evaluate --genome 0,0,0,0,0,0,0,0,0,") + big);
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_TRUE(has(r.out, std::string("weight 10 must lie in [-1, 1], is ") + big)) << r.out;
  }
  EXPECT_EQ(run("evaluate --genome 1e-50,0,0,0,0,0,0,0,0,-1e-400").status, 0); // 0, as written
  EXPECT_TRUE(has(run("evaluate --genome 0,0,0,0,0,0,0,0,0,nan").out, "is not a number"));
}

// A positional argument is any argument not starting with "--", and any after "--".
TEST(Cli, PositionalsOfAnyLength) {
  const std::string dir = fresh_dir("adea_positional");
  for (const std::string name : {"E", "E2", "-x", "--odd"}) {
    const std::string path = dir + "/" + name;
    const auto r = run("export " + std::string(name.rfind("--", 0) == 0 ? "-- " : "") + path);
    EXPECT_EQ(r.status, 2) << name << ": " << r.out;
    EXPECT_TRUE(has(r.out, path + "/results.sqlite: no such file")) << r.out;
  }
  EXPECT_TRUE(has(run("export a b").out, "unexpected argument 'b'"));
}

// What is not a results database is refused, as SQLite refuses what is not a database.
TEST(Cli, ExportAndPlotRefuseWhatIsNotAResultsDatabase) {
  const std::string empty = fresh_dir("adea_db_empty"), junk = fresh_dir("adea_db_junk");
  std::ofstream(empty + "/results.sqlite").flush(); // 0 bytes: an empty SQLite database
  std::ofstream(junk + "/results.sqlite") << std::string(4096, 'x');
  for (const char* command : {"export", "plot"}) {
    const auto e = run(std::string(command) + " " + empty + " --to " + empty + "/to");
    EXPECT_EQ(e.status, 2) << e.out;
    EXPECT_TRUE(has(e.out, empty + "/results.sqlite: not a results database (it holds no tables)"))
        << e.out;
    const auto j = run(std::string(command) + " " + junk + " --to " + junk + "/to");
    EXPECT_EQ(j.status, 2) << j.out;
    EXPECT_TRUE(has(j.out, junk + "/results.sqlite: cannot list the tables: file is not a "
                                  "database"))
        << j.out;
    EXPECT_FALSE(has(j.out, "Traceback")) << j.out;
    EXPECT_FALSE(fs::exists(empty + "/to")) << command;
  }
}

// The path reaches SQLite as a URI: a '?' in it is part of the path, not a query.
TEST(Cli, PlotReadsTheDatabaseItIsGivenWhateverItsName) {
  const std::string parent = fresh_dir("adea_plot_uri"), dir = parent + "/pq?a";
  std::ofstream(parent + "/e.textproto")
      << "base { sim { evaluation_steps: 50 } } group_sizes: [1] runs_per_point: 1 "
         "generations: 2 seed: 1\n";
  const auto made = run("experiment " + parent + "/e.textproto --quiet --out '" + dir + "'");
  ASSERT_EQ(made.status, 0) << made.out;
  const auto r = run("plot '" + dir + "'");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(fs::exists(dir + "/figures/fig2_fitness.png")) << r.out;
  EXPECT_TRUE(fs::exists(dir + "/figures/fig4_reality_gap.png")) << r.out;
  EXPECT_FALSE(fs::exists(parent + "/pq")); // the URI's path up to '?', opened and created
}

TEST(Cli, HelpListsEveryOption) {
  const auto r = run("evolve --help");
  EXPECT_EQ(r.status, 0);
  for (const char* o : {"--generations", "--seed", "--threads", "--config", "--set", "--json"}) {
    EXPECT_NE(r.out.find(o), std::string::npos) << o;
  }
}

// --- output folders ---

namespace fs = std::filesystem;
using adea::test_support::snapshot;

// A fresh folder under the temporary directory, removed at the end of the test.
class Folder {
public:
  explicit Folder(const std::string& name)
      : path_(fs::temp_directory_path() / ("adea_cli_" + std::to_string(getpid()) + "_" + name)) {
    fs::remove_all(path_);
  }
  ~Folder() { fs::remove_all(path_); }
  Folder(const Folder&) = delete;
  Folder& operator=(const Folder&) = delete;
  const fs::path& path() const { return path_; }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

private:
  fs::path path_;
};

// A small swarm; `robots`, `generations`, `seed` and `more` change it.
std::string small_swarm(const std::string& robots = "2", const std::string& generations = "2",
                        const std::string& seed = "3", const std::string& more = "") {
  return "swarm --robots " + robots + " --generations " + generations + " --seed " + seed +
         " --set sim.evaluation_steps=100 --quiet" + more;
}
const std::string kSmallSwarm = small_swarm();

TEST(Cli, SwarmRefusesUnusableFolders) {
  const Folder f("unusable");
  fs::create_directories(f.path());
  const auto empty = run(kSmallSwarm + " --out ''");
  EXPECT_EQ(empty.status, 2) << empty.out;
  EXPECT_TRUE(has(empty.out, "--out: an empty path names no folder")) << empty.out;
  std::ofstream(f / "file") << "mine";
  const auto file = run(kSmallSwarm + " --out " + (f / "file"));
  EXPECT_EQ(file.status, 2) << file.out;
  EXPECT_TRUE(has(file.out, "is not a folder")) << file.out;
  const auto through = run(kSmallSwarm + " --out " + (f / "file") + "/sub");
  EXPECT_EQ(through.status, 2) << through.out;
  EXPECT_TRUE(has(through.out, "cannot create the folder")) << through.out;
  const auto unwritable = run(kSmallSwarm + " --out /proc/1"); // not even root writes there
  EXPECT_EQ(unwritable.status, 2) << unwritable.out;
  EXPECT_TRUE(has(unwritable.out, "cannot write in the folder /proc/1")) << unwritable.out;
  EXPECT_EQ(adea::test_support::file_text(f / "file"), "mine");
}

TEST(Cli, SwarmRefusesAFolderInUseNamingThePid) {
  const Folder f("in_use");
  adea::test_support::ForeignLock lock(f.path());
  ASSERT_TRUE(lock.held());
  const auto before = snapshot(f.path());
  const auto r = run(kSmallSwarm + " --out " + f.path().string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_TRUE(has(r.out, "in use by another adea run (pid " + std::to_string(getpid()) + ")"))
      << r.out;
  EXPECT_EQ(snapshot(f.path()), before);
}

// The same command again on a finished run: nothing to do, exit 0, no byte changed. Any other
// run on that folder: exit 2, naming what differs, no byte changed.
TEST(Cli, SwarmOnAFinishedRunsFolder) {
  const Folder f("finished");
  const std::string out = " --out " + f.path().string();
  const auto first = run(kSmallSwarm + out);
  ASSERT_EQ(first.status, 0) << first.out;
  const auto before = snapshot(f.path());
  const auto again = run(kSmallSwarm + out);
  EXPECT_EQ(again.status, 0) << again.out;
  EXPECT_TRUE(has(again.out, "already holds this whole run: nothing to do")) << again.out;
  EXPECT_EQ(snapshot(f.path()), before);
  // The default thinning given explicitly is the same run (the same meta config).
  const auto explicit_default = run(kSmallSwarm + out + " --poses-every 1");
  EXPECT_EQ(explicit_default.status, 0) << explicit_default.out;
  EXPECT_TRUE(has(explicit_default.out, "nothing to do")) << explicit_default.out;
  EXPECT_EQ(snapshot(f.path()), before);
  const std::pair<std::string, std::string> others[] = {
      {kSmallSwarm + " --poses-every 2", "meta 'config' differs"},
      {small_swarm("2", "2", "4"), "meta 'seed' is 3, this run's is 4"},
      {small_swarm("3"), "meta 'robots' is 2, this run's is 3"},
      {small_swarm("2", "3"), "meta 'generations' is 2, this run's is 3"},
      {small_swarm("2", "2", "3", " --clock real"), "meta 'clock' is virtual, this run's is real"},
      {small_swarm("2", "2", "3", " --set ga.mutation_rate=0.2"), "meta 'config' differs"},
  };
  for (const auto& [change, why] : others) {
    const auto r = run(change + out);
    EXPECT_EQ(r.status, 2) << change << ": " << r.out;
    EXPECT_TRUE(has(r.out, why)) << change << ": " << r.out;
    EXPECT_EQ(snapshot(f.path()), before) << change;
  }
}

// `adea world` on a free loopback port, for one robot; killed with the test.
class World {
public:
  World() {
    int fds[2];
    if (pipe(fds) != 0) {
      return;
    }
    pid_ = fork();
    if (pid_ == 0) {
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      dup2(fds[1], 1);
      const int null = open("/dev/null", O_WRONLY);
      dup2(null, 2);
      const std::string bin = std::string(ADEA_BIN_DIR) + "/adea";
      execl(bin.c_str(), bin.c_str(), "world", "--listen", "127.0.0.1:0", "--robots", "1", "--seed",
            "3", static_cast<char*>(nullptr));
      _exit(127);
    }
    close(fds[1]);
    std::string line;
    char c = 0;
    for (int waited = 0; waited < 100; ++waited) { // 20 s at most
      pollfd p{fds[0], POLLIN, 0};
      if (poll(&p, 1, 200) <= 0) {
        continue;
      }
      while (read(fds[0], &c, 1) == 1 && c != '\n') {
        line += c;
      }
      break;
    }
    close(fds[0]);
    const auto colon = line.rfind(':', line.find(" robots"));
    if (line.rfind("listening 127.0.0.1:", 0) == 0 && colon != std::string::npos) {
      hal_ = "tcp:127.0.0.1:" + std::to_string(std::atoi(line.c_str() + colon + 1));
    }
  }
  ~World() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  World(const World&) = delete;
  World& operator=(const World&) = delete;
  const std::string& hal() const { return hal_; } // empty: it did not start

private:
  pid_t pid_ = -1;
  std::string hal_;
};

// Every row of `sql` in DIR/results.sqlite, cells as text joined by '|'.
std::vector<std::string> rows(const fs::path& dir, const std::string& sql) {
  std::vector<std::string> out;
  sqlite3* db = nullptr;
  if (sqlite3_open_v2((dir / "results.sqlite").c_str(), &db, SQLITE_OPEN_READONLY, nullptr) ==
      SQLITE_OK) {
    sqlite3_busy_timeout(db, 2000);
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) == SQLITE_OK) {
      while (sqlite3_step(st) == SQLITE_ROW) {
        std::string row;
        for (int i = 0; i < sqlite3_column_count(st); ++i) {
          const auto* t = sqlite3_column_text(st, i);
          if (i > 0) {
            row += '|';
          }
          row += t ? reinterpret_cast<const char*>(t) : "NULL";
        }
        out.push_back(row);
      }
    }
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  return out;
}

long long number(const fs::path& dir, const std::string& sql) {
  const auto r = rows(dir, sql);
  return r.empty() || r[0] == "NULL" ? -1 : std::atoll(r[0].c_str());
}

adea::sim::Genome genome_of(const std::string& text) {
  adea::sim::Genome g{};
  const char* at = text.c_str();
  for (auto& w : g) {
    char* end = nullptr;
    w = std::strtof(at, &end);
    at = *end == ',' ? end + 1 : end;
  }
  return g;
}

TEST(Cli, RobotRefusesUnusableLockedAndOtherKindsOfFolders) {
  const std::string robot = "--id 0 --hal tcp:127.0.0.1:1 --generations 1 --out ";
  const auto empty = adea::test_support::run_program("adea-robot", robot + "''");
  EXPECT_EQ(empty.status, 2) << empty.out;
  EXPECT_TRUE(has(empty.out, "--out: an empty path names no folder")) << empty.out;

  const Folder locked("robot_locked");
  adea::test_support::ForeignLock lock(locked.path());
  ASSERT_TRUE(lock.held());
  const auto in_use = adea::test_support::run_program("adea-robot", robot + locked.path().string());
  EXPECT_EQ(in_use.status, 2) << in_use.out;
  EXPECT_TRUE(has(in_use.out, "(pid " + std::to_string(getpid()) + ")")) << in_use.out;

  const Folder swarm("robot_in_swarm");
  ASSERT_EQ(run(kSmallSwarm + " --out " + swarm.path().string()).status, 0);
  const auto before = snapshot(swarm.path());
  const auto r = adea::test_support::run_program("adea-robot", robot + swarm.path().string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_TRUE(has(r.out, "holds the results of a swarm run (adea swarm), not a robot run's"))
      << r.out;
  EXPECT_EQ(snapshot(swarm.path()), before);
}

// adea-robot killed (SIGKILL) amid its run, then started again with the same folder: it goes on
// from its last recorded generation. The generations are numbered on, each once; its times go on;
// its first new generation evaluates exactly the population the database determines (the last
// recorded generation's members and utilities, selected and mutated by that generation's seeded
// stream; a lone robot hears no genes, so nothing is injected). Another seed is refused.
TEST(Cli, RobotResumesFromItsLastRecordedGeneration) {
  const World world;
  ASSERT_FALSE(world.hal().empty()) << "adea world did not start";
  const Folder f("robot_resume");
  // Everything but --seed and --generations.
  const std::string command = " --id 0 --hal " + world.hal() +
                              " --threads 1 --sim-rate 4000 --set sim.evaluation_steps=100 "
                              "--quiet --out " +
                              f.path().string();
  std::vector<std::string> args = {std::string(ADEA_BIN_DIR) + "/adea-robot"};
  for (std::size_t at = 1; at < command.size();) {
    const auto space = command.find(' ', at);
    args.push_back(command.substr(at, space - at));
    at = space == std::string::npos ? command.size() : space + 1;
  }
  for (const char* a : {"--seed", "5", "--generations", "0"}) { // until killed
    args.emplace_back(a);
  }

  const pid_t robot = fork();
  ASSERT_GE(robot, 0);
  if (robot == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    std::vector<char*> argv;
    for (auto& a : args) {
      argv.push_back(a.data());
    }
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  long long committed = 0;
  for (int i = 0; i < 600 && committed < 2; ++i) { // 30 s at most
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    committed = number(f.path(), "SELECT COUNT(*) FROM generations");
  }
  kill(robot, SIGKILL);
  waitpid(robot, nullptr, 0);
  ASSERT_GE(committed, 2) << "the robot recorded no generations";
  const long long last = number(f.path(), "SELECT MAX(generation) FROM generations");
  ASSERT_EQ(number(f.path(), "SELECT COUNT(*) FROM generations"), last + 1);
  const auto members = rows(f.path(), "SELECT utility, genome FROM evaluations WHERE generation "
                                      "= " +
                                          std::to_string(last) + " ORDER BY member");
  const double last_end = std::atof(
      rows(f.path(), "SELECT t_end FROM generations WHERE generation = " + std::to_string(last))
          .at(0)
          .c_str());

  const auto resumed = adea::test_support::run_program(
      "adea-robot", command + " --seed 5 --generations " + std::to_string(last + 3));
  ASSERT_EQ(resumed.status, 0) << resumed.out;
  EXPECT_EQ(number(f.path(), "SELECT COUNT(*) FROM generations"), last + 3);
  EXPECT_EQ(number(f.path(), "SELECT COUNT(DISTINCT generation) FROM generations"), last + 3);
  EXPECT_EQ(number(f.path(), "SELECT MAX(generation) FROM generations"), last + 2);
  const double next_start = std::atof(rows(f.path(), "SELECT t_start FROM generations WHERE "
                                                     "generation = " +
                                                         std::to_string(last + 1))
                                          .at(0)
                                          .c_str());
  EXPECT_GE(next_start, last_end) << "the resumed robot's times start over";

  adea::sim::Population population;
  std::vector<float> utilities;
  for (const auto& m : members) {
    utilities.push_back(std::strtof(m.c_str(), nullptr));
    population.push_back(genome_of(m.substr(m.find('|') + 1)));
  }
  const auto params = adea::sim::make_ga_params(adea::proto::GaConfig{});
  adea::sim::Rng rng(adea::sim::derive_seed(5, 0, adea::sim::StreamPurpose::ga_mutation,
                                            static_cast<std::uint32_t>(last)));
  const auto expected = adea::sim::select_and_mutate(params, population, utilities, rng);
  const auto evaluated = rows(f.path(), "SELECT genome FROM evaluations WHERE generation = " +
                                            std::to_string(last + 1) + " ORDER BY member");
  ASSERT_EQ(evaluated.size(), expected.genomes.size());
  for (std::size_t m = 0; m < evaluated.size(); ++m) {
    EXPECT_EQ(genome_of(evaluated[m]), expected.genomes[m]) << "member " << m;
  }
  EXPECT_EQ(number(f.path(), "SELECT COUNT(*) FROM injections"), 0);

  const auto before = snapshot(f.path());
  const auto other = adea::test_support::run_program(
      "adea-robot", command + " --seed 6 --generations " + std::to_string(last + 4));
  EXPECT_EQ(other.status, 2) << other.out;
  EXPECT_TRUE(has(other.out, "meta 'seed' is 5, this run's is 6")) << other.out;
  EXPECT_EQ(snapshot(f.path()), before);
}

} // namespace

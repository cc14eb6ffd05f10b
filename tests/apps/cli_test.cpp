// The command line as a researcher's script sees it: exit codes, error messages, JSON fields.
#include "run_adea.hpp"
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>

#include <google/protobuf/util/json_util.h>

#include "adea/reports.pb.h"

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
Split run_split(const std::string& args) {
  const std::string err_file = testing::TempDir() + "adea_stderr.txt";
  FILE* pipe = popen((std::string(ADEA_BIN_DIR) + "/adea " + args + " 2>" + err_file).c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe != nullptr && std::fgets(buf.data(), buf.size(), pipe) != nullptr) {
    out += buf.data();
  }
  const int status = pipe != nullptr ? pclose(pipe) : -1;
  std::ifstream in(err_file);
  return {status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1, out,
          std::string(std::istreambuf_iterator<char>(in), {})};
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
  std::ifstream in(path);
  const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* field :
       {"\"results\"", "\"name\"", "\"threads\"", "\"evaluations_per_hour\"",
        "\"robot_steps_per_s\"", "\"speedup\"", "\"runtime_overhead\"", "\"peak_rss_mb\""}) {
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
    EXPECT_GT(result.evaluations_per_hour(), 0.0) << result.name();
    EXPECT_GT(result.robot_steps_per_s(), 0.0) << result.name();
    EXPECT_GE(result.repeats(), 3u) << result.name();
    EXPECT_EQ(result.name() == "swarm8", result.virtual_to_wall() > 0.0) << result.name();
  }
  // One swarm (8 robots x 30 generations x 10 evaluations) per thread.
  EXPECT_EQ(swarm_runs_evaluations[1], 2400u);
  EXPECT_EQ(swarm_runs_evaluations[all], 2400u * all);
  for (const char* name : {"bare_full", "bare_mix", "bare_mix_stream", "evolve", "swarm8",
                           "swarm8_db", "swarm8_runs"}) {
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
  EXPECT_FALSE(fs::exists(parent + "/pq")); // the URI's path up to '?', opened and created
}

TEST(Cli, HelpListsEveryOption) {
  const auto r = run("evolve --help");
  EXPECT_EQ(r.status, 0);
  for (const char* o : {"--generations", "--seed", "--threads", "--config", "--set", "--json"}) {
    EXPECT_NE(r.out.find(o), std::string::npos) << o;
  }
}

} // namespace

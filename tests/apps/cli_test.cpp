// The command line as a researcher's script sees it: exit codes, error messages, JSON fields.
#include "run_adea.hpp"
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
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

TEST(Cli, HelpListsEveryOption) {
  const auto r = run("evolve --help");
  EXPECT_EQ(r.status, 0);
  for (const char* o : {"--generations", "--seed", "--threads", "--config", "--set", "--json"}) {
    EXPECT_NE(r.out.find(o), std::string::npos) << o;
  }
}

} // namespace

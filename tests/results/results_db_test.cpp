// The results database: every row type read back exactly with plain SQL, commit boundaries
// surviving a process that dies mid-transaction, appending on reopen, clear errors, and the
// resume helpers (last_generations, delete_run); the background writer (DbWriter) keeping the
// order, writing what is queued, and failing the recorder, hence the run, on a failed write.
// Output folders: the lock (refused while held, never stale after a kill), what a folder may
// hold (refused otherwise, left byte for byte as it was), the recorder resuming by replay (the
// rows end as an uninterrupted run's; a row that differs fails the run), and a resumed GA
// evaluating the population its database determines.
#include "results/results_db.hpp"

#include "results/db_writer.hpp"
#include "results/output_folder.hpp"
#include "results/recorder.hpp"
#include "robot/ga_actor.hpp"
#include "robot/sim_pool.hpp"
#include "runtime/runtime.hpp"
#include "sim/model.hpp"
#include "sim/rng.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "sim/controller.hpp"
#include "tests/results/folder_snapshot.hpp"
#include "tests/results/sqlite_rows.hpp"

namespace adea::results {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test, removed afterwards.
class ResultsDbTest : public ::testing::Test {
protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("adea_results_db_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string dir() const { return (dir_ / "out").string(); }
  std::string file() const { return (dir_ / "out" / ResultsDb::kFileName).string(); }
  fs::path dir_;
};

// Read-only view of the file through the sqlite3 C API, independent of ResultsDb, with typed
// cells (SqliteRows, which it extends, gives them as strings).
class Reader : public test_support::SqliteRows {
public:
  using SqliteRows::SqliteRows;

  struct Row {
    std::vector<sqlite3_value*> cells; // owned copies
    double d(int i) const { return sqlite3_value_double(cells[i]); }
    std::int64_t i(int i) const { return sqlite3_value_int64(cells[i]); }
    std::string s(int i) const {
      const auto* t = sqlite3_value_text(cells[i]);
      return t ? reinterpret_cast<const char*>(t) : "<null>";
    }
    int type(int i) const { return sqlite3_value_type(cells[i]); }
  };
  struct Rows {
    std::vector<Row> rows;
    ~Rows() {
      for (auto& r : rows) {
        for (auto* v : r.cells) {
          sqlite3_value_free(v);
        }
      }
    }
    std::size_t size() const { return rows.size(); }
    const Row& operator[](std::size_t i) const { return rows.at(i); }
  };

  Rows query(const std::string& sql) {
    Rows out;
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) {
      ADD_FAILURE() << sql << ": " << sqlite3_errmsg(db_);
      return out;
    }
    int rc;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
      Row row;
      for (int c = 0; c < sqlite3_column_count(s); ++c) {
        row.cells.push_back(sqlite3_value_dup(sqlite3_column_value(s, c)));
      }
      out.rows.push_back(std::move(row));
    }
    if (rc != SQLITE_DONE) {
      ADD_FAILURE() << sql << ": " << sqlite3_errmsg(db_);
    }
    sqlite3_finalize(s);
    return out;
  }
  std::int64_t count(const std::string& table_and_where) {
    const auto r = query("SELECT COUNT(*) FROM " + table_and_where);
    return r.size() == 1 ? r[0].i(0) : -1;
  }
};

proto::GenomeMsg genome_of(std::initializer_list<float> genes) {
  proto::GenomeMsg g;
  g.mutable_genes()->Add(genes.begin(), genes.end());
  return g;
}

// A report whose values are not exactly representable in decimal, so any rounding shows.
proto::GenerationReport report(std::uint32_t robot, std::uint32_t generation, int members = 3) {
  proto::GenerationReport r;
  r.set_robot(robot);
  r.set_generation(generation);
  r.set_t_start_s(100.0 * generation + 1.0 / 3.0);
  r.set_t_end_s(100.0 * (generation + 1) + 0.1);
  std::uint64_t steps = 0;
  float best = -1.0f;
  double sum = 0.0;
  for (int m = 0; m < members; ++m) {
    auto* o = r.add_outcomes();
    o->set_index(static_cast<std::uint32_t>(m));
    o->set_utility(0.1f * static_cast<float>(m + 1) + 1e-7f * static_cast<float>(robot));
    o->set_steps_run(1500u - 7u * static_cast<std::uint32_t>(m));
    o->set_aborted(m == 1);
    steps += o->steps_run();
    best = std::max(best, o->utility());
    sum += o->utility();
    *r.add_genomes() = genome_of({1.0f / 3.0f, -0.7f * static_cast<float>(m), 1e-8f,
                                  static_cast<float>(generation) / 7.0f, -1.0f});
    // Member 0 an elite of member 2, member 1 a child of member 0, the rest injected.
    auto* origin = r.add_origins();
    origin->set_kind(m == 0   ? proto::MemberOrigin::KIND_ELITE
                     : m == 1 ? proto::MemberOrigin::KIND_CHILD
                              : proto::MemberOrigin::KIND_INJECTED);
    origin->set_parent(m == 0 ? 2 : 0);
  }
  r.set_best_utility(best);
  r.set_mean_utility(static_cast<float>(sum / members));
  *r.mutable_best_genome() = r.genomes(members - 1);
  r.set_simulated_steps(steps);
  return r;
}

proto::Reception reception(double t, std::uint32_t sender, std::uint32_t receiver,
                           std::uint32_t index, float value) {
  proto::Reception r;
  r.set_t_s(t);
  r.set_sender(sender);
  r.set_receiver(receiver);
  r.set_gene_index(index);
  r.set_value(value);
  return r;
}

proto::Injection injection(std::uint32_t robot, std::uint32_t generation) {
  proto::Injection in;
  in.set_t_s(123.456789012345 + generation);
  in.set_robot(robot);
  in.set_generation(generation);
  *in.mutable_genome() = genome_of({0.1f, -0.2f, 0.3f});
  in.set_replaced_utility(0.0123456789f);
  in.set_replaced_index(4);
  in.set_genes_heard(2);
  // Gene 0 heard from robot 2, gene 1 the robot's own, gene 2 heard from robot 7.
  for (const auto& [heard, sender, t] : {std::tuple{true, 2u, 12.5}, std::tuple{false, 0u, 0.0},
                                         std::tuple{true, 7u, 1.0 / 3.0 + generation}}) {
    auto* source = in.add_sources();
    source->set_heard(heard);
    source->set_sender(sender);
    source->set_t_s(t);
  }
  return in;
}

std::vector<float> parse_genome(const std::string& text) {
  std::vector<float> out;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const auto comma = text.find(',', pos);
    out.push_back(std::strtof(text.substr(pos, comma - pos).c_str(), nullptr));
    if (comma == std::string::npos) {
      break;
    }
    pos = comma + 1;
  }
  return out;
}

void expect_genome(const std::string& text, const proto::GenomeMsg& genome) {
  const auto parsed = parse_genome(text);
  ASSERT_EQ(parsed.size(), static_cast<std::size_t>(genome.genes_size())) << text;
  for (int i = 0; i < genome.genes_size(); ++i) {
    EXPECT_EQ(parsed[static_cast<std::size_t>(i)], genome.genes(i)) << text << " gene " << i;
  }
}

TEST(ResultsDbFormat, GenomeIsNineSignificantDigitsLikeEvaluateTakes) {
  EXPECT_EQ(format_genome(genome_of({0.5f, -1.0f, 0.1f, 0.0f})), "0.5,-1,0.100000001,0");
  EXPECT_EQ(format_genome(genome_of({})), "");
  // The same text as sim::format_genome, the form `adea evaluate --genome` reads.
  sim::Genome g{};
  for (int i = 0; i < sim::kGenomeLength; ++i) {
    g[static_cast<std::size_t>(i)] = std::sin(static_cast<float>(i) * 1.7f) * 0.999f;
  }
  proto::GenomeMsg msg;
  msg.mutable_genes()->Add(g.begin(), g.end());
  EXPECT_EQ(format_genome(msg), sim::format_genome(g));
}

TEST_F(ResultsDbTest, GenerationAndEvaluationsRoundTripExactly) {
  const auto r = report(3, 7);
  {
    auto db = ResultsDb::open(dir());
    db.add_generation(0, r);
    db.commit();
  }
  Reader rd(file());
  const auto g = rd.query("SELECT run, robot, generation, best_utility, mean_utility, best_genome, "
                          "t_start, t_end, simulated_steps, aborted_evaluations FROM generations");
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g[0].i(0), 0);
  EXPECT_EQ(g[0].i(1), 3);
  EXPECT_EQ(g[0].i(2), 7);
  EXPECT_EQ(g[0].type(3), SQLITE_FLOAT);
  EXPECT_EQ(g[0].d(3), static_cast<double>(r.best_utility()));
  EXPECT_EQ(g[0].d(4), static_cast<double>(r.mean_utility()));
  EXPECT_EQ(g[0].s(5), format_genome(r.best_genome()));
  expect_genome(g[0].s(5), r.best_genome());
  EXPECT_EQ(g[0].type(6), SQLITE_FLOAT);
  EXPECT_EQ(g[0].d(6), r.t_start_s());
  EXPECT_EQ(g[0].d(7), r.t_end_s());
  EXPECT_EQ(g[0].i(8), static_cast<std::int64_t>(r.simulated_steps()));
  EXPECT_EQ(g[0].i(9), 1); // member 1 aborted

  const auto e = rd.query("SELECT run, robot, generation, member, utility, steps_run, aborted, "
                          "genome FROM evaluations ORDER BY member");
  ASSERT_EQ(e.size(), 3u);
  for (int m = 0; m < 3; ++m) {
    const auto& row = e[static_cast<std::size_t>(m)];
    const auto& o = r.outcomes(m);
    EXPECT_EQ(row.i(0), 0);
    EXPECT_EQ(row.i(1), 3);
    EXPECT_EQ(row.i(2), 7);
    EXPECT_EQ(row.i(3), m);
    EXPECT_EQ(row.type(4), SQLITE_FLOAT);
    EXPECT_EQ(row.d(4), static_cast<double>(o.utility())) << "member " << m;
    EXPECT_EQ(row.i(5), o.steps_run());
    EXPECT_EQ(row.i(6), m == 1 ? 1 : 0);
    expect_genome(row.s(7), r.genomes(m));
  }

  const auto p = rd.query("SELECT run, robot, generation, member, origin, parent FROM parents "
                          "ORDER BY member");
  ASSERT_EQ(p.size(), 3u);
  const char* origins[] = {"elite", "child", "injected"};
  for (int m = 0; m < 3; ++m) {
    const auto& row = p[static_cast<std::size_t>(m)];
    EXPECT_EQ(row.i(0), 0);
    EXPECT_EQ(row.i(1), 3);
    EXPECT_EQ(row.i(2), 7);
    EXPECT_EQ(row.i(3), m);
    EXPECT_EQ(row.s(4), origins[m]) << "member " << m;
  }
  EXPECT_EQ(p[0].i(5), 2);
  EXPECT_EQ(p[1].i(5), 0);
  EXPECT_EQ(p[2].type(5), SQLITE_NULL) << "an injected genome has no parent member";
}

// A report without origins (as from a GA that records none) writes no parents rows; one whose
// origins do not match its outcomes, or name no kind, is refused whole.
TEST_F(ResultsDbTest, OriginsAreOptionalButNeverPartial) {
  auto db = ResultsDb::open(dir());
  auto none = report(0, 0);
  none.clear_origins();
  db.add_generation(0, none);
  auto short_of_one = report(0, 1);
  short_of_one.mutable_origins()->RemoveLast();
  EXPECT_THROW(db.add_generation(0, short_of_one), std::invalid_argument);
  auto unknown = report(0, 2);
  unknown.mutable_origins(1)->set_kind(static_cast<proto::MemberOrigin::Kind>(9));
  EXPECT_THROW(db.add_generation(0, unknown), std::invalid_argument);
  db.commit();
  Reader rd(file());
  EXPECT_EQ(rd.count("generations"), 1);
  EXPECT_EQ(rd.count("evaluations"), 3);
  EXPECT_EQ(rd.count("parents"), 0);
}

// A replay checks the parents rows and the injected genes' senders too: a run whose parentage
// or senders differ is not the run that made the database.
TEST_F(ResultsDbTest, ReplayChecksParentsAndGeneSenders) {
  auto db = ResultsDb::open(dir());
  const auto r = report(1, 4);
  const auto inj = injection(1, 5);
  db.add_generation(0, r);
  db.add_injection(0, inj);
  db.commit();
  EXPECT_TRUE(db.has_generation(0, r));
  EXPECT_TRUE(db.has_injection(0, 0, inj));
  auto other_parent = r;
  other_parent.mutable_origins(1)->set_parent(1);
  EXPECT_FALSE(db.has_generation(0, other_parent));
  auto other_kind = r;
  other_kind.mutable_origins(0)->set_kind(proto::MemberOrigin::KIND_CHILD);
  EXPECT_FALSE(db.has_generation(0, other_kind));
  auto no_origins = r;
  no_origins.clear_origins();
  EXPECT_FALSE(db.has_generation(0, no_origins));
  auto other_sender = inj;
  other_sender.mutable_sources(2)->set_sender(6);
  EXPECT_FALSE(db.has_injection(0, 0, other_sender));
  auto other_time = inj;
  other_time.mutable_sources(0)->set_t_s(12.500000000000002);
  EXPECT_FALSE(db.has_injection(0, 0, other_time));
  auto own = inj;
  own.mutable_sources(0)->set_heard(false);
  EXPECT_FALSE(db.has_injection(0, 0, own));
}

TEST_F(ResultsDbTest, ReceptionsInjectionsAndMetaRoundTripExactly) {
  const auto rec = reception(12.345678901234567, 2, 5, 17, -0.123456791f);
  const auto inj = injection(5, 9);
  {
    auto db = ResultsDb::open(dir());
    db.add_reception(4, rec);
    db.add_injection(4, inj);
    db.set_meta("seed", "42");
    db.set_meta("config", "sim { evaluation_steps: 300 }\n");
    db.set_meta("seed", "43"); // replaces
    db.commit();
  }
  Reader rd(file());
  const auto r = rd.query("SELECT run, t, sender, receiver, gene_index, value FROM receptions");
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].i(0), 4);
  EXPECT_EQ(r[0].d(1), rec.t_s());
  EXPECT_EQ(r[0].i(2), 2);
  EXPECT_EQ(r[0].i(3), 5);
  EXPECT_EQ(r[0].i(4), 17);
  EXPECT_EQ(r[0].type(5), SQLITE_FLOAT);
  EXPECT_EQ(r[0].d(5), static_cast<double>(rec.value()));

  const auto i = rd.query("SELECT run, t, robot, generation, genome, replaced_utility, "
                          "replaced_member, genes_heard FROM injections");
  ASSERT_EQ(i.size(), 1u);
  EXPECT_EQ(i[0].i(0), 4);
  EXPECT_EQ(i[0].d(1), inj.t_s());
  EXPECT_EQ(i[0].i(2), 5);
  EXPECT_EQ(i[0].i(3), 9);
  EXPECT_EQ(i[0].s(4), "0.100000001,-0.200000003,0.300000012");
  expect_genome(i[0].s(4), inj.genome());
  EXPECT_EQ(i[0].d(5), static_cast<double>(inj.replaced_utility()));
  EXPECT_EQ(i[0].i(6), 4);
  EXPECT_EQ(i[0].i(7), 2);
  const auto sources = rd.query("SELECT gene_senders, gene_heard_t FROM injections");
  EXPECT_EQ(sources[0].s(0), "2,,7") << "one field per gene, empty for the robot's own";
  EXPECT_EQ(sources[0].s(1), "12.5,,9.333333333333334")
      << "the shortest text that reads back to the same double";
  EXPECT_EQ(std::strtod("9.333333333333334", nullptr), 1.0 / 3.0 + 9);

  const auto m = rd.query("SELECT key, value FROM meta ORDER BY key");
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].s(0), "config");
  EXPECT_EQ(m[0].s(1), "sim { evaluation_steps: 300 }\n");
  EXPECT_EQ(m[1].s(0), "seed");
  EXPECT_EQ(m[1].s(1), "43");
  EXPECT_EQ(rd.query("PRAGMA journal_mode")[0].s(0), "wal");
}

// The child dies (no destructor, no commit) with rows pending, some of them spilled to the WAL.
TEST_F(ResultsDbTest, ProcessDyingMidTransactionKeepsExactlyTheCommittedRows) {
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    try {
      auto db = ResultsDb::open(dir());
      db.set_meta("seed", "1");
      for (std::uint32_t g = 0; g < 2; ++g) {
        db.add_generation(0, report(0, g));
        db.add_generation(0, report(1, g));
        for (int k = 0; k < 10; ++k) {
          db.add_reception(0, reception(g + k * 0.01, 0, 1, static_cast<std::uint32_t>(k), 0.5f));
        }
        db.commit();
      }
      std::ofstream((dir_ / "committed_wal_size").string())
          << fs::file_size(file() + "-wal") << '\n';
      // Pending: a generation, an injection, a meta change and enough receptions to overflow the
      // page cache, so that uncommitted frames really reach the WAL file.
      db.add_generation(0, report(0, 2));
      db.add_injection(0, injection(0, 2));
      db.set_meta("seed", "2");
      for (int k = 0; k < 60000; ++k) {
        db.add_reception(0, reception(5.0 + k, 1, 0, static_cast<std::uint32_t>(k % 50), 0.25f));
      }
      ::_exit(0); // dies here, with db still open: no destructor, no commit
    } catch (const std::exception& e) {
      std::fprintf(stderr, "child: %s\n", e.what());
    }
    ::_exit(1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  // The pending rows did reach the disk (uncommitted WAL frames), so what follows tests that
  // readers ignore them, not merely that they stayed in the dead process's memory.
  std::uintmax_t committed_wal = 0;
  std::ifstream((dir_ / "committed_wal_size").string()) >> committed_wal;
  ASSERT_GT(committed_wal, 0u);
  EXPECT_GT(fs::file_size(file() + "-wal"), committed_wal + 100000);

  {
    Reader rd(file());
    EXPECT_EQ(rd.query("PRAGMA integrity_check")[0].s(0), "ok");
    EXPECT_EQ(rd.count("generations"), 4);
    EXPECT_EQ(rd.count("generations WHERE generation = 2"), 0);
    EXPECT_EQ(rd.count("evaluations"), 4 * 3);
    EXPECT_EQ(rd.count("receptions"), 20);
    EXPECT_EQ(rd.count("receptions WHERE sender = 1"), 0);
    EXPECT_EQ(rd.count("injections"), 0);
    EXPECT_EQ(rd.query("SELECT value FROM meta WHERE key = 'seed'")[0].s(0), "1");
  }
  // And the run resumes on it.
  auto db = ResultsDb::open(dir());
  const std::map<std::uint32_t, std::uint32_t> expected{{0, 1}, {1, 1}};
  EXPECT_EQ(db.last_generations(0), expected);
  db.add_generation(0, report(0, 2));
  db.commit();
  Reader rd(file());
  EXPECT_EQ(rd.count("generations"), 5);
  EXPECT_EQ(rd.query("PRAGMA integrity_check")[0].s(0), "ok");
}

TEST_F(ResultsDbTest, ReopeningAppendsAndTheDestructorCommits) {
  {
    auto db = ResultsDb::open(dir());
    db.add_generation(0, report(0, 0));
    db.add_reception(0, reception(1.0, 0, 1, 0, 0.5f));
    // no commit: the destructor commits
  }
  {
    Reader rd(file());
    EXPECT_EQ(rd.count("generations"), 1);
  }
  {
    auto db = ResultsDb::open(dir()); // schema exists: kept, not recreated
    db.add_generation(0, report(0, 1));
    db.add_reception(0, reception(2.0, 1, 0, 3, 0.75f));
    db.commit();
  }
  Reader rd(file());
  EXPECT_EQ(rd.count("generations"), 2);
  EXPECT_EQ(rd.count("evaluations"), 6);
  EXPECT_EQ(rd.count("receptions"), 2);
  EXPECT_EQ(rd.query("PRAGMA user_version")[0].i(0), ResultsDb::kSchemaVersion);
}

TEST_F(ResultsDbTest, MovedDatabaseKeepsWorking) {
  auto a = ResultsDb::open(dir());
  a.add_reception(0, reception(1.0, 0, 1, 0, 0.5f));
  ResultsDb b = std::move(a);
  b.add_reception(0, reception(2.0, 0, 1, 1, 0.5f));
  b.commit();
  Reader rd(file());
  EXPECT_EQ(rd.count("receptions"), 2);
}

TEST_F(ResultsDbTest, AFileWhereTheDirectoryShouldBeIsAClearError) {
  fs::create_directories(dir_);
  const std::string blocker = (dir_ / "blocker").string();
  std::ofstream(blocker) << "not a directory";
  for (const std::string& bad : {blocker, blocker + "/sub"}) {
    try {
      (void)ResultsDb::open(bad);
      ADD_FAILURE() << "no error for " << bad;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

TEST_F(ResultsDbTest, AFileThatIsNotADatabaseIsAClearError) {
  fs::create_directories(dir());
  std::ofstream(file()) << std::string(4096, 'x');
  try {
    (void)ResultsDb::open(dir());
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file()), std::string::npos) << what;
    EXPECT_NE(what.find("not a database"), std::string::npos) << what; // SQLite's message
  }
}

TEST_F(ResultsDbTest, ADuplicateGenerationThrowsAndLeavesNoPartialRows) {
  auto db = ResultsDb::open(dir());
  db.add_generation(0, report(0, 0));
  auto dup = report(0, 0, 5);
  EXPECT_THROW(db.add_generation(0, dup), std::runtime_error);
  db.add_generation(0, report(0, 1)); // the transaction is still usable
  db.commit();
  Reader rd(file());
  EXPECT_EQ(rd.count("generations"), 2);
  EXPECT_EQ(rd.count("evaluations"), 6);
}

TEST_F(ResultsDbTest, AReportWhoseGenomesAndOutcomesDisagreeIsRejected) {
  auto db = ResultsDb::open(dir());
  auto r = report(0, 0);
  r.mutable_genomes()->RemoveLast();
  EXPECT_THROW(db.add_generation(0, r), std::invalid_argument);
  auto s = report(0, 0);
  s.mutable_outcomes(2)->set_index(0);
  EXPECT_THROW(db.add_generation(0, s), std::invalid_argument);
  db.commit();
  Reader rd(file());
  EXPECT_EQ(rd.count("generations"), 0);
  EXPECT_EQ(rd.count("evaluations"), 0);
}

void fill_run(ResultsDb& db, std::uint32_t run, std::uint32_t robots, std::uint32_t generations) {
  for (std::uint32_t robot = 0; robot < robots; ++robot) {
    for (std::uint32_t g = 0; g < generations + robot; ++g) {
      db.add_generation(run, report(robot, g));
      db.add_reception(run, reception(g, robot, (robot + 1) % robots, 1, 0.5f));
    }
    db.add_injection(run, injection(robot, 1));
  }
}

TEST_F(ResultsDbTest, DeleteRunRemovesOnlyThatRun) {
  {
    auto db = ResultsDb::open(dir());
    fill_run(db, 0, 2, 2);
    fill_run(db, 1, 3, 2);
    fill_run(db, 2, 2, 1);
    db.set_meta("seed", "9");
    db.commit();
    db.delete_run(1);
    db.commit();
  }
  Reader rd(file());
  for (const char* table : {"generations", "evaluations", "receptions", "injections", "parents"}) {
    EXPECT_EQ(rd.count(std::string(table) + " WHERE run = 1"), 0) << table;
    EXPECT_GT(rd.count(std::string(table) + " WHERE run = 0"), 0) << table;
    EXPECT_GT(rd.count(std::string(table) + " WHERE run = 2"), 0) << table;
  }
  EXPECT_EQ(rd.count("generations WHERE run = 0"), 2 + 3);
  EXPECT_EQ(rd.count("evaluations WHERE run = 2"), 3 * (1 + 2));
  EXPECT_EQ(rd.count("receptions WHERE run = 0"), 2 + 3);
  EXPECT_EQ(rd.count("injections WHERE run = 2"), 2);
  EXPECT_EQ(rd.count("meta"), 1);
}

TEST_F(ResultsDbTest, LastGenerationsPerRobotOfARun) {
  auto db = ResultsDb::open(dir());
  EXPECT_TRUE(db.last_generations(0).empty());
  fill_run(db, 0, 3, 4); // robot r has generations 0 .. 3 + r
  fill_run(db, 1, 1, 9);
  db.add_generation(0, report(7, 0));
  const std::map<std::uint32_t, std::uint32_t> run0{{0, 3}, {1, 4}, {2, 5}, {7, 0}};
  const std::map<std::uint32_t, std::uint32_t> run1{{0, 8}};
  EXPECT_EQ(db.last_generations(0), run0); // pending rows count
  db.commit();
  EXPECT_EQ(db.last_generations(0), run0);
  EXPECT_EQ(db.last_generations(1), run1);
  EXPECT_TRUE(db.last_generations(2).empty());
  db.delete_run(0);
  EXPECT_TRUE(db.last_generations(0).empty());
  EXPECT_EQ(db.last_generations(1), run1);
}

// Every row of one large transaction lands. (How fast is bench_results_db's question.)
TEST_F(ResultsDbTest, HundredThousandReceptionsInOneCommitAllLand) {
  auto db = ResultsDb::open(dir());
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> gene(-1.0f, 1.0f);
  constexpr int kRows = 100000;
  for (int k = 0; k < kRows; ++k) {
    db.add_reception(0, reception(k * 0.031, static_cast<std::uint32_t>(k % 8),
                                  static_cast<std::uint32_t>((k + 1) % 8),
                                  static_cast<std::uint32_t>(k % 50), gene(rng)));
  }
  db.commit();
  Reader rd(file());
  EXPECT_EQ(rd.count("receptions"), kRows);
  EXPECT_EQ(rd.count("receptions WHERE receiver = 0 AND sender = 7"), kRows / 8);
}

// What a generation recorded twice throws, wherever SQLite's error surfaces.
const auto kFailedUniqueWrite =
    ::testing::ThrowsMessage<std::runtime_error>(::testing::HasSubstr("UNIQUE constraint failed"));

// Receptions posted with increasing times come back in that order, all of them, once flushed.
TEST_F(ResultsDbTest, BackgroundWriterAppliesWritesInTheOrderPosted) {
  auto db = std::make_shared<ResultsDb>(ResultsDb::open(dir()));
  constexpr int kRows = 5000;
  DbWriter writer(db);
  for (int k = 0; k < kRows; ++k) {
    writer.post([k](ResultsDb& d) {
      d.add_reception(0, reception(0.001 * k, 0, 1, static_cast<std::uint32_t>(k % 10), 0.5f));
    });
    if (k % 1000 == 999) {
      writer.post([](ResultsDb& d) { d.commit(); });
    }
  }
  writer.flush();
  Reader rd(file());
  const auto rows = rd.query("SELECT t, gene_index FROM receptions ORDER BY rowid");
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(kRows));
  for (int k = 0; k < kRows; ++k) {
    ASSERT_EQ(rows[static_cast<std::size_t>(k)].d(0), 0.001 * k) << "row " << k;
    ASSERT_EQ(rows[static_cast<std::size_t>(k)].i(1), k % 10) << "row " << k;
  }
}

// The first write that throws ends the writing: flush() and every later post() rethrow it, and
// nothing posted after it reaches the file.
TEST_F(ResultsDbTest, BackgroundWriterStopsAtTheFirstFailureAndRethrowsIt) {
  auto db = std::make_shared<ResultsDb>(ResultsDb::open(dir()));
  {
    DbWriter writer(db);
    writer.post([](ResultsDb& d) {
      d.add_generation(0, report(0, 0));
      d.commit();
    });
    writer.post([](ResultsDb& d) { d.add_generation(0, report(0, 0)); }); // a duplicate
    writer.post([](ResultsDb& d) {
      d.add_generation(0, report(0, 1));
      d.commit();
    });
    EXPECT_THAT([&] { writer.flush(); }, kFailedUniqueWrite);
    EXPECT_THROW(writer.post([](ResultsDb& d) { d.commit(); }), std::runtime_error);
    EXPECT_THROW(writer.flush(), std::runtime_error);
  }
  db.reset();
  Reader rd(file());
  EXPECT_EQ(rd.count("generations"), 1);
}

// A write posted with wake reaches the file without a flush: what a killed run keeps depends on
// it. (Bounded wait: the writer thread needs a moment, but not ten seconds.)
TEST_F(ResultsDbTest, BackgroundWriterWritesACommitPostedWithWakeWithoutAFlush) {
  auto db = std::make_shared<ResultsDb>(ResultsDb::open(dir()));
  DbWriter writer(db);
  for (int k = 0; k < 10; ++k) {
    writer.post([k](ResultsDb& d) { d.add_reception(0, reception(0.5 * k, 0, 1, 0, 0.5f)); });
  }
  writer.post([](ResultsDb& d) { d.commit(); }, /*wake=*/true);
  Reader rd(file());
  std::int64_t rows = 0;
  for (int tries = 0; tries < 1000 && rows != 10; ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    rows = rd.count("receptions");
  }
  EXPECT_EQ(rows, 10);
}

// Closing the writer without a flush still writes everything queued, in order.
TEST_F(ResultsDbTest, BackgroundWriterWritesWhatIsQueuedBeforeItCloses) {
  auto db = std::make_shared<ResultsDb>(ResultsDb::open(dir()));
  {
    DbWriter writer(db);
    for (std::uint32_t g = 0; g < 20; ++g) {
      writer.post([g](ResultsDb& d) {
        d.add_generation(0, report(0, g));
        d.commit();
      });
    }
  }
  Reader rd(file());
  EXPECT_EQ(rd.count("generations"), 20);
  EXPECT_EQ(rd.count("evaluations"), 60);
}

// A recorder writing in the background fails as one writing inline would: a write that throws
// (here a generation reported twice) fails the run, at the latest when the recorder waits for its
// writes once every robot has finished.
TEST_F(ResultsDbTest, ARecorderWritingInBackgroundFailsTheRunOnAFailedWrite) {
  auto db = std::make_shared<ResultsDb>(ResultsDb::open(dir()));
  runtime::Runtime rt({.clock = runtime::ClockKind::virtual_time, .threads = 2});
  int reported = 0; // writing inline, the duplicate's handler would fail before reporting it
  const auto recorder = rt.spawn("recorder", [db, &reported] {
    return std::make_unique<Recorder>(RecorderConfig{
        db, 0, 1, [&reported](const proto::GenerationReport&) { ++reported; }, true});
  });
  rt.send(recorder, report(0, 0));
  rt.send(recorder, report(0, 0));
  rt.send(recorder, proto::EvolutionFinished{});
  EXPECT_THAT([&] { rt.run_until_quiescent(); }, kFailedUniqueWrite);
  rt.shutdown();
  EXPECT_EQ(reported, 2) << "the writes were not in the background";
  db.reset();
  Reader rd(file());
  EXPECT_EQ(rd.count("generations"), 1);
}

// --- output folders: the lock ---

using test_support::snapshot;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

fs::path lock_file(const std::string& dir) {
  return fs::path(dir) / FolderLock::kFileName;
}

TEST_F(ResultsDbTest, ASecondLockOnAFolderIsRefusedNamingTheHoldersPid) {
  const auto first = FolderLock::acquire(dir());
  EXPECT_EQ(test_support::file_text(lock_file(dir())), std::to_string(getpid()) + "\n");
  // flock locks belong to an open file, so a second open in the same process is refused too.
  EXPECT_THAT([&] { FolderLock::acquire(dir()); },
              ThrowsMessage<FolderRefused>(
                  HasSubstr("in use by another adea run (pid " + std::to_string(getpid()) + ")")));
}

// The kernel drops a dead process's lock: a killed run leaves its lock file but never a lock,
// and the next run learns that the last one did not end. A run that ends removes the file.
TEST_F(ResultsDbTest, AKilledRunLeavesItsLockFileButNoLock) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const auto lock = FolderLock::acquire(dir());
    kill(getpid(), SIGKILL);
    _exit(1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(test_support::file_text(lock_file(dir())), std::to_string(child) + "\n");
  {
    const auto lock = FolderLock::acquire(dir());
    EXPECT_TRUE(lock.found_unended());
    EXPECT_EQ(test_support::file_text(lock_file(dir())), std::to_string(getpid()) + "\n");
  }
  EXPECT_FALSE(fs::exists(lock_file(dir())));
  EXPECT_FALSE(FolderLock::acquire(dir()).found_unended());
}

// A run that fails (an exception unwinding past its lock) leaves its lock file as a killed one.
TEST_F(ResultsDbTest, AFailedRunKeepsItsLockFile) {
  try {
    const auto lock = FolderLock::acquire(dir());
    throw std::runtime_error("the run failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(fs::exists(lock_file(dir())));
  EXPECT_TRUE(FolderLock::acquire(dir()).found_unended());
}

TEST_F(ResultsDbTest, UnusableFoldersAreRefusedByName) {
  EXPECT_THAT([] { FolderLock::acquire(""); },
              ThrowsMessage<FolderRefused>(HasSubstr("an empty path names no folder")));
  fs::create_directories(dir_);
  const std::string file = (dir_ / "a_file").string();
  std::ofstream(file) << "not a folder";
  EXPECT_THAT([&] { FolderLock::acquire(file); },
              ThrowsMessage<FolderRefused>(HasSubstr(file + " is not a folder")));
  EXPECT_THAT([&] { FolderLock::acquire(file + "/sub"); },
              ThrowsMessage<FolderRefused>(HasSubstr("cannot create the folder " + file)));
  // A folder no one may write in, not even root.
  EXPECT_THAT([] { FolderLock::acquire("/proc/1"); },
              ThrowsMessage<FolderRefused>(HasSubstr("cannot write in the folder /proc/1")));
  EXPECT_EQ(test_support::file_text(file), "not a folder");
}

// --- output folders: what they may hold ---

// An SQLite file at `path` made by another program: `sql` run on it.
void foreign_database(const fs::path& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sql;
  sqlite3_close(db);
}

// What adea did not make is refused, and the folder is left byte for byte as it was.
TEST_F(ResultsDbTest, AFolderHoldingWhatAdeaDidNotMakeIsRefusedUnchanged) {
  struct Case {
    const char* name;
    std::function<void(const fs::path&)> make;
    const char* why;
  };
  const Case cases[] = {
      {"text", [](const fs::path& d) { std::ofstream(d / "results.sqlite") << "my results\n"; },
       "is not an adea results database"},
      {"table",
       [](const fs::path& d) {
         foreign_database(d / "results.sqlite", "CREATE TABLE samples (x); INSERT INTO samples "
                                                "VALUES (1)");
       },
       "holds a table 'samples', which adea does not make"},
      {"newer",
       [](const fs::path& d) {
         foreign_database(d / "results.sqlite", "CREATE TABLE meta (key, value); "
                                                "PRAGMA user_version = 99");
       },
       "was written by a newer adea"},
      {"older", // schema 1: no parents, no gene senders
       [](const fs::path& d) {
         foreign_database(d / "results.sqlite", "CREATE TABLE meta (key, value); INSERT INTO "
                                                "meta VALUES ('seed', '1'); "
                                                "PRAGMA user_version = 1");
       },
       "was written by an older adea (schema version 1"},
      {"older2", // schema 2: parents, or the world record, but not both
       [](const fs::path& d) {
         foreign_database(d / "results.sqlite", "CREATE TABLE meta (key, value); INSERT INTO "
                                                "meta VALUES ('seed', '1'); "
                                                "PRAGMA user_version = 2");
       },
       "was written by an older adea (schema version 2"},
      {"stray_wal", [](const fs::path& d) { std::ofstream(d / "results.sqlite-wal") << "wal"; },
       "results.sqlite-wal is there without results.sqlite"},
      {"journal",
       [](const fs::path& d) {
         ResultsDb::open(d.string()).set_meta("seed", "1");
         std::ofstream(d / "results.sqlite-journal") << "journal";
       },
       "rollback journal"},
      {"lock_dir", [](const fs::path& d) { fs::create_directories(d / "adea.lock"); },
       "not a lock file adea made"},
  };
  for (const auto& c : cases) {
    const fs::path d = dir_ / c.name;
    fs::create_directories(d);
    c.make(d);
    std::ofstream(d / "notes.txt") << "mine";
    const auto before = snapshot(d);
    EXPECT_THAT([&] { FolderClaim::claim(d.string()); },
                ThrowsMessage<FolderRefused>(HasSubstr(c.why)))
        << c.name;
    EXPECT_EQ(snapshot(d), before) << c.name;
  }
}

// Files that are none of adea's are left alone: a folder holding a user's notes is used, and the
// notes are neither read nor changed.
TEST_F(ResultsDbTest, UnrelatedFilesAreLeftAlone) {
  fs::create_directories(dir());
  std::ofstream(fs::path(dir()) / "notes.txt") << "the run for the paper";
  {
    auto claim = FolderClaim::claim(dir());
    EXPECT_FALSE(claim.recorded().has_database);
    EXPECT_FALSE(claim.require_same_run("robots", {{"seed", "1"}}));
  }
  EXPECT_EQ(test_support::file_text(fs::path(dir()) / "notes.txt"), "the run for the paper");
}

// A killed run's folder (database, WAL, index, lock file) is read without changing a byte, and
// another run is refused by the keys that differ; the same run is recognised.
TEST_F(ResultsDbTest, AKilledRunsFolderIsReadWithoutChangingIt) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const auto lock = FolderLock::acquire(dir());
    auto db = ResultsDb::open(dir());
    db.set_meta("seed", "1");
    db.set_meta("robots", "2");
    db.commit();
    db.add_generation(0, report(0, 0));
    db.add_reception(0, reception(1.5, 1, 0, 2, 0.25f));
    db.commit();
    db.add_reception(0, reception(2.5, 1, 0, 3, 0.5f)); // not committed
    kill(getpid(), SIGKILL);
    _exit(1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  const auto before = snapshot(dir());
  ASSERT_TRUE(before.count("results.sqlite-wal") && before.count("results.sqlite-shm") &&
              before.count("adea.lock"))
      << "not a killed run's folder";
  {
    auto claim = FolderClaim::claim(dir());
    EXPECT_TRUE(claim.lock().found_unended());
    const auto& rec = claim.recorded();
    EXPECT_EQ(rec.meta.at("seed"), "1");
    EXPECT_EQ(rec.row_count("generations"), 1u);
    EXPECT_EQ(rec.row_count("evaluations"), 3u);
    EXPECT_EQ(rec.row_count("receptions"), 1u);
    EXPECT_THAT(
        [&] {
          claim.require_same_run("robots", {{"seed", "2"}, {"robots", "2"}});
        },
        ThrowsMessage<FolderRefused>(
            HasSubstr("holds a different swarm run: meta 'seed' is 1, this run's is 2")));
  }
  EXPECT_EQ(snapshot(dir()), before);
  {
    auto claim = FolderClaim::claim(dir());
    EXPECT_TRUE(claim.require_same_run("robots", {{"seed", "1"}, {"robots", "2"}}));
    EXPECT_THAT(
        [&] {
          claim.require_same_run("experiment", {{"experiment", "x"}});
        },
        ThrowsMessage<FolderRefused>(
            HasSubstr("holds the results of a swarm run (adea swarm), not an experiment's")));
  }
  EXPECT_EQ(snapshot(dir()), before);
}

// --- the recorder resuming by replay ---

using Write = std::variant<proto::GenerationReport, proto::Reception, proto::ReceptionBatch,
                           proto::Injection, proto::EvolutionFinished>;

// A run's writes as its recorder gets them: two robots, receptions and an injection between the
// generations, and a reception after the last generation but before the robots finish.
std::vector<Write> two_robot_run() {
  return {report(0, 0),
          reception(1.0, 1, 0, 2, 0.5f),
          report(1, 0),
          reception(2.0, 0, 1, 4, -0.5f),
          injection(0, 1),
          report(0, 1),
          reception(3.0, 1, 0, 5, 0.75f),
          report(1, 1),
          reception(4.0, 0, 1, 6, 0.125f),
          proto::EvolutionFinished{},
          proto::EvolutionFinished{}};
}

// Replays `writes` through a recorder into DIR's database (2 robots), skipping `skip`, keeping
// one reception in `every`, their times moved by `offset_s`.
void record(const std::string& dir, const std::vector<Write>& writes, const ResumeSkip& skip,
            bool background, std::uint32_t every = 1, double offset_s = 0.0) {
  auto db = std::make_shared<ResultsDb>(ResultsDb::open(dir));
  runtime::Runtime rt({.clock = runtime::ClockKind::virtual_time, .threads = background ? 2u : 1u});
  const auto recorder = rt.spawn("recorder", [&] {
    return std::make_unique<Recorder>(
        RecorderConfig{db, 0, 2, {}, background, skip, offset_s, every});
  });
  for (const auto& w : writes) {
    std::visit([&](const auto& m) { rt.send(recorder, m); }, w);
  }
  try {
    rt.run_until_quiescent();
  } catch (...) {
    rt.shutdown();
    throw;
  }
  rt.shutdown();
}

// What a run killed after its `generations`-th generation's commit left: every write up to it
// (one reception in `every`, counted over the run).
ResumeSkip killed_after(const std::string& dir, const std::vector<Write>& writes,
                        std::uint64_t generations, std::uint32_t every = 1) {
  auto db = ResultsDb::open(dir);
  ResumeSkip skip;
  std::uint64_t heard = 0;
  const auto add_reception = [&](const proto::Reception& r) {
    if (heard++ % every == 0) {
      db.add_reception(0, r);
      ++skip.receptions;
    }
  };
  for (const auto& w : writes) {
    if (skip.generations == generations) {
      break;
    }
    if (const auto* g = std::get_if<proto::GenerationReport>(&w)) {
      db.add_generation(0, *g);
      db.commit();
      ++skip.generations;
    } else if (const auto* r = std::get_if<proto::Reception>(&w)) {
      add_reception(*r);
    } else if (const auto* b = std::get_if<proto::ReceptionBatch>(&w)) {
      for (const auto& r : b->receptions()) {
        add_reception(r);
      }
    } else if (const auto* i = std::get_if<proto::Injection>(&w)) {
      db.add_injection(0, *i);
      ++skip.injections;
    }
  }
  return skip;
}

void expect_same_tables(const std::string& a, const std::string& b, const std::string& what) {
  test_support::SqliteRows ra((fs::path(a) / ResultsDb::kFileName).string());
  test_support::SqliteRows rb((fs::path(b) / ResultsDb::kFileName).string());
  for (const char* t : ResultsDb::kTables) {
    const std::string sql = std::string("SELECT * FROM ") + t + " ORDER BY rowid";
    EXPECT_EQ(ra.rows(sql), rb.rows(sql)) << "table " << t << ", " << what;
  }
}

// Killed after any generation, with or without the background writer, the replay ends with the
// uninterrupted run's rows. Killed after the last generation, its final commit (the reception
// after it) may have happened or not: both end the same.
TEST_F(ResultsDbTest, ARecorderResumingByReplayEndsWithTheUninterruptedRows) {
  const auto writes = two_robot_run();
  const std::string whole = (dir_ / "whole").string();
  record(whole, writes, {}, false);
  for (const bool background : {false, true}) {
    for (std::uint64_t g = 1; g <= 4; ++g) {
      const std::string what = "killed after generation " + std::to_string(g) +
                               (background ? ", background writer" : "");
      const std::string d =
          (dir_ / ("killed" + std::to_string(g) + std::to_string(background))).string();
      ResumeSkip skip = killed_after(d, writes, g);
      skip.all_generations = g == 4;
      record(d, writes, skip, background);
      expect_same_tables(whole, d, what);
    }
    const std::string done = (dir_ / ("done" + std::to_string(background))).string();
    record(done, writes, {}, false);
    record(done, writes, {4, 4, 1, true}, background);
    expect_same_tables(whole, done, "finished");
  }
}

// A replay that computes another row than the database holds fails the run, naming it, and
// writes nothing.
TEST_F(ResultsDbTest, ARecorderResumingFailsOnARowThatDiffers) {
  const auto writes = two_robot_run();
  for (const bool background : {false, true}) {
    const std::string d = (dir_ / ("differs" + std::to_string(background))).string();
    const ResumeSkip skip = killed_after(d, writes, 3);
    auto changed = writes;
    std::get<proto::GenerationReport>(changed[2]).set_best_utility(0.75f);
    EXPECT_THAT([&] { record(d, changed, skip, background); },
                ThrowsMessage<std::runtime_error>(HasSubstr(
                    "resume: generation 0 of robot 1, computed again, differs from what")));
    auto fewer = writes;
    fewer.erase(fewer.begin() + 3); // a reception less before the last committed generation
    EXPECT_THAT([&] { record(d, fewer, skip, background); },
                ThrowsMessage<std::runtime_error>(HasSubstr("resume: the number of receptions")));
    Reader rd((fs::path(d) / ResultsDb::kFileName).string());
    EXPECT_EQ(rd.count("generations"), 3);
    EXPECT_EQ(rd.count("receptions"), 2);
  }
}

// --- the recorder taking a tick's receptions in one batch (the in-process world) ---

proto::ReceptionBatch batch_of(std::initializer_list<proto::Reception> receptions) {
  proto::ReceptionBatch b;
  for (const auto& r : receptions) {
    *b.add_receptions() = r;
  }
  return b;
}

// two_robot_run with a batch of receptions between the generations, of 2 or 3 each (so that one
// kept in 3 falls in a batch's first, middle or last place).
std::vector<Write> batched_run() {
  return {report(0, 0),
          batch_of({reception(1.0, 1, 0, 2, 0.5f), reception(1.5, 1, 0, 3, 0.25f)}),
          report(1, 0),
          batch_of({reception(2.0, 0, 1, 4, -0.5f), reception(2.25, 1, 0, 1, 0.0625f),
                    reception(2.5, 0, 1, 7, -1.0f)}),
          injection(0, 1),
          report(0, 1),
          batch_of({reception(3.0, 1, 0, 5, 0.75f), reception(3.5, 0, 1, 0, 0.375f)}),
          report(1, 1),
          batch_of({reception(4.0, 0, 1, 6, 0.125f), reception(4.5, 1, 0, 8, -0.125f),
                    reception(4.75, 0, 1, 9, 1.0f)}),
          proto::EvolutionFinished{},
          proto::EvolutionFinished{}};
}

// The same writes with every batch sent as its receptions one by one.
std::vector<Write> unbatched(const std::vector<Write>& writes) {
  std::vector<Write> out;
  for (const auto& w : writes) {
    if (const auto* b = std::get_if<proto::ReceptionBatch>(&w)) {
      out.insert(out.end(), b->receptions().begin(), b->receptions().end());
    } else {
      out.push_back(w);
    }
  }
  return out;
}

// A batch is recorded as its receptions one by one: the same rows in the same order, the same
// ones kept by receptions_every (counted over the run, across batches), the same time offset.
TEST_F(ResultsDbTest, ARecorderRecordsABatchAsItsReceptionsOneByOne) {
  const auto batched = batched_run();
  const auto single = unbatched(batched);
  for (const bool background : {false, true}) {
    for (const std::uint32_t every : {1u, 3u, 0u}) {
      const std::string what =
          "one in " + std::to_string(every) + (background ? ", background writer" : "");
      const std::string a = (dir_ / ("single" + what)).string();
      const std::string b = (dir_ / ("batched" + what)).string();
      record(a, single, {}, background, every, 100.5);
      record(b, batched, {}, background, every, 100.5);
      expect_same_tables(a, b, what);
      Reader rd((fs::path(b) / ResultsDb::kFileName).string());
      EXPECT_EQ(rd.count("receptions"), every == 1 ? 10 : every == 3 ? 4 : 0) << what;
      EXPECT_EQ(rd.count("receptions WHERE t = 102.75 AND gene_index = 1"), every != 0) << what;
    }
  }
}

// Resumed by replay, a run recording batches ends with the uninterrupted run's rows, killed
// after any generation, one reception in 1 or in 3 kept (the count goes on across the skipped
// batches into the written ones).
TEST_F(ResultsDbTest, ARecorderResumingBatchesEndsWithTheUninterruptedRows) {
  const auto writes = batched_run();
  for (const std::uint32_t every : {1u, 3u}) {
    const std::string whole = (dir_ / ("whole" + std::to_string(every))).string();
    record(whole, writes, {}, false, every);
    for (const bool background : {false, true}) {
      for (std::uint64_t g = 1; g <= 4; ++g) {
        const std::string what = "one in " + std::to_string(every) + ", killed after generation " +
                                 std::to_string(g) + (background ? ", background writer" : "");
        const std::string d = (dir_ / what).string();
        ResumeSkip skip = killed_after(d, writes, g, every);
        skip.all_generations = g == 4;
        record(d, writes, skip, background, every);
        expect_same_tables(whole, d, what);
      }
    }
  }
}

// A database whose receptions end in the middle of a batch the replay computes before the last
// recorded generation: the batch's receptions it holds are checked (one that differs is named),
// the first one it lacks fails the run, and nothing is written.
TEST_F(ResultsDbTest, ARecorderResumingChecksABatchUpToTheRowsItsDatabaseHolds) {
  const auto writes = batched_run();
  auto shorter = writes; // the second batch without its last reception
  std::get<proto::ReceptionBatch>(shorter[3]).mutable_receptions()->RemoveLast();
  for (const bool background : {false, true}) {
    const std::string d = (dir_ / ("lacks" + std::to_string(background))).string();
    const ResumeSkip skip = killed_after(d, shorter, 3);
    ASSERT_EQ(skip.receptions, 4u);
    EXPECT_THAT([&] { record(d, writes, skip, background); },
                ThrowsMessage<std::runtime_error>(HasSubstr(
                    "resume: reception 5, which the database lacks, computed again, differs")));
    if (!background) { // in the background the missing row fails the run before the check does
      auto changed = writes;
      std::get<proto::ReceptionBatch>(changed[3]).mutable_receptions(1)->set_value(0.125f);
      EXPECT_THAT([&] { record(d, changed, skip, background); },
                  ThrowsMessage<std::runtime_error>(
                      HasSubstr("resume: reception 4, computed again, differs from what")));
    }
    Reader rd((fs::path(d) / ResultsDb::kFileName).string());
    EXPECT_EQ(rd.count("generations"), 3);
    EXPECT_EQ(rd.count("receptions"), 4);
  }
}

// The recorder leaves the secondary indexes out while it writes and makes them in its last
// commit: a run killed meanwhile leaves its committed rows without them, a finished one has them.
TEST_F(ResultsDbTest, ARecorderMakesTheIndexesInItsLastCommit) {
  const std::string indexes = "sqlite_master WHERE type = 'index' AND name IN "
                              "('receptions_by_receiver', 'injections_by_robot', "
                              "'instantiations_by_robot')";
  auto db = std::make_shared<ResultsDb>(ResultsDb::open(dir()));
  EXPECT_EQ(Reader(file()).count(indexes), 3) << "open() makes them";
  runtime::Runtime rt({.clock = runtime::ClockKind::virtual_time, .threads = 1});
  const auto recorder = rt.spawn("recorder", [db] {
    return std::make_unique<Recorder>(RecorderConfig{db, 0, 1, {}});
  });
  rt.send(recorder, batch_of({reception(1.0, 1, 0, 2, 0.5f)}));
  rt.send(recorder, report(0, 0));
  rt.run_until_quiescent();
  {
    Reader rd(file());
    EXPECT_EQ(rd.count("generations"), 1);
    EXPECT_EQ(rd.count("receptions"), 1);
    EXPECT_EQ(rd.count(indexes), 0) << "committed with the generation: a killed run's state";
  }
  rt.send(recorder, proto::EvolutionFinished{});
  rt.run_until_quiescent();
  rt.shutdown();
  EXPECT_EQ(Reader(file()).count(indexes), 3);
}

// --- adea-robot's resume: its GA goes on from the last recorded generation ---

// The GA takes back the last recorded generation (members, utilities) and the genome recorded
// as injected into the next one; its first generation evaluates exactly the population those
// rows determine (selection and mutation by that generation's seeded stream, then the injection)
// and is numbered on from them.
TEST_F(ResultsDbTest, AResumedGaEvaluatesThePopulationItsDatabaseDetermines) {
  proto::Config config;
  config.mutable_sim()->set_evaluation_steps(200);
  const auto model = std::make_shared<const sim::Model>(sim::make_model(config.sim()));
  const sim::GaParams params = sim::make_ga_params(config.ga());
  constexpr std::uint64_t kSeed = 7;
  const auto db = std::make_shared<ResultsDb>(ResultsDb::open(dir()));
  const auto evolve = [&](std::uint32_t generations, std::optional<robot::GaResume> resume) {
    runtime::Runtime rt({.clock = runtime::ClockKind::virtual_time, .threads = 1});
    const auto recorder = rt.spawn("recorder", [&] {
      return std::make_unique<Recorder>(RecorderConfig{db, 0, 1, {}});
    });
    const auto pool = rt.spawn(
        "pool", [&] { return std::make_unique<robot::SimPool>(robot::SimPoolConfig{model}); });
    const auto ga = rt.spawn("ga", [&] {
      return std::make_unique<robot::GaActor>(
          robot::GaActorConfig{0, kSeed, params, generations, pool, recorder, {}, {}, resume});
    });
    rt.send(ga, proto::StartEvolution{});
    rt.run_until_quiescent();
    rt.shutdown();
  };
  evolve(3, std::nullopt);
  proto::Injection collected = injection(0, 3); // as if heard at the end of generation 2
  *collected.mutable_genome() =
      genome_of({0.5f, -0.5f, 0.25f, -0.25f, 0.125f, -0.125f, 1.0f, -1.0f, 0.0625f, 0.03125f});
  db->add_injection(0, collected);
  db->commit();

  const auto last = db->last_generation(0, 0);
  ASSERT_TRUE(last.has_value());
  EXPECT_EQ(last->generation, 2u);
  ASSERT_EQ(last->genomes.size(), params.population_size);
  ASSERT_TRUE(last->injected.has_value());
  sim::Rng rng(sim::derive_seed(kSeed, 0, sim::StreamPurpose::ga_mutation, 2));
  auto expected = sim::select_and_mutate(params, last->genomes, last->utilities, rng);
  const std::uint32_t member = sim::inject(expected, *last->injected);

  evolve(5, robot::GaResume{last->generation, last->genomes, last->utilities, last->injected});
  Reader rd(file());
  EXPECT_EQ(rd.count("generations WHERE robot = 0"), 5);
  EXPECT_EQ(rd.count("generations WHERE generation = 3"), 1);
  const auto rows = rd.query("SELECT member, genome FROM evaluations WHERE generation = 3 "
                             "ORDER BY member");
  ASSERT_EQ(rows.size(), params.population_size);
  for (std::uint32_t m = 0; m < params.population_size; ++m) {
    const auto genome = parse_genome(rows[m].s(1));
    EXPECT_EQ(genome, std::vector<float>(expected.genomes[m].begin(), expected.genomes[m].end()))
        << "member " << m << (m == member ? " (the injected genome)" : "");
  }
}

} // namespace
} // namespace adea::results

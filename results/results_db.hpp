#pragma once
// The results database of a run: DIR/results.sqlite, the one file a researcher needs to redo every
// figure without rerunning. A plain class, not an actor: whoever owns it
// (the swarm's recorder) calls it from one thread at a time; it is not thread-safe.
//
// Writing is transactional. Every add_* and set_meta goes into one open transaction that commit()
// closes; a process killed at any instant leaves a valid file holding exactly the rows of the
// transactions committed before it died (WAL journal, synchronous=NORMAL: durable against a killed
// process; an operating-system crash or power cut may lose the last commits, never the file).
// Call commit() at every point the run has "reported" something, e.g. after each generation.
//
// Schema (the table and column names are a contract with researchers' scripts; see the README).
// Every table but meta carries `run`: 0 for a single `adea swarm` run, the experiment's run
// number for `adea experiment`. Utilities, genes and virtual times are stored as REAL (double),
// exactly the float/double the run computed. Genomes are TEXT: comma-separated %.9g floats, the
// form `adea evaluate --genome` takes, which round-trips every float exactly.
//
//   generations(run, robot, generation, best_utility, mean_utility, best_genome, t_start, t_end,
//               simulated_steps, aborted_evaluations)       PK (run, robot, generation)
//   evaluations(run, robot, generation, member, utility, steps_run, aborted, genome)
//                                                            PK (run, robot, generation, member)
//   receptions(run, t, sender, receiver, gene_index, value)  index (run, receiver, t); by sender
//                                                            is a scan (an index costs ~1/3 more
//                                                            per insert, the busiest table); the
//                                                            indexes are made at a recorder's
//                                                            end (defer_indexes)
//   injections(run, t, robot, generation, genome, replaced_utility, replaced_member, genes_heard,
//              gene_senders, gene_heard_t)                   index (run, robot, generation)
//        gene_senders, gene_heard_t: per gene, comma-separated, the robot the uploaded gene was
//        last heard from and when; empty fields for the genes filled from the robot's own genome
//   parents(run, robot, generation, member, origin, parent)  PK (run, robot, generation, member)
//        where each evaluated genome came from: origin initial | elite | child | injected;
//        parent, for an elite or a child, its member in generation - 1 (NULL otherwise)
//   instantiations(run, robot, generation, genome, t_start, t_end, cycles, embedded_utility,
//                  world_V, world_dv, world_p, world_fitness, world_contacts, world_contact_ticks,
//                  distance_mm, final, grounded_member, grounded_from, grounded_to)
//                                                            index (run, robot, generation)
//        one row per instantiation that drove at least one SPI cycle (proto::InstantiationRecord);
//        world_contacts, world_contact_ticks, distance_mm NULL where no world told them,
//        grounded_* NULL unless ga.grounding replaced that member's utility
//   poses(run, robot, tick_first, t_first, dt, samples, every, encoding, data)
//        one row per robot per block of the world record; data: results/pose_codec.hpp
//   contacts(run, robot, other, tick_first, tick_last, t_first, t_last)
//        one row per contact episode of a body (other: the body's id, -1 the wall); a pair of
//        bodies has one row for each
//   meta(key PRIMARY KEY, value)                             config, seed, robots, version, ...
//   runs(run PRIMARY KEY, point, replicate, group_size, seed, param, value, status)
//        `adea experiment`'s plan: one row per swarm run; status pending | running | done; param
//        and value the swept config field and its value ('' without a sweep). Empty otherwise.
//   factors(run, field, value)                               PK (run, field); only in the
//        database of an experiment that declares a design (made by add_factor), so that every
//        other database keeps its bytes: every config field the run's point sets, and its value.
//
// Tables with a `run` column hold rows that belong to one run; runs and factors are the plan's
// (written before the run), the others its results. Copying a run from one database to another
// (import_run, merge_from) takes every such table its source has, so that a table added later
// is copied without being named here.
//
// PRAGMA user_version holds the schema version (kSchemaVersion); opening a file written by a
// newer or an older schema throws (version 1 had neither parents nor the genes' senders; a version
// 2 lacks either those or instantiations, poses and contacts).
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "adea/evolution.pb.h"
#include "adea/records.pb.h"
#include "results/sqlite_util.hpp"
#include "sim/controller.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace adea::results {

// "0.5,-0.25,..." : %.9g per gene, as `adea evaluate --genome` reads it.
std::string format_genome(const proto::GenomeMsg& genome);
// The inverse, exact for what format_genome wrote; nullopt unless it is kGenomeLength numbers.
std::optional<sim::Genome> parse_genome(const std::string& text);

class ResultsDb {
public:
  // 2: parents and the injections' gene_senders, gene_heard_t; 3: instantiations, poses and
  // contacts too.
  static constexpr int kSchemaVersion = 3;
  static constexpr const char* kFileName = "results.sqlite";
  // Every table of the schema.
  static constexpr const char* kTables[] = {
      "meta",           "generations", "evaluations", "receptions", "injections",
      "instantiations", "poses",       "contacts",    "runs",       "parents"};
  // Tables some results databases have: made when first written to, not by open().
  static constexpr const char* kOptionalTables[] = {"factors"};
  // The plan's tables keyed by run: written before the run, copied by merge_from, not by
  // import_run (which copies a run's results).
  static constexpr const char* kPlanTables[] = {"runs", "factors"};
  // A table of kTables or kOptionalTables.
  static bool is_known_table(const std::string& name);

  // Creates or opens DIR/results.sqlite, creating DIR (and its parents) if missing and the
  // tables and indices if missing; an existing database is appended to. Throws
  // std::runtime_error naming the path and the cause (SQLite's message, or the filesystem's).
  static ResultsDb open(const std::string& dir);

  ResultsDb(ResultsDb&&) noexcept;
  ResultsDb& operator=(ResultsDb&&) noexcept;
  ResultsDb(const ResultsDb&) = delete;
  ResultsDb& operator=(const ResultsDb&) = delete;
  ~ResultsDb(); // commits what is pending (errors are swallowed: call commit() to see them)

  // Inserts or replaces one meta row.
  void set_meta(const std::string& key, const std::string& value);
  // One generations row, one evaluations row per outcome (member = position, the genome from
  // report.genomes() at the same position) and one parents row per origin (none if the report
  // has none), all or nothing. Throws std::invalid_argument if genomes (or origins, when given)
  // and outcomes differ in number or an outcome's index is not its position, and
  // std::runtime_error if the generation is already recorded for this run and robot.
  void add_generation(std::uint32_t run, const proto::GenerationReport& report);
  void add_reception(std::uint32_t run, const proto::Reception& r);
  // The batch's receptions, one row each in their order (add_reception of each, in a loop).
  void add_receptions(std::uint32_t run, const proto::ReceptionBatch& batch);
  void add_injection(std::uint32_t run, const proto::Injection& i);
  void add_instantiation(std::uint32_t run, const proto::InstantiationRecord& r);
  // One row of poses: the block's planes deflated (results/pose_codec.hpp).
  void add_pose_block(std::uint32_t run, const proto::PoseBlock& b);
  void add_contact(std::uint32_t run, const proto::ContactRecord& c);

  // Closes the pending transaction (if any): its rows survive whatever happens to the process.
  void commit();

  // The indexes beside the primary keys (receptions_by_receiver, injections_by_robot,
  // instantiations_by_robot), which open() makes, dropped in the pending transaction until
  // create_indexes() makes them again there: a run's writes then skip keeping them (most of
  // SQLite's work in a swarm, whose receptions land all over receptions_by_receiver at every
  // commit), and the index is built once, sorted, at the end. Rows and answers are the same;
  // a query meanwhile scans instead.
  void defer_indexes();
  void create_indexes();

  // For resume: robot -> last generation recorded for that run (pending rows included).
  std::map<std::uint32_t, std::uint32_t> last_generations(std::uint32_t run) const;
  // Deletes every row of that run from the swarm tables (not runs), in the pending transaction.
  void delete_run(std::uint32_t run);

  // For a resume that replays the run (adea swarm): whether the rows add_generation (or
  // add_reception, add_injection) would write are there, every value equal. `nth` is the
  // reception's (injection's) place among the recorded ones, from 0: its rowid - 1, as these
  // tables of a swarm's database are only appended to.
  bool has_generation(std::uint32_t run, const proto::GenerationReport& report) const;
  bool has_reception(std::uint32_t run, std::uint64_t nth, const proto::Reception& r) const;
  bool has_injection(std::uint32_t run, std::uint64_t nth, const proto::Injection& i) const;
  bool has_instantiation(std::uint32_t run, std::uint64_t nth,
                         const proto::InstantiationRecord& r) const;
  bool has_pose_block(std::uint32_t run, std::uint64_t nth, const proto::PoseBlock& b) const;
  bool has_contact(std::uint32_t run, std::uint64_t nth, const proto::ContactRecord& c) const;

  // For adea-robot's resume (results_db_runs.cpp): the last generation of `robot` recorded for
  // `run`, its members in order, and the genome collected for the next generation if its
  // injection is recorded too; nullopt if none is recorded. Throws std::runtime_error if a
  // genome does not parse.
  struct RecordedGeneration {
    std::uint32_t generation = 0;
    std::vector<sim::Genome> genomes; // by member
    std::vector<float> utilities;     // by member
    std::optional<sim::Genome> injected;
    std::optional<std::uint32_t> injected_member; // where it was put (replaced_member)
  };
  std::optional<RecordedGeneration> last_generation(std::uint32_t run, std::uint32_t robot) const;
  // The latest instant recorded for `run` in generations, receptions and injections (0: none).
  double last_time_s(std::uint32_t run) const;

  // --- The experiment's runs table (results_db_runs.cpp) ---
  struct RunRow {
    std::uint32_t run = 0, point = 0, replicate = 0, group_size = 0;
    std::uint64_t seed = 0; // at most INT64_MAX
    std::string param, value;
    std::string status = "pending";
  };
  // Inserts the row; a row already there for that run is left as it is (resume).
  void add_run(const RunRow& row);
  // Inserts a factors row (making the table if it is not there yet); a row already there for
  // that run and field is left as it is (resume).
  void add_factor(std::uint32_t run, const std::string& field, const std::string& value);
  void set_run_status(std::uint32_t run, const std::string& status);
  std::vector<RunRow> runs() const; // by run
  std::optional<std::string> meta(const std::string& key) const;
  std::uint64_t count_rows(const std::string& table) const;
  // Copies every row of `run` in the result tables of the results database at `source_path`
  // (every table it has with a `run` column, but the plan's) into this one and marks the run
  // done, in one transaction of its own (commits what is pending first): a run is then either
  // wholly in this database with status done, or not at all.
  void import_run(const std::string& source_path, std::uint32_t run);
  // The same copy without the plan: every row of `run` in the result tables of `source` (what
  // ATTACH opens) appended here, in one transaction of its own; returns the rows copied per
  // table. For joining the folders of one multi-process run (each robot's, the world's).
  std::vector<std::pair<std::string, std::uint64_t>> append_run(const std::string& source,
                                                                std::uint32_t run);

  // --- Merging another database into this one (results_db_merge.cpp) ---
  // `source` is what ATTACH opens (a path, or a file: URI such as ReadOnlyDb::attach_name()).
  // Throws std::runtime_error naming the table unless every table both have has the same
  // columns (a database of another schema), or if a table `source` has is not an adea table.
  void check_mergeable(const std::string& source);
  struct Merged {
    std::uint64_t runs = 0, runs_done = 0; // runs taken from the source (and those done)
    std::vector<std::pair<std::string, std::uint64_t>> rows; // rows copied, per table
  };
  // Takes from `source`, in one transaction of its own, every run this database does not hold
  // as done: its rows in every table with a `run` column (the plan's included: its runs row,
  // with its status, and factors), replacing what this database held of it. A table `source`
  // has and this one lacks is made as `source` made it. Tables without a `run` column but meta
  // (merged by the caller) must hold the same rows in both, or be empty here (then they are
  // copied). So merging the same source twice changes nothing.
  Merged merge_from(const std::string& source);

  const std::string& path() const { return path_; }

private:
  struct Statements;
  ResultsDb(std::string path, sqlite3* db);

  void begin(); // opens the transaction if none is pending
  // Steps a bound SELECT COUNT(*) and resets it.
  std::int64_t count(sqlite3_stmt* s, const char* what) const;
  [[noreturn]] void fail(const std::string& what) const;
  void check(int rc, const char* what) const; // throws unless rc is SQLITE_OK/ROW/DONE
  void exec(const char* sql);
  // A one-off statement of this database, finalized when dropped; throws naming `what`.
  sqlite::Stmt prepare(const std::string& sql, const std::string& what) const;
  // The steps of open(), in order.
  void use_wal_journal(); // also what proves the file is a database
  void create_schema();   // refuses a newer schema; creates what is missing
  void exec_create_indexes();
  void prepare_statements();
  void close() noexcept;
  void attach(const std::string& source); // as "part"; commits what is pending first
  // Copies `run`'s result rows from `source` in one transaction, then, if `mark_done`, marks it
  // done in runs (import_run).
  std::vector<std::pair<std::string, std::uint64_t>>
  copy_run_from(const std::string& source, std::uint32_t run, bool mark_done);
  void detach() noexcept;
  // Copies the rows of the tables keyed by run that `part` has (but kPlanTables, with
  // `with_plan` false) whose run matches `where` (an SQL condition on `run`, ?1 bound to
  // `run`), each table ordered by its primary key or else rowid: the order the source recorded.
  // Returns the rows copied per table.
  std::vector<std::pair<std::string, std::uint64_t>>
  copy_run_rows(const std::string& where, std::uint32_t run, bool with_plan);

  std::string path_;
  sqlite3* db_ = nullptr;
  std::unique_ptr<Statements> st_;
  bool in_transaction_ = false;
  bool has_factors_ = false; // the factors table is known to be there
};

} // namespace adea::results

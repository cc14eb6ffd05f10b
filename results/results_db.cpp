#include "results/results_db.hpp"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <utility>

#include <sqlite3.h>

#include "results/pose_codec.hpp"
#include "results/results_db_lineage.hpp"
#include "results/sqlite_util.hpp"
#include "sim/controller.hpp"

namespace adea::results {

namespace {

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta (
  key   TEXT PRIMARY KEY NOT NULL,
  value TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS generations (
  run                 INTEGER NOT NULL,
  robot               INTEGER NOT NULL,
  generation          INTEGER NOT NULL,
  best_utility        REAL    NOT NULL,
  mean_utility        REAL    NOT NULL,
  best_genome         TEXT    NOT NULL,
  t_start             REAL    NOT NULL,
  t_end               REAL    NOT NULL,
  simulated_steps     INTEGER NOT NULL,
  aborted_evaluations INTEGER NOT NULL,
  PRIMARY KEY (run, robot, generation)
);
CREATE TABLE IF NOT EXISTS evaluations (
  run        INTEGER NOT NULL,
  robot      INTEGER NOT NULL,
  generation INTEGER NOT NULL,
  member     INTEGER NOT NULL,
  utility    REAL    NOT NULL,
  steps_run  INTEGER NOT NULL,
  aborted    INTEGER NOT NULL CHECK (aborted IN (0, 1)),
  genome     TEXT    NOT NULL,
  PRIMARY KEY (run, robot, generation, member)
);
CREATE TABLE IF NOT EXISTS receptions (
  run        INTEGER NOT NULL,
  t          REAL    NOT NULL,
  sender     INTEGER NOT NULL,
  receiver   INTEGER NOT NULL,
  gene_index INTEGER NOT NULL,
  value      REAL    NOT NULL
);
CREATE TABLE IF NOT EXISTS injections (
  run              INTEGER NOT NULL,
  t                REAL    NOT NULL,
  robot            INTEGER NOT NULL,
  generation       INTEGER NOT NULL,
  genome           TEXT    NOT NULL,
  replaced_utility REAL    NOT NULL,
  replaced_member  INTEGER NOT NULL,
  genes_heard      INTEGER NOT NULL,
  gene_senders     TEXT    NOT NULL DEFAULT '',
  gene_heard_t     TEXT    NOT NULL DEFAULT ''
);
CREATE TABLE IF NOT EXISTS instantiations (
  run                 INTEGER NOT NULL,
  robot               INTEGER NOT NULL,
  generation          INTEGER NOT NULL,
  genome              TEXT    NOT NULL,
  t_start             REAL    NOT NULL,
  t_end               REAL    NOT NULL,
  cycles              INTEGER NOT NULL,
  embedded_utility    REAL    NOT NULL,
  world_V             REAL    NOT NULL,
  world_dv            REAL    NOT NULL,
  world_p             REAL    NOT NULL,
  world_fitness       REAL    NOT NULL,
  world_contacts      INTEGER,
  world_contact_ticks INTEGER,
  distance_mm         REAL,
  final               INTEGER NOT NULL CHECK (final IN (0, 1)),
  grounded_member     INTEGER,
  grounded_from       REAL,
  grounded_to         REAL
);
CREATE TABLE IF NOT EXISTS poses (
  run        INTEGER NOT NULL,
  robot      INTEGER NOT NULL,
  tick_first INTEGER NOT NULL,
  t_first    REAL    NOT NULL,
  dt         REAL    NOT NULL,
  samples    INTEGER NOT NULL,
  every      INTEGER NOT NULL,
  encoding   INTEGER NOT NULL,
  data       BLOB    NOT NULL
);
CREATE TABLE IF NOT EXISTS contacts (
  run        INTEGER NOT NULL,
  robot      INTEGER NOT NULL,
  other      INTEGER NOT NULL,
  tick_first INTEGER NOT NULL,
  tick_last  INTEGER NOT NULL,
  t_first    REAL    NOT NULL,
  t_last     REAL    NOT NULL
);
CREATE TABLE IF NOT EXISTS runs (
  run        INTEGER PRIMARY KEY NOT NULL,
  point      INTEGER NOT NULL,
  replicate  INTEGER NOT NULL,
  group_size INTEGER NOT NULL,
  seed       INTEGER NOT NULL,
  param      TEXT    NOT NULL DEFAULT '',
  value      TEXT    NOT NULL DEFAULT '',
  status     TEXT    NOT NULL CHECK (status IN ('pending', 'running', 'done'))
);
)sql";

// The indexes beside the tables' primary keys: for researchers' queries, never for the writes or
// a resume's checks (by rowid), so a recorder may leave them out while it writes
// (ResultsDb::defer_indexes).
struct Index {
  const char* name;
  const char* on; // table (columns)
};
constexpr Index kIndexes[] = {
    {"receptions_by_receiver", "receptions (run, receiver, t)"},
    {"injections_by_robot", "injections (run, robot, generation)"},
    {"instantiations_by_robot", "instantiations (run, robot, generation)"}};

// Tables keyed by run, in the order delete_run empties them.
constexpr const char* kRunTables[] = {"generations",    "evaluations", "receptions", "injections",
                                      "instantiations", "poses",       "contacts",   "parents"};

using sqlite::i64;
using sqlite::Stmt;

} // namespace

std::string format_genome(const proto::GenomeMsg& genome) {
  return sim::format_genome({genome.genes().data(), static_cast<std::size_t>(genome.genes_size())});
}

std::optional<sim::Genome> parse_genome(const std::string& text) {
  sim::Genome g{};
  const char* at = text.c_str();
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (i > 0 && *at++ != ',') {
      return std::nullopt;
    }
    char* end = nullptr;
    g[i] = std::strtof(at, &end);
    if (end == at) {
      return std::nullopt;
    }
    at = end;
  }
  if (*at != '\0') {
    return std::nullopt;
  }
  return g;
}

struct ResultsDb::Statements {
  Stmt begin, commit, rollback;
  Stmt savepoint, release, rollback_to;
  Stmt meta, generation, evaluation, reception, injection, instantiation, pose, contact;
  Stmt last_generations;
  Stmt delete_run[std::size(kRunTables)];
  Stmt has_generation, has_evaluation, count_evaluations, has_reception, has_injection;
  Stmt has_instantiation, has_pose, has_contact;
  lineage_rows::ParentRows parents;
};

ResultsDb::ResultsDb(std::string path, sqlite3* db) : path_(std::move(path)), db_(db) {}

ResultsDb::ResultsDb(ResultsDb&& other) noexcept
    : path_(std::move(other.path_)), db_(std::exchange(other.db_, nullptr)),
      st_(std::move(other.st_)), in_transaction_(std::exchange(other.in_transaction_, false)),
      has_factors_(other.has_factors_) {}

ResultsDb& ResultsDb::operator=(ResultsDb&& other) noexcept {
  if (this != &other) {
    close();
    path_ = std::move(other.path_);
    db_ = std::exchange(other.db_, nullptr);
    st_ = std::move(other.st_);
    in_transaction_ = std::exchange(other.in_transaction_, false);
    has_factors_ = other.has_factors_;
  }
  return *this;
}

ResultsDb::~ResultsDb() {
  close();
}

void ResultsDb::close() noexcept {
  if (!db_) {
    return;
  }
  if (in_transaction_) {
    try {
      commit();
    } catch (...) {
      sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    }
  }
  st_.reset(); // statements before the connection
  sqlite3_close_v2(db_);
  db_ = nullptr;
  in_transaction_ = false;
}

void ResultsDb::fail(const std::string& what) const {
  throw std::runtime_error("results database " + path_ + ": " + what + ": " +
                           (db_ ? sqlite3_errmsg(db_) : "out of memory"));
}

void ResultsDb::check(int rc, const char* what) const {
  if (rc != SQLITE_OK && rc != SQLITE_ROW && rc != SQLITE_DONE) {
    fail(what);
  }
}

Stmt ResultsDb::prepare(const std::string& sql, const std::string& what) const {
  sqlite3_stmt* raw = nullptr;
  const int rc = sqlite3_prepare_v2(db_, sql.c_str(), -1, &raw, nullptr);
  Stmt s(raw);
  check(rc, what.c_str());
  return s;
}

void ResultsDb::exec(const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    std::string msg = err ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    throw std::runtime_error("results database " + path_ + ": " + msg);
  }
}

ResultsDb ResultsDb::open(const std::string& dir) {
  const std::filesystem::path d(dir);
  const std::string path = (d / kFileName).string();
  std::error_code ec;
  std::filesystem::create_directories(d, ec);
  if (ec) {
    throw std::runtime_error("results database " + path + ": cannot create directory " + dir +
                             ": " + ec.message());
  }
  if (!std::filesystem::is_directory(d, ec)) {
    throw std::runtime_error("results database " + path + ": " + dir + " is not a directory");
  }

  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(
      path.c_str(), &raw,
      // URI: so that ATTACH may read another database as immutable (merge_from)
      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX | SQLITE_OPEN_URI, nullptr);
  ResultsDb db(path, raw); // owns raw even on failure
  if (rc != SQLITE_OK) {
    db.fail("cannot open");
  }
  sqlite3_extended_result_codes(raw, 1);
  // A reader (a researcher's script during the run) may hold the file briefly.
  sqlite3_busy_timeout(raw, 5000);
  db.use_wal_journal();
  db.create_schema();
  db.prepare_statements();
  return db;
}

void ResultsDb::use_wal_journal() {
  // Journal first: it also proves the file is a database (a foreign file fails here).
  const Stmt guard = prepare("PRAGMA journal_mode=WAL", "cannot set the journal mode");
  sqlite3_stmt* s = guard.get();
  check(sqlite3_step(s), "cannot set the journal mode");
  const auto* mode = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
  if (!mode || std::string(mode) != "wal") {
    throw std::runtime_error("results database " + path_ + ": WAL journal refused (mode " +
                             (mode ? mode : "?") + ")");
  }
  // NORMAL: in WAL mode only checkpoints sync, and a commit survives a killed process, which is
  // what resume needs. OFF would save those few syncs (70 fdatasync calls in a 128-robot run) but
  // could leave a corrupt file after an operating-system crash; FULL would sync every commit (one a
  // generation report) for a power cut a rerun recovers from anyway.
  exec("PRAGMA synchronous=NORMAL");
}

void ResultsDb::create_schema() {
  int version = 0;
  {
    const Stmt guard = prepare("PRAGMA user_version", "cannot read the schema version");
    sqlite3_stmt* s = guard.get();
    check(sqlite3_step(s), "cannot read the schema version");
    version = sqlite3_column_int(s, 0);
  }
  if (version > kSchemaVersion) {
    throw std::runtime_error("results database " + path_ + ": schema version " +
                             std::to_string(version) + " is newer than this adea's (" +
                             std::to_string(kSchemaVersion) + ")");
  }
  if (version != 0 && version < kSchemaVersion) {
    // Its generations lack parentage and its injections the genes' senders, or it lacks the
    // world record: runs continued in it would leave a database missing one or the other.
    throw std::runtime_error("results database " + path_ + ": schema version " +
                             std::to_string(version) +
                             " was written by an older adea (this one's "
                             "is " +
                             std::to_string(kSchemaVersion) + ")");
  }
  exec("BEGIN IMMEDIATE");
  exec(kSchema);
  exec(lineage_rows::kSchema);
  exec_create_indexes();
  exec(("PRAGMA user_version=" + std::to_string(kSchemaVersion)).c_str());
  exec("COMMIT");
}

void ResultsDb::exec_create_indexes() {
  for (const auto& index : kIndexes) {
    exec((std::string("CREATE INDEX IF NOT EXISTS ") + index.name + " ON " + index.on).c_str());
  }
}

void ResultsDb::defer_indexes() {
  begin();
  for (const auto& index : kIndexes) {
    exec((std::string("DROP INDEX IF EXISTS ") + index.name).c_str());
  }
}

void ResultsDb::create_indexes() {
  begin();
  exec_create_indexes();
}

void ResultsDb::prepare_statements() {
  auto prep = [&](Stmt& out, const std::string& sql) {
    sqlite3_stmt* s = nullptr;
    check(sqlite3_prepare_v3(db_, sql.c_str(), -1, SQLITE_PREPARE_PERSISTENT, &s, nullptr),
          ("cannot prepare \"" + sql + "\"").c_str());
    out.reset(s);
  };
  st_ = std::make_unique<Statements>();
  auto& st = *st_;
  prep(st.begin, "BEGIN IMMEDIATE");
  prep(st.commit, "COMMIT");
  prep(st.rollback, "ROLLBACK");
  prep(st.savepoint, "SAVEPOINT add_generation");
  prep(st.release, "RELEASE add_generation");
  prep(st.rollback_to, "ROLLBACK TO add_generation");
  prep(st.meta, "INSERT INTO meta (key, value) VALUES (?1, ?2) "
                "ON CONFLICT (key) DO UPDATE SET value = excluded.value");
  prep(st.generation,
       "INSERT INTO generations (run, robot, generation, best_utility, mean_utility, best_genome, "
       "t_start, t_end, simulated_steps, aborted_evaluations) "
       "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)");
  prep(st.evaluation,
       "INSERT INTO evaluations (run, robot, generation, member, utility, steps_run, aborted, "
       "genome) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
  prep(st.reception, "INSERT INTO receptions (run, t, sender, receiver, gene_index, value) "
                     "VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
  prep(st.injection, "INSERT INTO injections (run, t, robot, generation, genome, replaced_utility, "
                     "replaced_member, genes_heard, gene_senders, gene_heard_t) VALUES (?1, ?2, "
                     "?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)");
  prep(st.instantiation,
       "INSERT INTO instantiations (run, robot, generation, genome, t_start, t_end, cycles, "
       "embedded_utility, world_V, world_dv, world_p, world_fitness, world_contacts, "
       "world_contact_ticks, distance_mm, final, grounded_member, grounded_from, grounded_to) "
       "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, "
       "?19)");
  prep(st.pose, "INSERT INTO poses (run, robot, tick_first, t_first, dt, samples, every, encoding, "
                "data) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)");
  prep(st.contact, "INSERT INTO contacts (run, robot, other, tick_first, tick_last, t_first, "
                   "t_last) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)");
  prep(st.last_generations,
       "SELECT robot, MAX(generation) FROM generations WHERE run = ?1 GROUP BY robot");
  for (std::size_t i = 0; i < std::size(kRunTables); ++i) {
    prep(st.delete_run[i], std::string("DELETE FROM ") + kRunTables[i] + " WHERE run = ?1");
  }
  // The inserts' parameters, as conditions: a row is there exactly when all are equal.
  prep(st.has_generation,
       "SELECT COUNT(*) FROM generations WHERE run = ?1 AND robot = ?2 AND generation = ?3 AND "
       "best_utility = ?4 AND mean_utility = ?5 AND best_genome = ?6 AND t_start = ?7 AND "
       "t_end = ?8 AND simulated_steps = ?9 AND aborted_evaluations = ?10");
  prep(st.has_evaluation,
       "SELECT COUNT(*) FROM evaluations WHERE run = ?1 AND robot = ?2 AND generation = ?3 AND "
       "member = ?4 AND utility = ?5 AND steps_run = ?6 AND aborted = ?7 AND genome = ?8");
  prep(st.count_evaluations,
       "SELECT COUNT(*) FROM evaluations WHERE run = ?1 AND robot = ?2 AND generation = ?3");
  prep(st.has_reception, "SELECT COUNT(*) FROM receptions WHERE rowid = ?7 AND run = ?1 AND "
                         "t = ?2 AND sender = ?3 AND receiver = ?4 AND gene_index = ?5 AND "
                         "value = ?6");
  prep(st.has_injection, "SELECT COUNT(*) FROM injections WHERE rowid = ?11 AND run = ?1 AND "
                         "t = ?2 AND robot = ?3 AND generation = ?4 AND genome = ?5 AND "
                         "replaced_utility = ?6 AND replaced_member = ?7 AND genes_heard = ?8 "
                         "AND gene_senders = ?9 AND gene_heard_t = ?10");
  // IS, not =: the columns that may be NULL compare equal when both are.
  prep(st.has_instantiation,
       "SELECT COUNT(*) FROM instantiations WHERE rowid = ?20 AND run = ?1 AND robot = ?2 AND "
       "generation = ?3 AND genome = ?4 AND t_start = ?5 AND t_end = ?6 AND cycles = ?7 AND "
       "embedded_utility = ?8 AND world_V = ?9 AND world_dv = ?10 AND world_p = ?11 AND "
       "world_fitness = ?12 AND world_contacts IS ?13 AND world_contact_ticks IS ?14 AND "
       "distance_mm IS ?15 AND final = ?16 AND grounded_member IS ?17 AND grounded_from IS ?18 "
       "AND grounded_to IS ?19");
  prep(st.has_pose, "SELECT COUNT(*) FROM poses WHERE rowid = ?10 AND run = ?1 AND robot = ?2 AND "
                    "tick_first = ?3 AND t_first = ?4 AND dt = ?5 AND samples = ?6 AND "
                    "every = ?7 AND encoding = ?8 AND data = ?9");
  prep(st.has_contact, "SELECT COUNT(*) FROM contacts WHERE rowid = ?8 AND run = ?1 AND "
                       "robot = ?2 AND other = ?3 AND tick_first = ?4 AND tick_last = ?5 AND "
                       "t_first = ?6 AND t_last = ?7");
  check(st.parents.prepare(db_), "cannot prepare the parents table's statements");
}

namespace {
// Runs a bound statement to completion and resets it for the next row, whatever the outcome.
int run_stmt(sqlite3_stmt* s) {
  const int rc = sqlite3_step(s);
  sqlite3_reset(s);
  sqlite3_clear_bindings(s);
  return rc;
}

// One row's values as the insert binds them (and the has_* queries, which take the same
// parameters): text is bound SQLITE_STATIC, so it must outlive the statement's step.
void bind_generation(sqlite3_stmt* s, std::uint32_t run, const proto::GenerationReport& report,
                     const std::string& best, std::int64_t aborted) {
  sqlite3_bind_int64(s, 1, run);
  sqlite3_bind_int64(s, 2, report.robot());
  sqlite3_bind_int64(s, 3, report.generation());
  sqlite3_bind_double(s, 4, static_cast<double>(report.best_utility()));
  sqlite3_bind_double(s, 5, static_cast<double>(report.mean_utility()));
  sqlite3_bind_text(s, 6, best.data(), static_cast<int>(best.size()), SQLITE_STATIC);
  sqlite3_bind_double(s, 7, report.t_start_s());
  sqlite3_bind_double(s, 8, report.t_end_s());
  sqlite3_bind_int64(s, 9, i64(report.simulated_steps()));
  sqlite3_bind_int64(s, 10, aborted);
}

void bind_evaluation(sqlite3_stmt* e, std::uint32_t run, const proto::GenerationReport& report,
                     int i, const std::string& genome) {
  const auto& o = report.outcomes(i);
  sqlite3_bind_int64(e, 1, run);
  sqlite3_bind_int64(e, 2, report.robot());
  sqlite3_bind_int64(e, 3, report.generation());
  sqlite3_bind_int64(e, 4, i);
  sqlite3_bind_double(e, 5, static_cast<double>(o.utility()));
  sqlite3_bind_int64(e, 6, o.steps_run());
  sqlite3_bind_int64(e, 7, o.aborted() ? 1 : 0);
  sqlite3_bind_text(e, 8, genome.data(), static_cast<int>(genome.size()), SQLITE_STATIC);
}

void bind_reception(sqlite3_stmt* s, std::uint32_t run, const proto::Reception& r) {
  sqlite3_bind_int64(s, 1, run);
  sqlite3_bind_double(s, 2, r.t_s());
  sqlite3_bind_int64(s, 3, r.sender());
  sqlite3_bind_int64(s, 4, r.receiver());
  sqlite3_bind_int64(s, 5, r.gene_index());
  sqlite3_bind_double(s, 6, static_cast<double>(r.value()));
}

void bind_injection(sqlite3_stmt* s, std::uint32_t run, const proto::Injection& in,
                    const std::string& genome, const lineage_rows::GeneSourceText& sources) {
  sqlite3_bind_int64(s, 1, run);
  sqlite3_bind_double(s, 2, in.t_s());
  sqlite3_bind_int64(s, 3, in.robot());
  sqlite3_bind_int64(s, 4, in.generation());
  sqlite3_bind_text(s, 5, genome.data(), static_cast<int>(genome.size()), SQLITE_STATIC);
  sqlite3_bind_double(s, 6, static_cast<double>(in.replaced_utility()));
  sqlite3_bind_int64(s, 7, in.replaced_index());
  sqlite3_bind_int64(s, 8, in.genes_heard());
  sqlite3_bind_text(s, 9, sources.senders.data(), static_cast<int>(sources.senders.size()),
                    SQLITE_STATIC);
  sqlite3_bind_text(s, 10, sources.heard_t.data(), static_cast<int>(sources.heard_t.size()),
                    SQLITE_STATIC);
}

void bind_instantiation(sqlite3_stmt* s, std::uint32_t run, const proto::InstantiationRecord& r,
                        const std::string& genome) {
  sqlite3_bind_int64(s, 1, run);
  sqlite3_bind_int64(s, 2, r.robot());
  sqlite3_bind_int64(s, 3, r.generation());
  sqlite3_bind_text(s, 4, genome.data(), static_cast<int>(genome.size()), SQLITE_STATIC);
  sqlite3_bind_double(s, 5, r.t_start_s());
  sqlite3_bind_double(s, 6, r.t_end_s());
  sqlite3_bind_int64(s, 7, i64(r.cycles()));
  sqlite3_bind_double(s, 8, static_cast<double>(r.embedded_utility()));
  sqlite3_bind_double(s, 9, static_cast<double>(r.world_v()));
  sqlite3_bind_double(s, 10, static_cast<double>(r.world_dv()));
  sqlite3_bind_double(s, 11, static_cast<double>(r.world_p()));
  sqlite3_bind_double(s, 12, static_cast<double>(r.world_fitness()));
  if (r.has_world()) {
    sqlite3_bind_int64(s, 13, i64(r.world_contacts()));
    sqlite3_bind_int64(s, 14, i64(r.world_contact_ticks()));
    sqlite3_bind_double(s, 15, r.distance_mm());
  } else {
    for (int i = 13; i <= 15; ++i) {
      sqlite3_bind_null(s, i);
    }
  }
  sqlite3_bind_int64(s, 16, r.final() ? 1 : 0);
  if (r.grounded()) {
    sqlite3_bind_int64(s, 17, r.grounded_member());
    sqlite3_bind_double(s, 18, static_cast<double>(r.grounded_from()));
    sqlite3_bind_double(s, 19, static_cast<double>(r.grounded_to()));
  } else {
    for (int i = 17; i <= 19; ++i) {
      sqlite3_bind_null(s, i);
    }
  }
}

void bind_pose(sqlite3_stmt* s, std::uint32_t run, const proto::PoseBlock& b,
               const std::string& data) {
  sqlite3_bind_int64(s, 1, run);
  sqlite3_bind_int64(s, 2, b.robot());
  sqlite3_bind_int64(s, 3, i64(b.tick_first()));
  sqlite3_bind_double(s, 4, b.t_first_s());
  sqlite3_bind_double(s, 5, b.dt_s());
  sqlite3_bind_int64(s, 6, b.samples());
  sqlite3_bind_int64(s, 7, b.every());
  sqlite3_bind_int64(s, 8, kPoseEncoding);
  sqlite3_bind_blob(s, 9, data.data(), static_cast<int>(data.size()), SQLITE_STATIC);
}

void bind_contact(sqlite3_stmt* s, std::uint32_t run, const proto::ContactRecord& c) {
  sqlite3_bind_int64(s, 1, run);
  sqlite3_bind_int64(s, 2, c.robot());
  sqlite3_bind_int64(s, 3, c.other());
  sqlite3_bind_int64(s, 4, i64(c.tick_first()));
  sqlite3_bind_int64(s, 5, i64(c.tick_last()));
  sqlite3_bind_double(s, 6, c.t_first_s());
  sqlite3_bind_double(s, 7, c.t_last_s());
}

std::int64_t aborted_count(const proto::GenerationReport& report) {
  std::int64_t aborted = 0;
  for (const auto& o : report.outcomes()) {
    aborted += o.aborted() ? 1 : 0;
  }
  return aborted;
}
} // namespace

void ResultsDb::begin() {
  if (!in_transaction_) {
    check(run_stmt(st_->begin.get()), "cannot begin a transaction");
    in_transaction_ = true;
  }
}

void ResultsDb::commit() {
  if (!in_transaction_) {
    return;
  }
  const int rc = run_stmt(st_->commit.get());
  if (rc != SQLITE_DONE) {
    // A failed COMMIT may leave the transaction open; abandon it so the next one starts clean.
    const std::string msg = sqlite3_errmsg(db_);
    if (!sqlite3_get_autocommit(db_)) {
      run_stmt(st_->rollback.get());
    }
    in_transaction_ = false;
    throw std::runtime_error("results database " + path_ + ": commit failed: " + msg);
  }
  in_transaction_ = false;
}

void ResultsDb::set_meta(const std::string& key, const std::string& value) {
  begin();
  auto* s = st_->meta.get();
  sqlite3_bind_text(s, 1, key.data(), static_cast<int>(key.size()), SQLITE_TRANSIENT);
  sqlite3_bind_text(s, 2, value.data(), static_cast<int>(value.size()), SQLITE_TRANSIENT);
  check(run_stmt(s), "cannot write meta");
}

void ResultsDb::add_generation(std::uint32_t run, const proto::GenerationReport& report) {
  const int n = report.outcomes_size();
  if (report.genomes_size() != n) {
    throw std::invalid_argument(
        "results database: generation " + std::to_string(report.generation()) + " of robot " +
        std::to_string(report.robot()) + " has " + std::to_string(n) + " outcomes but " +
        std::to_string(report.genomes_size()) + " genomes");
  }
  std::int64_t aborted = 0;
  for (int i = 0; i < n; ++i) {
    const auto& o = report.outcomes(i);
    if (o.index() != static_cast<std::uint32_t>(i)) {
      throw std::invalid_argument("results database: generation " +
                                  std::to_string(report.generation()) + " of robot " +
                                  std::to_string(report.robot()) + ": outcome " +
                                  std::to_string(i) + " has index " + std::to_string(o.index()));
    }
    aborted += o.aborted() ? 1 : 0;
  }
  lineage_rows::check_origins(report);

  begin();
  check(run_stmt(st_->savepoint.get()), "cannot open a savepoint");
  try {
    auto* s = st_->generation.get();
    const std::string best = format_genome(report.best_genome());
    bind_generation(s, run, report, best, aborted);
    if (run_stmt(s) != SQLITE_DONE) {
      fail("cannot record generation " + std::to_string(report.generation()) + " of robot " +
           std::to_string(report.robot()) + " (run " + std::to_string(run) + ")");
    }

    auto* e = st_->evaluation.get();
    for (int i = 0; i < n; ++i) {
      const std::string genome = format_genome(report.genomes(i));
      bind_evaluation(e, run, report, i, genome);
      if (run_stmt(e) != SQLITE_DONE) {
        fail("cannot record evaluation " + std::to_string(i) + " of generation " +
             std::to_string(report.generation()) + " of robot " + std::to_string(report.robot()));
      }
    }
    int member = 0;
    if (st_->parents.insert(run, report, member) != SQLITE_DONE) {
      fail("cannot record the parent of member " + std::to_string(member) + " of generation " +
           std::to_string(report.generation()) + " of robot " + std::to_string(report.robot()));
    }
  } catch (...) {
    run_stmt(st_->rollback_to.get());
    run_stmt(st_->release.get());
    throw;
  }
  check(run_stmt(st_->release.get()), "cannot release a savepoint");
}

void ResultsDb::add_reception(std::uint32_t run, const proto::Reception& r) {
  begin();
  auto* s = st_->reception.get();
  bind_reception(s, run, r);
  check(run_stmt(s), "cannot record a reception");
}

void ResultsDb::add_receptions(std::uint32_t run, const proto::ReceptionBatch& batch) {
  begin();
  auto* s = st_->reception.get();
  for (const auto& r : batch.receptions()) {
    bind_reception(s, run, r);
    check(run_stmt(s), "cannot record a reception");
  }
}

void ResultsDb::add_injection(std::uint32_t run, const proto::Injection& in) {
  begin();
  auto* s = st_->injection.get();
  const std::string genome = format_genome(in.genome());
  const auto sources = lineage_rows::format_sources(in);
  bind_injection(s, run, in, genome, sources);
  check(run_stmt(s), "cannot record an injection");
}

void ResultsDb::add_instantiation(std::uint32_t run, const proto::InstantiationRecord& r) {
  begin();
  auto* s = st_->instantiation.get();
  const std::string genome = format_genome(r.genome());
  bind_instantiation(s, run, r, genome);
  check(run_stmt(s), "cannot record an instantiation");
}

void ResultsDb::add_pose_block(std::uint32_t run, const proto::PoseBlock& b) {
  begin();
  auto* s = st_->pose.get();
  const std::string data = deflate_planes(b.planes());
  bind_pose(s, run, b, data);
  check(run_stmt(s), "cannot record a pose block");
}

void ResultsDb::add_contact(std::uint32_t run, const proto::ContactRecord& c) {
  begin();
  auto* s = st_->contact.get();
  bind_contact(s, run, c);
  check(run_stmt(s), "cannot record a contact");
}

bool ResultsDb::has_instantiation(std::uint32_t run, std::uint64_t nth,
                                  const proto::InstantiationRecord& r) const {
  auto* s = st_->has_instantiation.get();
  const std::string genome = format_genome(r.genome());
  bind_instantiation(s, run, r, genome);
  sqlite3_bind_int64(s, 20, i64(nth + 1));
  return count(s, "cannot read an instantiation") == 1;
}

bool ResultsDb::has_pose_block(std::uint32_t run, std::uint64_t nth,
                               const proto::PoseBlock& b) const {
  auto* s = st_->has_pose.get();
  const std::string data = deflate_planes(b.planes());
  bind_pose(s, run, b, data);
  sqlite3_bind_int64(s, 10, i64(nth + 1));
  return count(s, "cannot read a pose block") == 1;
}

bool ResultsDb::has_contact(std::uint32_t run, std::uint64_t nth,
                            const proto::ContactRecord& c) const {
  auto* s = st_->has_contact.get();
  bind_contact(s, run, c);
  sqlite3_bind_int64(s, 8, i64(nth + 1));
  return count(s, "cannot read a contact") == 1;
}

std::int64_t ResultsDb::count(sqlite3_stmt* s, const char* what) const {
  const int rc = sqlite3_step(s);
  const std::int64_t n = rc == SQLITE_ROW ? sqlite3_column_int64(s, 0) : -1;
  sqlite3_reset(s);
  sqlite3_clear_bindings(s);
  check(rc, what);
  return n;
}

bool ResultsDb::has_generation(std::uint32_t run, const proto::GenerationReport& report) const {
  const std::string best = format_genome(report.best_genome());
  bind_generation(st_->has_generation.get(), run, report, best, aborted_count(report));
  if (count(st_->has_generation.get(), "cannot read a generation") != 1) {
    return false;
  }
  auto* n = st_->count_evaluations.get();
  sqlite3_bind_int64(n, 1, run);
  sqlite3_bind_int64(n, 2, report.robot());
  sqlite3_bind_int64(n, 3, report.generation());
  if (count(n, "cannot count evaluations") != report.outcomes_size() ||
      report.genomes_size() != report.outcomes_size()) {
    return false;
  }
  for (int i = 0; i < report.outcomes_size(); ++i) {
    const std::string genome = format_genome(report.genomes(i));
    bind_evaluation(st_->has_evaluation.get(), run, report, i, genome);
    if (count(st_->has_evaluation.get(), "cannot read an evaluation") != 1) {
      return false;
    }
  }
  const auto parents = st_->parents.recorded(run, report);
  if (!parents) {
    fail("cannot read the parents");
  }
  return *parents;
}

bool ResultsDb::has_reception(std::uint32_t run, std::uint64_t nth,
                              const proto::Reception& r) const {
  auto* s = st_->has_reception.get();
  bind_reception(s, run, r);
  sqlite3_bind_int64(s, 7, i64(nth + 1));
  return count(s, "cannot read a reception") == 1;
}

bool ResultsDb::has_injection(std::uint32_t run, std::uint64_t nth,
                              const proto::Injection& in) const {
  auto* s = st_->has_injection.get();
  const std::string genome = format_genome(in.genome());
  const auto sources = lineage_rows::format_sources(in);
  bind_injection(s, run, in, genome, sources);
  sqlite3_bind_int64(s, 11, i64(nth + 1));
  return count(s, "cannot read an injection") == 1;
}

std::map<std::uint32_t, std::uint32_t> ResultsDb::last_generations(std::uint32_t run) const {
  std::map<std::uint32_t, std::uint32_t> out;
  auto* s = st_->last_generations.get();
  sqlite3_bind_int64(s, 1, run);
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    out[static_cast<std::uint32_t>(sqlite3_column_int64(s, 0))] =
        static_cast<std::uint32_t>(sqlite3_column_int64(s, 1));
  }
  sqlite3_reset(s);
  sqlite3_clear_bindings(s);
  check(rc, "cannot read the last generations");
  return out;
}

void ResultsDb::delete_run(std::uint32_t run) {
  begin();
  for (auto& d : st_->delete_run) {
    sqlite3_bind_int64(d.get(), 1, run);
    check(run_stmt(d.get()), "cannot delete a run");
  }
}

} // namespace adea::results

#pragma once
// The results recorder: every report of a run goes through this actor into the results database.
// It commits once per generation reported, so a killed run leaves a valid database holding every
// generation it had written (and the receptions, injections, instantiations and world record up
// to it). With write_in_background the writes go through a DbWriter, on a thread of its own.
// While it writes, the database's secondary indexes are left out (ResultsDb::defer_indexes) and
// made in its last commit: a killed (or failed) run's database holds the same rows without them,
// and the run resumed makes them at its end.
//
// The end of a run: once every robot has finished (EvolutionFinished), the recorder asks each
// robot's GA to end its open instantiation (EndInstantiation: its robot drove its last genome
// until now) and the world, if one announced its record (WorldRecordStarted), for its last batch
// (FlushWorldRecord); when all have answered it commits, waits for the writer, and asks the run
// to stop.
//
// Resuming by replay (adea swarm under the virtual clock, a pure function of (config, seed)): the
// run is computed again from its start, and the recorder skips the writes the database already
// holds, checking each against the row that is there, then writes on from where the killed run
// stopped. What a killed run committed is always a prefix of the run's writes that ends with a
// generation (a commit follows each), so the rows to skip are the database's row counts.
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "adea/evolution.pb.h"
#include "adea/records.pb.h"
#include "results/db_writer.hpp"
#include "results/results_db.hpp"
#include "runtime/actor.hpp"

namespace adea::results {

// The rows a killed attempt of the run committed (Recorded::rows).
struct ResumeSkip {
  std::uint64_t generations = 0, receptions = 0, injections = 0;
  // Every generation of the run is among them: the rows that come after the last one may be in
  // the database too (its final commit happened) or not (it was killed first).
  bool all_generations = false;
  std::uint64_t instantiations = 0, poses = 0, contacts = 0;
};

struct RecorderConfig {
  std::shared_ptr<ResultsDb> db; // may be empty: then only the callbacks see the reports
  std::uint32_t run = 0;
  std::uint32_t robots = 0; // when all of them have finished, the run is asked to stop
  std::function<void(const proto::GenerationReport&)> on_generation;
  bool write_in_background = false; // db's writes on a thread of their own (DbWriter)
  ResumeSkip skip{};                // resume by replay: the writes already in db
  // Added to every time recorded (adea-robot's resume: a new process's clock starts at 0, and the
  // run's times go on from the last one recorded).
  double time_offset_s = 0.0;
  // One reception recorded in this many (proto RecordConfig): 1 all, 0 none. Counted over the
  // run in the order they arrive, so that a replay keeps the same ones.
  std::uint32_t receptions_every = 1;
};

class Recorder : public runtime::Actor {
public:
  explicit Recorder(RecorderConfig config);

private:
  // f(db), inline or through writer_ (no std::function, no copy, when inline); `commits`: the
  // write ends a transaction (the writer is woken). Nothing without a database.
  template <class F> void write(F&& f, bool commits = false) {
    if (!config_.db) {
      return;
    }
    if (writer_) {
      writer_->post(std::forward<F>(f), commits);
    } else {
      f(*config_.db);
    }
  }

  // Replaying: skipping the writes of config_.skip, then, if every generation of the run was
  // among them, the rows after the last one that the database may hold too.
  enum class Mode { writing, skipping, skipping_trailing };
  // The kinds of row recorded between generations, each counted when skipped.
  enum Kind { reception, injection, instantiation, pose, contact, kinds };
  static const char* noun(Kind kind);
  static std::string nth_row(Kind kind, std::uint64_t nth); // "reception 3": the third recorded
  std::uint64_t to_skip(Kind kind) const;
  // One row of `kind`: written (add(db, run, m)), or, replaying, checked (has(db, run, nth, m)).
  template <class M, class Add, class Has> void row(Kind kind, M&& m, Add add, Has has);
  // Whether the next reception heard is recorded (receptions_every), counting it; if so, its
  // time moved by time_offset_s.
  bool keep_reception(proto::Reception& r);
  void record_reception(proto::Reception&& m);
  // The batch's receptions as record_reception would take them one by one, in one write.
  void record_receptions(proto::ReceptionBatch&& batch);
  void skipped_generation();
  void begin_end(runtime::Context& ctx);
  void end_if_done(runtime::Context& ctx);
  [[noreturn]] void replay_differs(const std::string& what) const;
  [[noreturn]] void replay_lacks(Kind kind, std::uint64_t nth) const; // the nth row to skip

  RecorderConfig config_;
  std::unique_ptr<DbWriter> writer_;
  std::uint32_t finished_ = 0;
  Mode mode_ = Mode::writing;
  std::uint64_t skipped_generations_ = 0;
  std::uint64_t skipped_[kinds] = {};
  std::uint64_t receptions_heard_ = 0; // every one reported, recorded or not
  // The end of the run (begin_end): who is still to answer.
  std::vector<runtime::ActorRef> finished_gas_;
  runtime::ActorRef world_;
  bool ending_ = false;
  std::size_t awaiting_instantiations_ = 0;
  bool awaiting_world_ = false;
};

} // namespace adea::results

#pragma once
// The results recorder: every report of a run goes through this actor into the results database.
// It commits once per generation reported, so a killed run leaves a valid database holding every
// generation it had written (and the receptions and injections up to it). With
// write_in_background the writes go through a DbWriter, on a thread of its own; once every robot
// has finished, the recorder waits for them before it asks the run to stop.
#include <functional>
#include <memory>
#include <utility>

#include "adea/evolution.pb.h"
#include "adea/records.pb.h"
#include "results/db_writer.hpp"
#include "results/results_db.hpp"
#include "runtime/actor.hpp"

namespace adea::results {

struct RecorderConfig {
  std::shared_ptr<ResultsDb> db; // may be empty: then only the callbacks see the reports
  std::uint32_t run = 0;
  std::uint32_t robots = 0; // when all of them have finished, the run is asked to stop
  std::function<void(const proto::GenerationReport&)> on_generation;
  bool write_in_background = false; // db's writes on a thread of their own (DbWriter)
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

  RecorderConfig config_;
  std::unique_ptr<DbWriter> writer_;
  std::uint32_t finished_ = 0;
};

} // namespace adea::results

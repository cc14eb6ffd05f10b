#pragma once
// The results recorder: every report of a run goes through this actor into the results database.
// It commits once per generation reported, so a killed run leaves a valid database holding every
// generation it had reported (and the receptions and injections up to it).
#include <functional>
#include <memory>

#include "actors/results_db.hpp"
#include "adea/evolution.pb.h"
#include "adea/records.pb.h"
#include "runtime/actor.hpp"

namespace adea::actors {

struct RecorderConfig {
  std::shared_ptr<ResultsDb> db; // may be empty: then only the callbacks see the reports
  std::uint32_t run = 0;
  std::uint32_t robots = 0; // when all of them have finished, the run is asked to stop
  std::function<void(const proto::GenerationReport&)> on_generation;
};

class Recorder : public runtime::Actor {
public:
  explicit Recorder(RecorderConfig config);

private:
  RecorderConfig config_;
  std::uint32_t finished_ = 0;
};

} // namespace adea::actors

#include "results/recorder.hpp"

#include "runtime/runtime.hpp"

namespace adea::results {

Recorder::Recorder(RecorderConfig config) : config_(std::move(config)) {
  if (config_.db && config_.write_in_background) {
    writer_ = std::make_unique<DbWriter>(config_.db);
  }
  on<proto::GenerationReport>([this](proto::GenerationReport&& m, runtime::Context&) {
    const auto report = std::make_shared<const proto::GenerationReport>(std::move(m));
    write(
        [report, run = config_.run](ResultsDb& db) {
          db.add_generation(run, *report);
          db.commit();
        },
        /*commits=*/true);
    if (config_.on_generation) {
      config_.on_generation(*report);
    }
  });
  on<proto::Reception>([this](proto::Reception&& m, runtime::Context&) {
    write([m = std::move(m), run = config_.run](ResultsDb& db) { db.add_reception(run, m); });
  });
  on<proto::Injection>([this](proto::Injection&& m, runtime::Context&) {
    write([m = std::move(m), run = config_.run](ResultsDb& db) { db.add_injection(run, m); });
  });
  on<proto::EvolutionFinished>([this](proto::EvolutionFinished&&, runtime::Context& ctx) {
    if (++finished_ == config_.robots) {
      write([](ResultsDb& db) { db.commit(); }, /*commits=*/true);
      if (writer_) {
        writer_->flush(); // the run is over only once its rows are in the file
      }
      ctx.runtime().request_stop();
    }
  });
}

} // namespace adea::results

#include "actors/recorder.hpp"

#include "runtime/runtime.hpp"

namespace adea::actors {

Recorder::Recorder(RecorderConfig config) : config_(std::move(config)) {
  on<proto::GenerationReport>([this](proto::GenerationReport&& m, runtime::Context&) {
    if (config_.db) {
      config_.db->add_generation(config_.run, m);
      config_.db->commit();
    }
    if (config_.on_generation) {
      config_.on_generation(m);
    }
  });
  on<proto::Reception>([this](proto::Reception&& m, runtime::Context&) {
    if (config_.db) {
      config_.db->add_reception(config_.run, m);
    }
  });
  on<proto::Injection>([this](proto::Injection&& m, runtime::Context&) {
    if (config_.db) {
      config_.db->add_injection(config_.run, m);
    }
  });
  on<proto::EvolutionFinished>([this](proto::EvolutionFinished&&, runtime::Context& ctx) {
    if (++finished_ == config_.robots) {
      if (config_.db) {
        config_.db->commit();
      }
      ctx.runtime().request_stop();
    }
  });
}

} // namespace adea::actors

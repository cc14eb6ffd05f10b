#pragma once
// An actor that hands the GA's reports to plain callbacks: how a command line or a recorder sees
// an evolution without the GA knowing who listens.
#include <functional>

#include "adea/evolution.pb.h"
#include "runtime/actor.hpp"

namespace adea::actors {

struct ReportCallbacks {
  std::function<void(const proto::GenerationReport&)> on_generation;
  std::function<void(const proto::EvolutionFinished&)> on_finished;
};

class ReportSink : public runtime::Actor {
public:
  explicit ReportSink(ReportCallbacks callbacks) : callbacks_(std::move(callbacks)) {
    on<proto::GenerationReport>([this](proto::GenerationReport&& m, runtime::Context&) {
      if (callbacks_.on_generation) {
        callbacks_.on_generation(m);
      }
    });
    on<proto::EvolutionFinished>([this](proto::EvolutionFinished&& m, runtime::Context&) {
      if (callbacks_.on_finished) {
        callbacks_.on_finished(m);
      }
    });
  }

private:
  ReportCallbacks callbacks_;
};

} // namespace adea::actors

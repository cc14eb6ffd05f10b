#include "results/recorder.hpp"

#include <stdexcept>

#include "adea/robot.pb.h"
#include "runtime/runtime.hpp"

namespace adea::results {

const char* Recorder::noun(Kind kind) {
  static constexpr const char* kNouns[kinds] = {"reception", "injection", "instantiation",
                                                "pose block", "contact"};
  return kNouns[kind];
}

std::string Recorder::nth_row(Kind kind, std::uint64_t nth) {
  return std::string(noun(kind)) + " " + std::to_string(nth + 1);
}

std::uint64_t Recorder::to_skip(Kind kind) const {
  const ResumeSkip& s = config_.skip;
  const std::uint64_t counts[kinds] = {s.receptions, s.injections, s.instantiations, s.poses,
                                       s.contacts};
  return counts[kind];
}

template <class M, class Add, class Has> void Recorder::row(Kind kind, M&& m, Add add, Has has) {
  if (mode_ == Mode::writing) {
    write([m = std::forward<M>(m), add, run = config_.run](ResultsDb& db) { add(db, run, m); });
    return;
  }
  const std::uint64_t nth = skipped_[kind]++;
  if (nth >= to_skip(kind)) {
    replay_lacks(kind, nth);
  }
  write([this, kind, nth, m = std::forward<M>(m), has, run = config_.run](ResultsDb& db) {
    if (!has(db, run, nth, m)) {
      replay_differs(nth_row(kind, nth));
    }
  });
}

bool Recorder::keep_reception(proto::Reception& r) {
  const std::uint64_t heard = receptions_heard_++;
  if (config_.receptions_every == 0 || heard % config_.receptions_every != 0) {
    return false; // thinned out: neither written nor counted among the rows to skip
  }
  if (config_.time_offset_s != 0.0) {
    r.set_t_s(r.t_s() + config_.time_offset_s);
  }
  return true;
}

void Recorder::record_reception(proto::Reception&& m) {
  if (!keep_reception(m)) {
    return;
  }
  row(
      reception, std::move(m),
      [](ResultsDb& db, std::uint32_t run, const proto::Reception& r) { db.add_reception(run, r); },
      [](ResultsDb& db, std::uint32_t run, std::uint64_t nth, const proto::Reception& r) {
        return db.has_reception(run, nth, r);
      });
}

void Recorder::record_receptions(proto::ReceptionBatch&& batch) {
  // The kept ones moved to the front, in their order; the thinned ones dropped.
  auto& rs = *batch.mutable_receptions();
  int kept = 0;
  for (int i = 0; i < rs.size(); ++i) {
    if (keep_reception(rs[i])) {
      rs.SwapElements(i, kept++);
    }
  }
  rs.DeleteSubrange(kept, rs.size() - kept);
  if (kept == 0) {
    return;
  }
  // mode_ changes only at a generation report: a batch is written or replayed whole.
  const auto run = config_.run;
  if (mode_ == Mode::writing) {
    write([batch = std::move(batch), run](ResultsDb& db) { db.add_receptions(run, batch); });
    return;
  }
  // Replaying: the kept ones are the next rows to skip, each checked. Past the database's rows,
  // those before are still checked (as one by one: a row that differs is named first), then the
  // first one missing fails the run.
  const std::uint64_t first = skipped_[reception];
  const std::uint64_t held = to_skip(reception) - first; // skipped_ never passes to_skip
  const bool lacks = static_cast<std::uint64_t>(kept) > held;
  if (lacks) {
    rs.DeleteSubrange(static_cast<int>(held), kept - static_cast<int>(held));
  }
  skipped_[reception] += static_cast<std::uint64_t>(rs.size());
  if (!rs.empty()) {
    write([this, first, batch = std::move(batch), run](ResultsDb& db) {
      for (int i = 0; i < batch.receptions_size(); ++i) {
        const std::uint64_t nth = first + static_cast<std::uint64_t>(i);
        if (!db.has_reception(run, nth, batch.receptions(i))) {
          replay_differs(nth_row(reception, nth));
        }
      }
    });
  }
  if (lacks) {
    replay_lacks(reception, first + held);
  }
}

Recorder::Recorder(RecorderConfig config) : config_(std::move(config)) {
  if (config_.db && config_.write_in_background) {
    writer_ = std::make_unique<DbWriter>(config_.db);
  }
  // The indexes are made once, at the end (end_if_done), not kept up at every row.
  write([](ResultsDb& db) { db.defer_indexes(); });
  const ResumeSkip& skip = config_.skip;
  if (skip.generations > 0) {
    mode_ = Mode::skipping;
  } else if (skip.receptions + skip.injections + skip.instantiations + skip.poses + skip.contacts >
             0) {
    throw std::invalid_argument("results recorder: rows to skip, but no generation");
  }
  const double offset = config_.time_offset_s;
  on<proto::GenerationReport>([this, offset](proto::GenerationReport&& m, runtime::Context&) {
    if (offset != 0.0) {
      m.set_t_start_s(m.t_start_s() + offset);
      m.set_t_end_s(m.t_end_s() + offset);
    }
    const auto report = std::make_shared<const proto::GenerationReport>(std::move(m));
    if (mode_ == Mode::writing) {
      write(
          [report, run = config_.run](ResultsDb& db) {
            db.add_generation(run, *report);
            db.commit();
          },
          /*commits=*/true);
    } else if (mode_ == Mode::skipping) {
      write([this, report, run = config_.run](ResultsDb& db) {
        if (!db.has_generation(run, *report)) {
          replay_differs("generation " + std::to_string(report->generation()) + " of robot " +
                         std::to_string(report->robot()));
        }
      });
      skipped_generation();
    } else {
      replay_differs("a generation after the last one");
    }
    if (config_.on_generation) {
      config_.on_generation(*report);
    }
  });
  on<proto::ReceptionBatch>(
      [this](proto::ReceptionBatch&& m, runtime::Context&) { record_receptions(std::move(m)); });
  on<proto::Reception>(
      [this](proto::Reception&& m, runtime::Context&) { record_reception(std::move(m)); });
  on<proto::Injection>([this, offset](proto::Injection&& m, runtime::Context&) {
    if (offset != 0.0) {
      m.set_t_s(m.t_s() + offset);
      for (auto& source : *m.mutable_sources()) {
        if (source.heard()) { // when its gene was heard: the same clock
          source.set_t_s(source.t_s() + offset);
        }
      }
    }
    row(
        injection, std::move(m),
        [](ResultsDb& db, std::uint32_t run, const proto::Injection& i) {
          db.add_injection(run, i);
        },
        [](ResultsDb& db, std::uint32_t run, std::uint64_t nth, const proto::Injection& i) {
          return db.has_injection(run, nth, i);
        });
  });
  on<proto::InstantiationRecord>([this, offset](proto::InstantiationRecord&& m,
                                                runtime::Context& ctx) {
    const bool final = m.final();
    if (m.cycles() > 0) { // an instantiation that never drove has nothing to say
      if (offset != 0.0) {
        m.set_t_start_s(m.t_start_s() + offset);
        m.set_t_end_s(m.t_end_s() + offset);
      }
      row(
          instantiation, std::move(m),
          [](ResultsDb& db, std::uint32_t run, const proto::InstantiationRecord& r) {
            db.add_instantiation(run, r);
          },
          [](ResultsDb& db, std::uint32_t run, std::uint64_t nth,
             const proto::InstantiationRecord& r) { return db.has_instantiation(run, nth, r); });
    }
    if (final && ending_ && awaiting_instantiations_ > 0) {
      --awaiting_instantiations_;
      end_if_done(ctx);
    }
  });
  on<proto::WorldRecordStarted>(
      [this](proto::WorldRecordStarted&&, runtime::Context& ctx) { world_ = ctx.sender(); });
  on<proto::WorldRecordBatch>([this](proto::WorldRecordBatch&& m, runtime::Context& ctx) {
    for (auto& b : *m.mutable_blocks()) {
      row(
          pose, std::move(b),
          [](ResultsDb& db, std::uint32_t run, const proto::PoseBlock& p) {
            db.add_pose_block(run, p);
          },
          [](ResultsDb& db, std::uint32_t run, std::uint64_t nth, const proto::PoseBlock& p) {
            return db.has_pose_block(run, nth, p);
          });
    }
    for (auto& c : *m.mutable_contacts()) {
      row(
          contact, std::move(c),
          [](ResultsDb& db, std::uint32_t run, const proto::ContactRecord& r) {
            db.add_contact(run, r);
          },
          [](ResultsDb& db, std::uint32_t run, std::uint64_t nth, const proto::ContactRecord& r) {
            return db.has_contact(run, nth, r);
          });
    }
    if (m.final() && ending_ && awaiting_world_) {
      awaiting_world_ = false;
      end_if_done(ctx);
    }
  });
  on<proto::EvolutionFinished>([this](proto::EvolutionFinished&&, runtime::Context& ctx) {
    finished_gas_.push_back(ctx.sender());
    if (++finished_ == config_.robots) {
      begin_end(ctx);
    }
  });
}

void Recorder::begin_end(runtime::Context& ctx) {
  ending_ = true;
  for (const auto& ga : finished_gas_) {
    if (ga) { // empty: reported from outside any actor (a test)
      ++awaiting_instantiations_;
      ctx.send(ga, proto::EndInstantiation{});
    }
  }
  if (world_) {
    awaiting_world_ = true;
    ctx.send(world_, proto::FlushWorldRecord{});
  }
  end_if_done(ctx);
}

void Recorder::end_if_done(runtime::Context& ctx) {
  if (!ending_ || awaiting_instantiations_ > 0 || awaiting_world_) {
    return;
  }
  ending_ = false;
  bool all_skipped = true;
  for (int k = 0; k < kinds; ++k) {
    all_skipped = all_skipped && skipped_[k] == to_skip(static_cast<Kind>(k));
  }
  if (mode_ == Mode::skipping || (mode_ == Mode::skipping_trailing && !all_skipped)) {
    replay_differs("the run's end");
  }
  write(
      [](ResultsDb& db) {
        db.create_indexes(); // in the last commit: a finished run's database has them
        db.commit();
      },
      /*commits=*/true);
  if (writer_) {
    writer_->flush(); // the run is over only once its rows are in the file
  }
  ctx.runtime().request_stop();
}

void Recorder::skipped_generation() {
  if (++skipped_generations_ < config_.skip.generations) {
    return;
  }
  // The last committed generation: what the killed run had written up to it is all there.
  bool equal = true, within = true;
  std::string counts;
  for (int k = 0; k < kinds; ++k) {
    const auto kind = static_cast<Kind>(k);
    equal = equal && skipped_[k] == to_skip(kind);
    within = within && skipped_[k] <= to_skip(kind);
    counts += std::string(k == 0           ? ""
                          : k + 1 == kinds ? " or "
                                           : ", ") +
              noun(kind) + "s (" + std::to_string(skipped_[k]) + ", recorded " +
              std::to_string(to_skip(kind)) + ")";
  }
  if (equal) {
    mode_ = Mode::writing;
  } else if (config_.skip.all_generations && within) {
    mode_ = Mode::skipping_trailing; // its final commit did happen
  } else {
    replay_differs("the number of " + counts + " up to the last recorded generation");
  }
}

void Recorder::replay_lacks(Kind kind, std::uint64_t nth) const {
  replay_differs(nth_row(kind, nth) + ", which the database lacks");
}

void Recorder::replay_differs(const std::string& what) const {
  throw std::runtime_error(
      "resume: " + what + ", computed again, differs from what " +
      (config_.db ? config_.db->path() : std::string("the database")) +
      " holds: its results were not made by this build of adea with this (config, seed); give "
      "another folder");
}

} // namespace adea::results

// The same multi-actor scenario, with timers, requests and jobs whose host times vary, gives
// the identical handled-message log at 1 and at 2 worker threads.
#include "tests/runtime/helpers.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace adea::runtime::testing {
namespace {

using Log = std::vector<std::string>;

std::uint64_t mix(std::uint64_t x) { // splitmix64 finaliser: a deterministic "random" cost
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// A robot: on each world tick it may start an "evaluation" job whose virtual cost and host time
// both vary; it reports results to the world, which answers each report.
class Robot : public Actor {
public:
  Robot(int id, Log* log) : id_(id) {
    on<Int64Value>([this, log](Int64Value&& m, Context& ctx) {
      if (ctx.sender() == ctx.self()) { // a job result
        busy_ = false;
        ctx.request<StringValue>(world_, i64(id_ * 1000 + m.value()), 100ms,
                                 [log, id = id_](Reply<StringValue>&& r, Context& c) {
                                   log->push_back(std::to_string(c.now().count()) + " robot" +
                                                  std::to_string(id) + " ack " +
                                                  (r.ok() ? r->value() : "timeout"));
                                 });
        return;
      }
      world_ = ctx.sender();
      const std::uint64_t h = mix(id_ * 7919 + m.value());
      if (!busy_ && h % 3 != 0) {
        busy_ = true;
        const auto cost = std::chrono::milliseconds(20 + h % 300);
        const auto host_time = std::chrono::microseconds(h % 2000);
        ctx.submit([cost, host_time, v = m.value()] {
          std::this_thread::sleep_for(host_time);
          return JobOutput{box(i64(v)), cost};
        });
      }
    });
  }

private:
  int id_;
  bool busy_ = false;
  ActorRef world_;
};

class World : public Actor {
public:
  World(std::vector<ActorRef> robots, Log* log) : robots_(std::move(robots)) {
    on<Int64Value>([log](Int64Value&& m, Context& ctx) {
      log->push_back(std::to_string(ctx.now().count()) + " world got " + std::to_string(m.value()) +
                     " from " + std::string(ctx.sender().name()));
      ctx.reply(str("ok" + std::to_string(m.value())));
    });
  }
  void started(Context& ctx) override {
    ctx.every(40ms, [this](Context& c) {
      ++tick_;
      for (auto& r : robots_) {
        c.send(r, i64(tick_));
      }
    });
  }

private:
  std::vector<ActorRef> robots_;
  std::int64_t tick_ = 0;
};

struct ScenarioRun {
  Log log;
  std::vector<std::string> trace;
};

ScenarioRun run_scenario(unsigned threads) {
  ScenarioRun out;
  RecordingTracer tracer;
  {
    Runtime rt({.threads = threads, .tracer = &tracer});
    std::vector<ActorRef> robots;
    for (int id = 1; id <= 5; ++id) {
      robots.push_back(rt.spawn<Robot>("robot" + std::to_string(id), {}, id, &out.log));
    }
    rt.spawn<World>("world", {}, robots, &out.log);
    rt.run_until(3s);
  }
  out.trace = tracer.lines();
  return out;
}

TEST(Determinism, SameHandledLogAtOneAndTwoThreads) {
  const ScenarioRun one = run_scenario(1);
  const ScenarioRun two = run_scenario(2);
  ASSERT_GT(one.log.size(), 100u); // a scenario with something in it
  ASSERT_GT(one.trace.size(), 1000u);
  EXPECT_EQ(one.log, two.log);
  EXPECT_EQ(one.trace, two.trace);
}

} // namespace
} // namespace adea::runtime::testing

// Message throughput of the runtime (virtual clock, one thread: the deterministic loop) beside
// the same pattern on a bare boost::fibers::buffered_channel, so the ratio reads off one run.
// Both sides allocate one protobuf message per item: the runtime moves exactly that pointer.
#include "runtime/runtime.hpp"

#include <benchmark/benchmark.h>
#include <boost/fiber/buffered_channel.hpp>
#include <boost/fiber/fiber.hpp>
#include <google/protobuf/wrappers.pb.h>

#include <memory>
#include <vector>

namespace {

using adea::runtime::Actor;
using adea::runtime::ActorRef;
using adea::runtime::Context;
using adea::runtime::Runtime;
using google::protobuf::Int64Value;

constexpr int batch = 10'000; // messages per benchmark iteration

Int64Value i64(std::int64_t v) {
  Int64Value m;
  m.set_value(v);
  return m;
}

class Counter : public Actor {
public:
  explicit Counter(std::int64_t* count) {
    on<Int64Value>([count](Int64Value&&, Context&) { ++*count; });
  }
};

// On Int64Value{n}: sends n messages to the target.
class Producer : public Actor {
public:
  explicit Producer(ActorRef target) {
    on<Int64Value>([target](Int64Value&& m, Context& ctx) {
      for (std::int64_t i = 0; i < m.value(); ++i) {
        ctx.send(target, i64(i));
      }
    });
  }
};

void run_producers(benchmark::State& state, int producers) {
  Runtime rt({.threads = 1});
  std::int64_t count = 0;
  auto consumer = rt.spawn<Counter>("consumer", {}, &count);
  std::vector<ActorRef> sources;
  for (int p = 0; p < producers; ++p) {
    sources.push_back(rt.spawn<Producer>("producer", {}, consumer));
  }
  rt.run_until_quiescent();
  for (auto _ : state) {
    for (auto& s : sources) {
      rt.send(s, i64(batch / producers));
    }
    rt.run_until_quiescent();
  }
  benchmark::DoNotOptimize(count);
  state.SetItemsProcessed(count);
}

void BM_RuntimeOneToOne(benchmark::State& state) {
  run_producers(state, 1);
}
void BM_RuntimeManyToOne(benchmark::State& state) {
  run_producers(state, 4);
}

void bare_producers(benchmark::State& state, int producers) {
  std::int64_t count = 0;
  for (auto _ : state) {
    boost::fibers::buffered_channel<std::unique_ptr<Int64Value>> channel(1024);
    std::vector<boost::fibers::fiber> fibers;
    for (int p = 0; p < producers; ++p) {
      fibers.emplace_back([&channel, n = batch / producers] {
        for (int i = 0; i < n; ++i) {
          channel.push(std::make_unique<Int64Value>(i64(i)));
        }
      });
    }
    fibers.emplace_back([&channel, &count, n = (batch / producers) * producers] {
      for (int i = 0; i < n; ++i) {
        std::unique_ptr<Int64Value> m;
        channel.pop(m);
        ++count;
      }
    });
    for (auto& f : fibers) {
      f.join();
    }
  }
  benchmark::DoNotOptimize(count);
  state.SetItemsProcessed(count);
}

void BM_BareChannelOneToOne(benchmark::State& state) {
  bare_producers(state, 1);
}
void BM_BareChannelManyToOne(benchmark::State& state) {
  bare_producers(state, 4);
}

// Ping sends to *peer, pong answers its sender; each step decrements the value, a round trip is
// two messages. *peer is read at handling time, so it can be set after both are spawned.
class Bouncer : public Actor {
public:
  explicit Bouncer(const ActorRef* peer, std::int64_t* round_trips) {
    on<Int64Value>([peer, round_trips](Int64Value&& m, Context& ctx) {
      if (m.value() <= 0) {
        return;
      }
      m.set_value(m.value() - 1);
      if (peer != nullptr) {
        ++*round_trips;
        ctx.send(*peer, std::move(m));
      } else {
        ctx.send(ctx.sender(), std::move(m));
      }
    });
  }
};

void BM_RuntimePingPong(benchmark::State& state) {
  Runtime rt({.threads = 1});
  std::int64_t round_trips = 0;
  ActorRef pong;
  auto ping = rt.spawn<Bouncer>("ping", {}, &pong, &round_trips);
  pong = rt.spawn<Bouncer>("pong", {}, static_cast<const ActorRef*>(nullptr), &round_trips);
  rt.run_until_quiescent();
  for (auto _ : state) {
    rt.send(ping, i64(2 * batch));
    rt.run_until_quiescent();
  }
  state.SetItemsProcessed(round_trips);
}

void BM_BareChannelPingPong(benchmark::State& state) {
  std::int64_t round_trips = 0;
  for (auto _ : state) {
    boost::fibers::buffered_channel<std::unique_ptr<Int64Value>> to_pong(2), to_ping(2);
    boost::fibers::fiber pong([&] {
      std::unique_ptr<Int64Value> m;
      while (to_pong.pop(m) == boost::fibers::channel_op_status::success) {
        m->set_value(m->value() - 1);
        to_ping.push(std::move(m));
      }
    });
    boost::fibers::fiber ping([&] {
      auto m = std::make_unique<Int64Value>(i64(2 * batch));
      for (int i = 0; i < batch; ++i) {
        m->set_value(m->value() - 1);
        to_pong.push(std::move(m));
        to_ping.pop(m);
        ++round_trips;
      }
      to_pong.close();
    });
    ping.join();
    pong.join();
  }
  state.SetItemsProcessed(round_trips);
}

} // namespace

BENCHMARK(BM_RuntimeOneToOne);
BENCHMARK(BM_BareChannelOneToOne);
BENCHMARK(BM_RuntimeManyToOne);
BENCHMARK(BM_BareChannelManyToOne);
BENCHMARK(BM_RuntimePingPong);
BENCHMARK(BM_BareChannelPingPong);

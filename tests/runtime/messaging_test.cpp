// send, FIFO per sender-receiver pair, request/response and its timeout, tracing.
#include "tests/runtime/helpers.hpp"

#include <gtest/gtest.h>

#include <map>

namespace adea::runtime::testing {
namespace {

struct Received {
  std::vector<std::pair<std::string, std::int64_t>> log; // (sender, value)
  std::mutex mutex;
};

class Recorder : public Actor {
public:
  explicit Recorder(Received* out) {
    on<Int64Value>([out](Int64Value&& m, Context& ctx) {
      std::lock_guard lock(out->mutex);
      out->log.emplace_back(std::string(ctx.sender().name()), m.value());
    });
  }
};

class Burst : public Actor {
public:
  Burst(ActorRef to, int count) : to_(to), count_(count) {}
  void started(Context& ctx) override {
    for (int i = 0; i < count_; ++i) {
      ctx.send(to_, i64(i));
    }
  }

private:
  ActorRef to_;
  int count_;
};

void expect_fifo_per_sender(Received& received, int per_sender, int senders) {
  std::map<std::string, std::vector<std::int64_t>> by_sender;
  for (auto& [from, v] : received.log) {
    by_sender[from].push_back(v);
  }
  ASSERT_EQ(by_sender.size(), static_cast<std::size_t>(senders));
  for (auto& [from, values] : by_sender) {
    ASSERT_EQ(values.size(), static_cast<std::size_t>(per_sender)) << from;
    for (int i = 0; i < per_sender; ++i) {
      EXPECT_EQ(values[i], i) << "from " << from;
    }
  }
}

TEST(Messaging, FifoPerPairVirtual) {
  Runtime rt;
  Received received;
  auto r = rt.spawn<Recorder>("recorder", {}, &received);
  rt.spawn<Burst>("a", {}, r, 200);
  rt.spawn<Burst>("b", {}, r, 200);
  EXPECT_EQ(rt.run_until_quiescent(), RunResult::quiescent);
  expect_fifo_per_sender(received, 200, 2);
}

TEST(Messaging, FifoPerPairRealClockTwoThreads) {
  Runtime rt({.clock = ClockKind::real_time, .threads = 2});
  Received received;
  auto r = rt.spawn<Recorder>("recorder", {}, &received);
  rt.spawn<Burst>("a", {}, r, 2000);
  rt.spawn<Burst>("b", {}, r, 2000);
  rt.spawn<Burst>("c", {}, r, 2000);
  EXPECT_EQ(rt.run_for(10s), RunResult::quiescent);
  std::lock_guard lock(received.mutex);
  expect_fifo_per_sender(received, 2000, 3);
}

class Doubler : public Actor {
public:
  Doubler() {
    on<Int64Value>([](Int64Value&& m, Context& ctx) { ctx.reply(i64(2 * m.value())); });
  }
};

class Silent : public Actor {
public:
  Silent() {
    on<Int64Value>([](Int64Value&&, Context&) {});
  }
};

struct Outcome {
  bool called = false;
  bool ok = false;
  ReplyError error = ReplyError::none;
  std::int64_t value = 0;
  Time at{};
};

class Asker : public Actor {
public:
  Asker(ActorRef server, Duration timeout, Outcome* out)
      : server_(server), timeout_(timeout), out_(out) {}
  void started(Context& ctx) override {
    ctx.request<Int64Value>(server_, i64(21), timeout_,
                            [out = out_](Reply<Int64Value>&& r, Context& c) {
                              out->called = true;
                              out->ok = r.ok();
                              out->error = r.error();
                              out->value = r.ok() ? r->value() : -1;
                              out->at = c.now();
                            });
  }

private:
  ActorRef server_;
  Duration timeout_;
  Outcome* out_;
};

TEST(Messaging, RequestGetsReply) {
  Runtime rt;
  Outcome out;
  auto server = rt.spawn<Doubler>("doubler");
  rt.spawn<Asker>("asker", {}, server, Duration(500ms), &out);
  EXPECT_EQ(rt.run_until_quiescent(), RunResult::quiescent);
  ASSERT_TRUE(out.called);
  EXPECT_TRUE(out.ok);
  EXPECT_EQ(out.value, 42);
  EXPECT_EQ(out.at, Time::zero()); // answered at once: the timeout timer was cancelled
  EXPECT_EQ(rt.now(), Time::zero());
}

TEST(Messaging, RequestTimesOutOnTheRuntimeClock) {
  Runtime rt;
  Outcome out;
  auto server = rt.spawn<Silent>("silent");
  rt.spawn<Asker>("asker", {}, server, Duration(500ms), &out);
  EXPECT_EQ(rt.run_until_quiescent(), RunResult::quiescent);
  ASSERT_TRUE(out.called);
  EXPECT_FALSE(out.ok);
  EXPECT_EQ(out.error, ReplyError::timeout);
  EXPECT_EQ(out.at, Time(500ms));
}

TEST(Messaging, RequestGetsReplyOnRealClock) {
  Runtime rt({.clock = ClockKind::real_time, .threads = 2});
  Outcome out;
  auto server = rt.spawn<Doubler>("doubler");
  rt.spawn<Asker>("asker", {}, server, Duration(5s), &out);
  EXPECT_EQ(rt.run_for(10s), RunResult::quiescent);
  rt.shutdown();
  EXPECT_TRUE(out.ok);
  EXPECT_EQ(out.value, 42);
}

TEST(Messaging, TracerSeesSendAndReceive) {
  RecordingTracer tracer;
  Runtime rt({.tracer = &tracer});
  Received received;
  auto r = rt.spawn<Recorder>("recorder", {}, &received);
  rt.spawn<Burst>("a", {}, r, 1);
  rt.run_until_quiescent();
  EXPECT_EQ(tracer.lines(), (std::vector<std::string>{
                                "0 send a->recorder google.protobuf.Int64Value",
                                "0 recv a->recorder google.protobuf.Int64Value",
                            }));
}

TEST(Messaging, UnhandledTypeIsAFailureNotSilence) {
  Runtime rt;
  Received received;
  auto r = rt.spawn<Recorder>("recorder", {}, &received);
  rt.send(r, str("not a number"));
  EXPECT_THROW(rt.run_until_quiescent(), std::runtime_error);
  EXPECT_EQ(rt.stats().failures, 1u);
}

} // namespace
} // namespace adea::runtime::testing

// Bounded mailboxes: drop_oldest counts what it dropped; block_sender blocks the sender.
#include "tests/runtime/helpers.hpp"

#include <gtest/gtest.h>

namespace adea::runtime::testing {
namespace {

using Events = std::vector<std::string>;

class Sink : public Actor {
public:
  explicit Sink(Events* events) {
    on<Int64Value>([events](Int64Value&& m, Context&) {
      events->push_back("got " + std::to_string(m.value()));
    });
  }
};

// Sends 0..n-1 to `to` from one handler, noting each send as it returns.
class Flooder : public Actor {
public:
  Flooder(ActorRef to, int n, Events* events) : to_(to), n_(n), events_(events) {}
  void started(Context& ctx) override {
    for (int i = 0; i < n_; ++i) {
      ctx.send(to_, i64(i));
      events_->push_back("sent " + std::to_string(i));
    }
  }

private:
  ActorRef to_;
  int n_;
  Events* events_;
};

std::vector<std::string> only(const Events& events, std::string_view prefix) {
  std::vector<std::string> out;
  for (auto& e : events) {
    if (e.starts_with(prefix)) {
      out.push_back(e);
    }
  }
  return out;
}

TEST(Mailbox, DropOldestKeepsTheNewestAndCountsTheRest) {
  Runtime rt;
  Events events;
  auto sink = rt.spawn<Sink>(
      "radio", SpawnOptions{.mailbox = {.capacity = 3, .overflow = Overflow::drop_oldest}},
      &events);
  rt.spawn<Flooder>("flooder", {}, sink, 10, &events);
  rt.run_until_quiescent();
  // The flooder never stalled: all its sends returned before the sink ran.
  EXPECT_EQ(only(events, "sent").size(), 10u);
  EXPECT_EQ(only(events, "got"), (std::vector<std::string>{"got 7", "got 8", "got 9"}));
  EXPECT_EQ(rt.stats(sink).dropped_overflow, 7u);
  EXPECT_EQ(rt.stats().dropped_overflow, 7u);
}

TEST(Mailbox, BlockSenderBlocksTheSenderAndLosesNothing) {
  Runtime rt;
  Events events;
  auto sink = rt.spawn<Sink>(
      "sink", SpawnOptions{.mailbox = {.capacity = 2, .overflow = Overflow::block_sender}},
      &events);
  rt.spawn<Flooder>("flooder", {}, sink, 10, &events);
  rt.run_until_quiescent();
  std::vector<std::string> expected_got;
  for (int i = 0; i < 10; ++i) {
    expected_got.push_back("got " + std::to_string(i));
  }
  EXPECT_EQ(only(events, "got"), expected_got);
  // The sender was held at the third send until the sink made room.
  EXPECT_EQ(events[0], "sent 0");
  EXPECT_EQ(events[1], "sent 1");
  EXPECT_EQ(events[2], "got 0");
  EXPECT_EQ(rt.stats().dropped_overflow, 0u);
}

TEST(Mailbox, UnboundedNeverBlocks) {
  Runtime rt;
  Events events;
  auto sink = rt.spawn<Sink>("sink", {}, &events);
  rt.spawn<Flooder>("flooder", {}, sink, 10, &events);
  rt.run_until_quiescent();
  EXPECT_EQ(events[9], "sent 9"); // every send returned before the sink handled one
  EXPECT_EQ(events[10], "got 0");
}

} // namespace
} // namespace adea::runtime::testing

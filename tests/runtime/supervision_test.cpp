// An exception in a handler reaches the parent, which restarts, stops or escalates.
#include "tests/runtime/helpers.hpp"

#include <gtest/gtest.h>

namespace adea::runtime::testing {
namespace {

struct Journal {
  std::vector<std::string> lines;
};

// Counts what it receives; -1 makes it throw. Each instance numbers itself, so a restart shows.
class Fragile : public Actor {
public:
  Fragile(Journal* j, int* instances) : j_(j), instance_(++*instances) {
    on<Int64Value>([this](Int64Value&& m, Context&) {
      if (m.value() < 0) {
        throw std::runtime_error("fragile broke");
      }
      sum_ += m.value();
      j_->lines.push_back("instance " + std::to_string(instance_) + " sum " + std::to_string(sum_));
    });
  }

private:
  Journal* j_;
  int instance_;
  std::int64_t sum_ = 0;
};

// Spawns one Fragile child with the given policy and forwards everything to it.
class Parent : public Actor {
public:
  Parent(Directive child_policy, Journal* j, int* child_instances, ActorRef* child)
      : policy_(child_policy), j_(j), child_instances_(child_instances), child_out_(child) {
    on<Int64Value>([this](Int64Value&& m, Context& ctx) { ctx.send(child_, std::move(m)); });
  }
  void started(Context& ctx) override {
    j_->lines.push_back("parent started");
    child_ = ctx.spawn<Fragile>("child", SpawnOptions{.on_failure = policy_}, j_, child_instances_);
    *child_out_ = child_;
  }
  Directive on_child_failure(const ChildFailure& f, Context& ctx) override {
    j_->lines.push_back("parent saw '" + describe(f.error) + "' from " +
                        std::string(f.child.name()));
    return Actor::on_child_failure(f, ctx);
  }

private:
  Directive policy_;
  Journal* j_;
  int* child_instances_;
  ActorRef* child_out_;
  ActorRef child_;
};

TEST(Supervision, RestartGivesFreshStateAndKeepsTheMailbox) {
  Runtime rt;
  Journal j;
  int instances = 0;
  ActorRef child;
  auto parent = rt.spawn<Parent>("parent", {}, Directive::restart, &j, &instances, &child);
  for (int v : {1, 2, -1, 3}) {
    rt.send(parent, i64(v));
  }
  EXPECT_EQ(rt.run_until_quiescent(), RunResult::quiescent);
  EXPECT_EQ(j.lines, (std::vector<std::string>{
                         "parent started", "instance 1 sum 1", "instance 1 sum 3",
                         "parent saw 'fragile broke' from child", "instance 2 sum 3"}));
  EXPECT_EQ(rt.stats(child).restarts, 1u);
  EXPECT_EQ(rt.stats(child).failures, 1u);
  EXPECT_FALSE(rt.stats(child).stopped);
}

TEST(Supervision, StopCountsThePendingMessages) {
  Runtime rt;
  Journal j;
  int instances = 0;
  ActorRef child;
  rt.spawn<Parent>("parent", {}, Directive::stop, &j, &instances, &child);
  rt.run_until_quiescent();
  // Queued directly in the child's mailbox, behind the failing message.
  for (int v : {1, -1, 3, 4}) {
    rt.send(child, i64(v));
  }
  rt.run_until_quiescent();
  EXPECT_EQ(j.lines, (std::vector<std::string>{"parent started", "instance 1 sum 1",
                                               "parent saw 'fragile broke' from child"}));
  EXPECT_TRUE(rt.stats(child).stopped);
  EXPECT_EQ(rt.stats(child).dropped_on_stop, 2u);
  rt.send(child, i64(5));
  EXPECT_EQ(rt.stats().dead_letters, 1u);
}

TEST(Supervision, EscalateFailsTheParentWhoseOwnPolicyApplies) {
  Runtime rt;
  Journal j;
  int instances = 0;
  ActorRef child;
  // The parent is restarted by the runtime; its child escalates to it.
  auto parent = rt.spawn<Parent>("parent", SpawnOptions{.on_failure = Directive::restart},
                                 Directive::escalate, &j, &instances, &child);
  rt.send(parent, i64(-1));
  EXPECT_EQ(rt.run_until_quiescent(), RunResult::quiescent);
  EXPECT_EQ(j.lines,
            (std::vector<std::string>{"parent started", "parent saw 'fragile broke' from child",
                                      "parent started"}));
  EXPECT_EQ(rt.stats(parent).restarts, 1u);
  EXPECT_EQ(instances, 2); // the restarted parent spawned a fresh child
}

TEST(Supervision, EscalationToTheRuntimeIsFatalAndRethrown) {
  Runtime rt;
  Journal j;
  int instances = 0;
  auto fragile = rt.spawn<Fragile>("fragile", {}, &j, &instances); // default: escalate
  rt.send(fragile, i64(-1));
  try {
    rt.run_until_quiescent();
    FAIL() << "expected the escalated exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "fragile broke");
  }
}

class StopsChildren : public Actor {
public:
  explicit StopsChildren(std::vector<ActorRef>* children) : children_(children) {}
  void started(Context& ctx) override {
    for (const char* name : {"c0", "c1", "c2"}) {
      children_->push_back(ctx.spawn<Fragile>(name, {}, &j_, &n_));
    }
  }

private:
  std::vector<ActorRef>* children_;
  Journal j_;
  int n_ = 0;
};

TEST(Supervision, StoppingAGroupStopsItsChildren) {
  Runtime rt;
  std::vector<ActorRef> children;
  auto group = rt.spawn<StopsChildren>("group", {}, &children);
  rt.run_until_quiescent();
  rt.stop(group);
  rt.run_until_quiescent();
  ASSERT_EQ(children.size(), 3u);
  EXPECT_TRUE(rt.stats(group).stopped);
  for (auto& c : children) {
    EXPECT_TRUE(rt.stats(c).stopped) << c.name();
  }
}

} // namespace
} // namespace adea::runtime::testing

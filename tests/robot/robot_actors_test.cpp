// The robot's IR transceiver and SPI driver, each alone in a runtime under the virtual clock with
// a fake hal backend written here: what goes out, when, and what is made of what comes in.
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "adea/records.pb.h"
#include "adea/robot.pb.h"
#include "robot/genome_codec.hpp"
#include "robot/ir_transceiver.hpp"
#include "robot/spi_driver.hpp"
#include "runtime/runtime.hpp"
#include "sim/evaluation.hpp"

namespace adea::robot {
namespace {

using namespace std::chrono_literals;
using runtime::Time;

// --- IrTransceiver -----------------------------------------------------------------------------

class FakeIrLink : public hal::IrLink {
public:
  explicit FakeIrLink(std::function<Time()> now) : now_(std::move(now)) {}
  void send(const proto::GenePacket& packet) override { sent.emplace_back(now_(), packet); }
  void receive(std::vector<proto::GenePacket>& out) override {
    out.insert(out.end(), inbox.begin(), inbox.end());
    inbox.clear();
  }
  void arrive(std::uint32_t index, float value, std::uint32_t sender = 3) {
    proto::GenePacket p;
    p.set_index(index);
    p.set_value(value);
    p.set_sender(sender);
    inbox.push_back(p);
  }

  std::vector<std::pair<Time, proto::GenePacket>> sent;
  std::vector<proto::GenePacket> inbox;

private:
  std::function<Time()> now_;
};

struct ProbeState {
  std::vector<proto::CollectedGenome> replies;
  std::vector<proto::Reception> receptions;
};

// Asks the transceiver for its collected genome whenever it gets a CollectRequest itself, and is
// the transceiver's recorder.
class Probe : public runtime::Actor {
public:
  Probe(runtime::ActorRef* transceiver, std::shared_ptr<ProbeState> state)
      : transceiver_(transceiver), state_(std::move(state)) {
    on<proto::CollectRequest>([this](proto::CollectRequest&&, runtime::Context& ctx) {
      ctx.request<proto::CollectedGenome>(
          *transceiver_, proto::CollectRequest{}, 1s,
          [this](runtime::Reply<proto::CollectedGenome>&& reply, runtime::Context&) {
            ASSERT_TRUE(reply.ok());
            state_->replies.push_back(reply.value());
          });
    });
    on<proto::ReceptionBatch>([this](proto::ReceptionBatch&& b, runtime::Context&) {
      for (auto& r : *b.mutable_receptions()) {
        state_->receptions.push_back(std::move(r));
      }
    });
  }

private:
  runtime::ActorRef* transceiver_;
  std::shared_ptr<ProbeState> state_;
};

sim::Genome genome_a() {
  return {0.1f, -0.2f, 0.3f, -0.4f, 0.5f, -0.6f, 0.7f, -0.8f, 0.9f, -1.0f};
}
sim::Genome genome_b() {
  return {-0.15f, 0.25f, -0.35f, 0.45f, -0.55f, 0.65f, -0.75f, 0.85f, -0.95f, 1.0f};
}

proto::Instantiate instantiate(const sim::Genome& g) {
  proto::Instantiate m;
  *m.mutable_genome() = to_msg(g);
  return m;
}

class IrTransceiverTest : public ::testing::Test {
protected:
  IrTransceiverTest() : rt_({.clock = runtime::ClockKind::virtual_time, .threads = 1}) {
    link_ = std::make_shared<FakeIrLink>([this] { return rt_.now(); });
    state_ = std::make_shared<ProbeState>();
    probe_ = rt_.spawn("probe", [this] { return std::make_unique<Probe>(&ir_, state_); });
    IrTransceiverConfig config{2, link_, 124ms, 40ms, probe_};
    ir_ = rt_.spawn("ir", [config] { return std::make_unique<IrTransceiver>(config); });
  }
  // One CollectRequest answered at the current instant.
  proto::CollectedGenome collect() {
    const auto before = state_->replies.size();
    rt_.send(probe_, proto::CollectRequest{});
    rt_.run_for(1ms);
    EXPECT_EQ(state_->replies.size(), before + 1);
    return state_->replies.empty() ? proto::CollectedGenome{} : state_->replies.back();
  }

  runtime::Runtime rt_;
  std::shared_ptr<FakeIrLink> link_;
  std::shared_ptr<ProbeState> state_;
  runtime::ActorRef probe_;
  runtime::ActorRef ir_;
};

TEST_F(IrTransceiverTest, SilentAndDeafUntilTheFirstInstantiation) {
  link_->arrive(1, 0.5f);
  rt_.run_until(1s);
  EXPECT_TRUE(link_->sent.empty());
  link_->arrive(6, 0.7f); // arrives just before the request
  const auto before = collect();
  EXPECT_FALSE(before.any_new());
  EXPECT_EQ(before.genes_heard(), 0u);
  EXPECT_EQ(before.genome().genes_size(), 0) << "no genome before an instantiation";

  rt_.send(ir_, instantiate(genome_a()));
  rt_.run_for(1ms);
  const auto after = collect();
  EXPECT_FALSE(after.any_new()) << "genes heard before the instantiation were kept";
  EXPECT_EQ(after.genes_heard(), 0u);
  EXPECT_EQ(from_msg(after.genome()), genome_a());
  EXPECT_TRUE(state_->receptions.empty());
}

TEST_F(IrTransceiverTest, BroadcastsGeneByGeneInIndexOrderOneEveryGenePeriod) {
  rt_.run_until(500ms);
  ASSERT_TRUE(link_->sent.empty());
  const Time t0 = rt_.now();
  rt_.send(ir_, instantiate(genome_a()));
  rt_.run_until(t0 + 25 * 124ms + 1ms);
  ASSERT_EQ(link_->sent.size(), 26u);
  for (std::size_t k = 0; k < link_->sent.size(); ++k) {
    const auto& [t, p] = link_->sent[k];
    EXPECT_EQ(t, t0 + static_cast<int>(k) * 124ms) << "gene " << k;
    EXPECT_EQ(p.index(), k % 10) << "gene " << k;
    EXPECT_EQ(p.value(), genome_a()[k % 10]) << "gene " << k;
  }

  // A new instantiation changes the values, not the order; it re-phases the broadcast: the next
  // gene one gene_period after it (never while the last may be on air), then one every period.
  rt_.run_for(50ms); // off the old phase: the last gene went 51 ms ago
  const Time t1 = rt_.now();
  ASSERT_EQ(link_->sent.size(), 26u);
  rt_.send(ir_, instantiate(genome_b()));
  rt_.run_until(t1 + 10 * 124ms + 1ms);
  ASSERT_EQ(link_->sent.size(), 36u);
  for (std::size_t k = 26; k < link_->sent.size(); ++k) {
    const auto& [t, p] = link_->sent[k];
    EXPECT_EQ(t, t1 + static_cast<int>(k - 25) * 124ms) << "gene " << k;
    EXPECT_EQ(p.index(), k % 10) << "gene " << k;
    EXPECT_EQ(p.value(), genome_b()[k % 10]) << "gene " << k;
  }
}

TEST_F(IrTransceiverTest, AnswersWhetherAnyGeneArrivedSinceTheLastRequest) {
  rt_.send(ir_, instantiate(genome_a()));
  rt_.run_for(200ms);
  const auto nothing = collect();
  EXPECT_FALSE(nothing.any_new());
  EXPECT_EQ(nothing.genes_heard(), 0u);
  EXPECT_EQ(from_msg(nothing.genome()), genome_a());
  ASSERT_EQ(nothing.sources_size(), sim::kGenomeLength);
  for (const auto& s : nothing.sources()) {
    EXPECT_FALSE(s.heard());
  }

  link_->arrive(4, -0.25f, 3);
  rt_.run_for(100ms); // polled meanwhile
  const Time heard_by = rt_.now();
  const auto one = collect();
  EXPECT_TRUE(one.any_new());
  EXPECT_EQ(one.genes_heard(), 1u);
  sim::Genome expected = genome_a();
  expected[4] = -0.25f;
  EXPECT_EQ(from_msg(one.genome()), expected);
  ASSERT_EQ(state_->receptions.size(), 1u);
  EXPECT_EQ(state_->receptions[0].sender(), 3u);
  EXPECT_EQ(state_->receptions[0].receiver(), 2u);
  EXPECT_EQ(state_->receptions[0].gene_index(), 4u);
  EXPECT_EQ(state_->receptions[0].value(), -0.25f);
  EXPECT_GT(state_->receptions[0].t_s(), 0.2);
  EXPECT_LE(state_->receptions[0].t_s(), std::chrono::duration<double>(heard_by).count());
  ASSERT_EQ(one.sources_size(), sim::kGenomeLength);
  for (int i = 0; i < sim::kGenomeLength; ++i) {
    EXPECT_EQ(one.sources(i).heard(), i == 4) << "gene " << i;
  }
  EXPECT_EQ(one.sources(4).sender(), 3u);
  EXPECT_EQ(one.sources(4).t_s(), state_->receptions[0].t_s()) << "heard when it was received";

  const auto again = collect();
  EXPECT_FALSE(again.any_new()) << "nothing arrived since the last request";
  EXPECT_EQ(again.genes_heard(), 1u);
  EXPECT_EQ(from_msg(again.genome()), expected) << "what was heard stays";

  // A gene arriving right before the request counts (not only what the poll saw).
  link_->arrive(5, -1.0f);
  link_->arrive(5, 1.0f); // the later one wins; both bounds are valid genes
  const auto two = collect();
  EXPECT_TRUE(two.any_new());
  EXPECT_EQ(two.genes_heard(), 2u);
  expected[5] = 1.0f;
  EXPECT_EQ(from_msg(two.genome()), expected);
  EXPECT_EQ(state_->receptions.size(), 3u);

  // After a new instantiation the unheard genes come from the new genome.
  rt_.send(ir_, instantiate(genome_b()));
  rt_.run_for(1ms);
  sim::Genome expected_b = genome_b();
  expected_b[4] = -0.25f;
  expected_b[5] = 1.0f;
  EXPECT_EQ(from_msg(collect().genome()), expected_b);
}

TEST_F(IrTransceiverTest, IgnoresMalformedPackets) {
  rt_.send(ir_, instantiate(genome_a()));
  rt_.run_for(100ms);
  link_->arrive(10, 0.1f);
  link_->arrive(4000000000u, 0.1f);
  link_->arrive(3, std::numeric_limits<float>::quiet_NaN());
  link_->arrive(3, 2.0f);
  link_->arrive(3, -1.5f);
  link_->arrive(3, std::numeric_limits<float>::infinity());
  rt_.run_for(100ms);
  link_->arrive(11, 0.5f); // and one taken by the request itself
  const auto c = collect();
  EXPECT_FALSE(c.any_new());
  EXPECT_EQ(c.genes_heard(), 0u);
  EXPECT_EQ(from_msg(c.genome()), genome_a());
  EXPECT_TRUE(state_->receptions.empty());
}

// --- SpiDriver -------------------------------------------------------------------------------

SpiDriverConfig paper_config(std::shared_ptr<hal::SpiBus> bus = nullptr) {
  SpiDriverConfig c;
  c.bus = std::move(bus);
  c.activation_full_scale_raw = 500.0f;
  c.motor_bias = 0.3f;
  c.max_wheel_speed_steps_s = 1000;
  c.period = 40ms;
  return c;
}

// ps0..ps7.
proto::SensorFrame frame(std::initializer_list<std::uint32_t> raw) {
  proto::SensorFrame f;
  f.mutable_proximity()->Add(raw.begin(), raw.end());
  return f;
}
// The same frame as the driver takes it (hal::Frame).
hal::Frame readings(std::initializer_list<std::uint32_t> raw) {
  return hal::frame_of(frame(raw));
}

// The robot's inputs are the embedded model's activations of the same readings, bit for bit,
// for every reading of the 12-bit converter and beyond it (a frame may carry any uint32): the
// quotient raw / 500 is not (it differs from the model's in the last place for 286 readings).
TEST(Drive, ActivatesEveryReadingAsTheModelDoes) {
  const auto bits = [](float f) { return std::bit_cast<std::uint32_t>(f); };
  for (const float full_scale : {500.0f, 4095.0f}) {
    for (std::uint32_t raw = 0; raw <= 4100; ++raw) {
      const auto a =
          frame_activations(readings({raw, raw, raw, raw, raw, raw, raw, raw}), full_scale);
      const float model = sim::activation_of_raw(static_cast<float>(raw), full_scale);
      for (const float x : a) {
        ASSERT_EQ(bits(x), bits(model)) << "raw " << raw << ", full scale " << full_scale;
      }
    }
  }
  // Inputs x1..x6 are ps7, ps6, ps5, ps0, ps1, ps2; a short frame reads 0 for what it lacks.
  const auto of = [](float raw) { return sim::activation_of_raw(raw, 500.0f); };
  const auto a = frame_activations(readings({50, 100, 150, 0, 0, 200, 250}), 500.0f);
  EXPECT_EQ(a, (std::array<float, 6>{0.0f, of(250), of(200), of(50), of(100), of(150)}));
  const auto top = frame_activations(readings({0xffffffffu, 0, 0, 0, 0, 0, 0, 0}), 500.0f);
  EXPECT_EQ(top[3], 1.0f);
}

// Inputs x1..x6 are ps7, ps6, ps5, ps0, ps1, ps2; activation raw / 500 saturated at 1.
TEST(Drive, HandComputedWheelSteps) {
  // ps7 = 250 -> x1 = 0.5; ps0 = 1000 -> x4 = min(2, 1) = 1; the rest 0 (their weights unused).
  // h1 = 0.4 * 0.5 = 0.2, h2 = -0.6 * 1 = -0.6
  // left = 0.5 * 0.2 + 0.25 * -0.6 + 0.3 = 0.25 -> 250; right = -0.5 * 0.2 + 1 * -0.6 + 0.3 =
  // -0.4 -> -400.
  const sim::Genome g{0.4f, 0.9f, 0.9f, -0.6f, 0.9f, 0.9f, 0.5f, 0.25f, -0.5f, 1.0f};
  const auto c = drive(g, readings({1000, 0, 0, 4095, 4095, 0, 0, 250}), paper_config());
  EXPECT_EQ(c.left_steps_s(), 250);
  EXPECT_EQ(c.right_steps_s(), -400);
}

TEST(Drive, ClampsAtFullSpeed) {
  // ps5 = 4095 -> x3 = 1: h1 = 1; left = 1 + 0.3 -> clamped 1 -> 1000; right = -1 + 0.3 = -0.7.
  const sim::Genome g{0, 0, 1.0f, 0, 0, 0, 1.0f, 0, -1.0f, 0};
  const auto c = drive(g, readings({0, 0, 0, 0, 0, 4095, 0, 0}), paper_config());
  EXPECT_EQ(c.left_steps_s(), 1000);
  EXPECT_EQ(c.right_steps_s(), -700);
  // Both saturated the other way: ps0, ps1, ps2 = 600 -> x4 = x5 = x6 = 1, h2 = -3;
  // left = 1 * -3 + 0.3 -> -1 -> -1000; right = 0.5 * -3 + 0.3 = -1.2 -> -1 -> -1000.
  const sim::Genome n{0, 0, 0, -1.0f, -1.0f, -1.0f, 0, 1.0f, 0, 0.5f};
  const auto d = drive(n, readings({600, 600, 600, 0, 0, 0, 0, 0}), paper_config());
  EXPECT_EQ(d.left_steps_s(), -1000);
  EXPECT_EQ(d.right_steps_s(), -1000);
}

TEST(Drive, RoundsToTheNearestStep) {
  // ps1 = 347 -> x5 = 0.694; h2 = 0.5 * 0.694 = 0.347.
  // left = 0.99 * 0.347 + 0.3 = 0.64353 -> 643.53 -> 644 (not 643);
  // right = 0.3 * 0.347 + 0.3 = 0.4041 -> 404.1 -> 404.
  const sim::Genome g{0, 0, 0, 0, 0.5f, 0, 0, 0.99f, 0, 0.3f};
  const auto c = drive(g, readings({0, 347, 0, 0, 0, 0, 0, 0}), paper_config());
  EXPECT_EQ(c.left_steps_s(), 644);
  EXPECT_EQ(c.right_steps_s(), 404);
}

TEST(Drive, NoReadingsGivesTheBias) {
  const auto c = drive(genome_a(), readings({0, 0, 0, 0, 0, 0, 0, 0}), paper_config());
  EXPECT_EQ(c.left_steps_s(), 300);
  EXPECT_EQ(c.right_steps_s(), 300);
}

class FakeSpiBus : public hal::SpiBus {
public:
  FakeSpiBus(std::function<Time()> now, proto::SensorFrame frame)
      : now_(std::move(now)), frame_(std::move(frame)) {}
  proto::SensorFrame exchange(const proto::MotorCommand& command) override {
    sent.emplace_back(now_(), command);
    return frame_;
  }
  std::vector<std::pair<Time, proto::MotorCommand>> sent;

private:
  std::function<Time()> now_;
  proto::SensorFrame frame_;
};

TEST(SpiDriver, WheelsStandStillUntilInstantiatedThenFollowTheController) {
  runtime::Runtime rt({.clock = runtime::ClockKind::virtual_time, .threads = 1});
  const auto bus = std::make_shared<FakeSpiBus>([&rt] { return rt.now(); },
                                                frame({1000, 0, 0, 4095, 4095, 0, 0, 250}));
  const auto config = paper_config(bus);
  const auto spi = rt.spawn("spi", [config] { return std::make_unique<SpiDriver>(config); });
  rt.run_until(410ms);
  ASSERT_EQ(bus->sent.size(), 10u); // 40, 80, ..., 400 ms
  for (std::size_t k = 0; k < bus->sent.size(); ++k) {
    EXPECT_EQ(bus->sent[k].first, static_cast<int>(k + 1) * 40ms);
    EXPECT_EQ(bus->sent[k].second.left_steps_s(), 0) << "exchange " << k;
    EXPECT_EQ(bus->sent[k].second.right_steps_s(), 0) << "exchange " << k;
  }

  rt.send(spi, instantiate({0.4f, 0.9f, 0.9f, -0.6f, 0.9f, 0.9f, 0.5f, 0.25f, -0.5f, 1.0f}));
  rt.run_until(810ms);
  ASSERT_EQ(bus->sent.size(), 20u);
  // One cycle of latency: the exchange at 440 ms carries what was chosen before (zero), and
  // computes from its frame what goes out at 480 ms.
  EXPECT_EQ(bus->sent[10].second.left_steps_s(), 0);
  EXPECT_EQ(bus->sent[10].second.right_steps_s(), 0);
  for (std::size_t k = 11; k < bus->sent.size(); ++k) {
    EXPECT_EQ(bus->sent[k].second.left_steps_s(), 250) << "exchange " << k;
    EXPECT_EQ(bus->sent[k].second.right_steps_s(), -400) << "exchange " << k;
  }
}

// --- InstantiationMeter: what a robot measures of its instantiation -------------------------

hal::Truth truth(std::uint64_t contacts, std::uint64_t ticks, double distance) {
  return {contacts, ticks, distance};
}

TEST(InstantiationMeter, HandComputedWorldFitnessAndTheWorldsTruth) {
  const sim::Genome g{0.4f, 0.9f, 0.9f, -0.6f, 0.9f, 0.9f, 0.5f, 0.25f, -0.5f, 1.0f};
  // Frame a: ps7 = 250 -> x1 = 0.5 alone: h1 = 0.2, h2 = 0; left = 0.1 + 0.3 = 0.4, right =
  // -0.1 + 0.3 = 0.2; V = 0.3, dv = 0.1, p = 0.5.
  // Frame b (Drive.HandComputedWheelSteps): left 0.25, right -0.4; V = 0.325, dv = 0.325, p = 1.
  // Averages: V = 0.3125, dv = 0.2125, p = 0.75;
  // F = 0.3125 (1 - sqrt(0.2125)) (1 - 0.75) = 0.0421111...
  hal::Frame a = readings({0, 0, 0, 0, 0, 0, 0, 250});
  hal::Frame b = readings({1000, 0, 0, 4095, 4095, 0, 0, 250});
  a.has_truth = b.has_truth = true;
  a.truth = truth(2, 5, 103.0);
  b.truth = truth(3, 6, 107.5);
  proto::Instantiate what = instantiate(g);
  what.set_generation(7);
  what.set_embedded_utility(0.25f);
  const hal::Truth before = truth(2, 5, 100.0);
  InstantiationMeter meter(what, 4, 12.0, sim::FitnessReading::product_of_averages, &before);
  meter.cycle(drive_step(g, a, paper_config()), a);
  meter.cycle(drive_step(g, b, paper_config()), b);
  const proto::InstantiationRecord r = meter.finish(12.08);
  EXPECT_EQ(r.robot(), 4u);
  EXPECT_EQ(r.generation(), 7u);
  EXPECT_EQ(from_msg(r.genome()), g);
  EXPECT_EQ(r.t_start_s(), 12.0);
  EXPECT_EQ(r.t_end_s(), 12.08);
  EXPECT_EQ(r.cycles(), 2u);
  EXPECT_EQ(r.embedded_utility(), 0.25f);
  EXPECT_NEAR(r.world_v(), 0.3125, 1e-6);
  EXPECT_NEAR(r.world_dv(), 0.2125, 1e-6);
  EXPECT_NEAR(r.world_p(), 0.75, 1e-6);
  EXPECT_NEAR(r.world_fitness(), 0.3125 * (1.0 - std::sqrt(0.2125)) * 0.25, 1e-6);
  ASSERT_TRUE(r.has_world());
  EXPECT_EQ(r.world_contacts(), 1u);
  EXPECT_EQ(r.world_contact_ticks(), 1u);
  EXPECT_NEAR(r.distance_mm(), 7.5, 1e-12);

  // Floreano and Mondada's reading: the average of the per-cycle products,
  // (0.3 (1 - sqrt(0.1)) 0.5 + 0) / 2.
  InstantiationMeter fm(what, 4, 12.0, sim::FitnessReading::average_of_products, &before);
  fm.cycle(drive_step(g, a, paper_config()), a);
  fm.cycle(drive_step(g, b, paper_config()), b);
  EXPECT_NEAR(fm.finish(12.08).world_fitness(), 0.3 * (1.0 - std::sqrt(0.1)) * 0.5 / 2, 1e-6);
}

TEST(InstantiationMeter, TheWorldsPartIsUnknownUnlessEveryFrameToldItConsistently) {
  const sim::Genome g = genome_a();
  hal::Frame told = readings({0, 0, 0, 0, 0, 0, 0, 0});
  told.has_truth = true;
  told.truth = truth(1, 1, 50.0);
  const hal::Frame silent = readings({0, 0, 0, 0, 0, 0, 0, 0});
  const auto reading = sim::FitnessReading::product_of_averages;
  { // an e-puck: no frame tells
    InstantiationMeter m(instantiate(g), 0, 0.0, reading, nullptr);
    m.cycle(drive_step(g, silent, paper_config()), silent);
    EXPECT_FALSE(m.finish(1.0).has_world());
  }
  { // one frame of two silent
    InstantiationMeter m(instantiate(g), 0, 0.0, reading, nullptr);
    m.cycle(drive_step(g, told, paper_config()), told);
    m.cycle(drive_step(g, silent, paper_config()), silent);
    EXPECT_FALSE(m.finish(1.0).has_world());
  }
  { // the counters went back (a restarted world)
    const hal::Truth before = truth(5, 9, 80.0);
    InstantiationMeter m(instantiate(g), 0, 0.0, reading, &before);
    m.cycle(drive_step(g, told, paper_config()), told);
    EXPECT_FALSE(m.finish(1.0).has_world());
  }
  { // from the world's start (no frame before): the truth itself
    InstantiationMeter m(instantiate(g), 0, 0.0, reading, nullptr);
    m.cycle(drive_step(g, told, paper_config()), told);
    const auto r = m.finish(1.0);
    ASSERT_TRUE(r.has_world());
    EXPECT_EQ(r.world_contacts(), 1u);
    EXPECT_EQ(r.distance_mm(), 50.0);
  }
  { // never drove: nothing measured
    InstantiationMeter m(instantiate(g), 0, 0.0, reading, nullptr);
    const auto r = m.finish(1.0);
    EXPECT_EQ(r.cycles(), 0u);
    EXPECT_EQ(r.world_fitness(), 0.0f);
  }
}

// Collects what the SPI driver reports.
class RecordProbe : public runtime::Actor {
public:
  explicit RecordProbe(std::shared_ptr<std::vector<proto::InstantiationRecord>> out)
      : out_(std::move(out)) {
    on<proto::InstantiationRecord>([this](proto::InstantiationRecord&& r, runtime::Context&) {
      out_->push_back(std::move(r));
    });
  }

private:
  std::shared_ptr<std::vector<proto::InstantiationRecord>> out_;
};

TEST(SpiDriver, ReportsEachInstantiationWhenTheNextBeginsAndTheLastAtTheEnd) {
  runtime::Runtime rt({.clock = runtime::ClockKind::virtual_time, .threads = 1});
  // Nothing seen: the controller drives both wheels at the bias, 0.3: V = 0.3, dv = 0, p = 0,
  // F = 0.3 exactly, over however many cycles.
  const auto bus =
      std::make_shared<FakeSpiBus>([&rt] { return rt.now(); }, frame({0, 0, 0, 0, 0, 0, 0, 0}));
  auto records = std::make_shared<std::vector<proto::InstantiationRecord>>();
  auto config = paper_config(bus);
  config.robot = 3;
  config.observer = rt.spawn("probe", [records] { return std::make_unique<RecordProbe>(records); });
  const auto spi = rt.spawn("spi", [config] { return std::make_unique<SpiDriver>(config); });
  rt.run_until(410ms);
  proto::Instantiate first = instantiate(sim::Genome{});
  first.set_generation(0);
  first.set_embedded_utility(0.5f);
  rt.send(spi, first);
  rt.run_until(810ms);
  EXPECT_TRUE(records->empty()); // still open
  proto::Instantiate second = instantiate(genome_a());
  second.set_generation(1);
  rt.send(spi, second);
  rt.run_until(1010ms);
  ASSERT_EQ(records->size(), 1u);
  const auto& r = records->at(0);
  EXPECT_EQ(r.robot(), 3u);
  EXPECT_EQ(r.generation(), 0u);
  EXPECT_EQ(r.embedded_utility(), 0.5f);
  EXPECT_NEAR(r.t_start_s(), 0.41, 1e-9);
  EXPECT_NEAR(r.t_end_s(), 0.81, 1e-9);
  EXPECT_EQ(r.cycles(), 10u); // 440, 480, ..., 800 ms
  EXPECT_NEAR(r.world_fitness(), 0.3f, 1e-6);
  EXPECT_FALSE(r.has_world());
  EXPECT_FALSE(r.final());
  rt.send(spi, proto::EndInstantiation{});
  rt.run_until(1020ms);
  ASSERT_EQ(records->size(), 2u);
  EXPECT_EQ(records->at(1).generation(), 1u);
  EXPECT_EQ(records->at(1).cycles(), 5u); // 840, ..., 1000 ms
  EXPECT_TRUE(records->at(1).final());
}

} // namespace
} // namespace adea::robot

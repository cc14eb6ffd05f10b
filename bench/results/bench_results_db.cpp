// Rows per second into the results database: receptions (a swarm's busiest table) in
// transactions of 1000 rows and of 100000, whole generation reports, one commit each, as the
// recorder writes them, and a 128-robot swarm's pattern of both, with the secondary indexes kept
// up or deferred to the end (ResultsDb::defer_indexes). (Was a timed unit test; timing belongs
// here.)
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>
#include <optional>
#include <string>

#include "results/results_db.hpp"

namespace {

namespace fs = std::filesystem;
using adea::results::ResultsDb;

// A fresh database in a directory of its own, removed with it.
struct TempDb {
  explicit TempDb(const std::string& name)
      : dir(fs::temp_directory_path() /
            ("adea_bench_db_" + std::to_string(::getpid()) + "_" + name)) {
    fs::remove_all(dir);
    db.emplace(ResultsDb::open(dir.string()));
  }
  ~TempDb() {
    db.reset();
    std::error_code ignored;
    fs::remove_all(dir, ignored);
  }
  fs::path dir;
  std::optional<ResultsDb> db;
};

void BM_Receptions(benchmark::State& state) {
  TempDb t("receptions" + std::to_string(state.range(0)));
  const std::int64_t per_commit = state.range(0);
  std::int64_t rows = 0;
  adea::proto::Reception r;
  r.set_sender(1);
  r.set_receiver(2);
  for (auto _ : state) {
    for (std::int64_t k = 0; k < per_commit; ++k, ++rows) {
      r.set_t_s(0.031 * static_cast<double>(rows));
      r.set_gene_index(static_cast<std::uint32_t>(rows % 10));
      r.set_value(0.001f * static_cast<float>(rows % 1000));
      t.db->add_reception(0, r);
    }
    t.db->commit();
  }
  state.SetItemsProcessed(rows);
}
BENCHMARK(BM_Receptions)->Arg(1000)->Arg(100000)->Unit(benchmark::kMillisecond);

// A generation report of 10 evaluated members, each with a genome of 10 genes, for robot 0.
adea::proto::GenerationReport generation_report() {
  adea::proto::GenerationReport g;
  g.set_robot(0);
  for (int m = 0; m < 10; ++m) {
    auto* o = g.add_outcomes();
    o->set_index(static_cast<std::uint32_t>(m));
    o->set_utility(0.1f * static_cast<float>(m));
    o->set_steps_run(1500);
    auto* genome = g.add_genomes();
    for (int i = 0; i < 10; ++i) {
      genome->add_genes(0.01f * static_cast<float>(i * m));
    }
  }
  *g.mutable_best_genome() = g.genomes(9);
  return g;
}

void BM_GenerationReports(benchmark::State& state) {
  TempDb t("generations");
  adea::proto::GenerationReport g = generation_report();
  std::uint32_t generation = 0;
  for (auto _ : state) {
    g.set_generation(generation++);
    t.db->add_generation(0, g);
    t.db->commit();
  }
  state.SetItemsProcessed(generation);
}
BENCHMARK(BM_GenerationReports)->Unit(benchmark::kMicrosecond);

// A 128-robot swarm's writes (adea swarm --robots 128 --set world.arena_diameter_mm=2400: about
// 400 receptions between two generation reports, heard by every robot, one commit each report),
// 1280 generation reports a pass; arg 1: the indexes deferred to the end of the pass, made
// there as the recorder makes them.
void BM_SwarmGenerations(benchmark::State& state) {
  constexpr std::uint32_t kRobots = 128, kReports = 1280, kReceptionsPerReport = 400;
  const bool deferred = state.range(0) != 0;
  std::int64_t rows = 0;
  adea::proto::GenerationReport g = generation_report();
  for (auto _ : state) {
    state.PauseTiming();
    std::optional<TempDb> temp;
    temp.emplace("swarm" + std::to_string(state.range(0)));
    TempDb& t = *temp;
    state.ResumeTiming();
    if (deferred) {
      t.db->defer_indexes();
    }
    adea::proto::ReceptionBatch batch;
    for (std::uint32_t k = 0; k < kReceptionsPerReport; ++k) {
      batch.add_receptions()->set_sender(k % kRobots);
    }
    for (std::uint32_t report = 0; report < kReports; ++report) {
      for (std::uint32_t k = 0; k < kReceptionsPerReport; ++k, ++rows) {
        auto& r = *batch.mutable_receptions(static_cast<int>(k));
        r.set_t_s(0.031 * static_cast<double>(rows));
        r.set_receiver(static_cast<std::uint32_t>((rows * 37) % kRobots));
        r.set_gene_index(static_cast<std::uint32_t>(rows % 10));
        r.set_value(0.001f * static_cast<float>(rows % 1000));
      }
      t.db->add_receptions(0, batch);
      g.set_robot(report % kRobots);
      g.set_generation(report / kRobots);
      t.db->add_generation(0, g);
      t.db->commit();
    }
    if (deferred) {
      t.db->create_indexes();
    }
    t.db->commit();
    state.PauseTiming(); // removing the files is no write
    temp.reset();
    state.ResumeTiming();
  }
  state.SetItemsProcessed(rows);
}
BENCHMARK(BM_SwarmGenerations)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

} // namespace

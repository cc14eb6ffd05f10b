#include "world/swarm.hpp"

#include <chrono>
#include <optional>

#include "results/output_folder.hpp"
#include "results/recorder.hpp"
#include "results/version.hpp"
#include "sim/config_error.hpp"
#include "sim/effective_config.hpp"
#include "world/assembly.hpp"

namespace adea::world {

namespace {

// Only what determines the results: no thread count, no wall time, so that the same
// (config, seed) gives the same database at any --threads. Also what makes a run itself: a folder
// is resumed only if all of it is equal.
results::Meta swarm_meta(const SwarmOptions& o) {
  // Every field, not only those given: the run's whole configuration.
  return {{"config", sim::complete_config_text(o.config)},
          {"seed", std::to_string(o.seed)},
          {"robots", std::to_string(o.robots)},
          {"generations", std::to_string(o.generations)},
          {"clock", o.clock == runtime::ClockKind::virtual_time ? "virtual" : "real"}};
}

// Claims o.out_dir; what the recorder must skip if it holds this run unfinished.
results::ResumeSkip claim_output(results::FolderClaim& claim, const SwarmOptions& o,
                                 const results::Meta& meta, SwarmSummary& summary) {
  results::ResumeSkip skip;
  if (!claim.require_same_run("robots", meta)) {
    return skip;
  }
  const auto& rec = claim.recorded();
  skip.generations = rec.row_count("generations");
  skip.receptions = rec.row_count("receptions");
  skip.injections = rec.row_count("injections");
  skip.instantiations = rec.row_count("instantiations");
  skip.poses = rec.row_count("poses");
  skip.contacts = rec.row_count("contacts");
  const std::uint64_t total = static_cast<std::uint64_t>(o.robots) * o.generations;
  const std::uint64_t between =
      skip.receptions + skip.injections + skip.instantiations + skip.poses + skip.contacts;
  if (skip.generations > total || (skip.generations == 0 && between > 0)) {
    claim.refuse(claim.database_path() + " holds " + std::to_string(skip.generations) +
                 " robot-generations, " + std::to_string(skip.receptions) + " receptions and " +
                 std::to_string(skip.injections) + " injections (and " +
                 std::to_string(skip.instantiations + skip.poses + skip.contacts) +
                 " rows of its world record) of a run of " + std::to_string(total) +
                 " robot-generations: not as adea leaves a folder");
  }
  skip.all_generations = skip.generations == total;
  // Finished, unless its lock file says its process never ended: killed after its last
  // generation, it may lack the receptions its final commit would have written.
  summary.already_complete = skip.all_generations && !claim.lock().found_unended();
  if (!summary.already_complete && o.clock != runtime::ClockKind::virtual_time) {
    claim.refuse(claim.database_path() + " holds this --clock real run unfinished, which cannot "
                                         "be resumed: on the real clock a run is not a function "
                                         "of its seed. Give another folder");
  }
  summary.resumed_generations = skip.generations;
  return skip;
}

// Claims o.out_dir (none given: no folder, no database) and opens its database, recording the
// run's meta in a new one. Returns no database when the folder already holds this whole run
// (summary.already_complete); `skip` is what a resume replays.
std::shared_ptr<results::ResultsDb> open_results(const SwarmOptions& o,
                                                 std::optional<results::FolderClaim>& claim,
                                                 results::ResumeSkip& skip, SwarmSummary& summary) {
  if (o.out_dir.empty()) {
    return nullptr;
  }
  claim.emplace(results::FolderClaim::claim(o.out_dir));
  const results::Meta meta = swarm_meta(o);
  skip = claim_output(*claim, o, meta, summary);
  if (summary.already_complete) {
    return nullptr;
  }
  auto db = std::make_shared<results::ResultsDb>(results::ResultsDb::open(o.out_dir));
  if (!claim->recorded().holds_results()) {
    for (const auto& [key, value] : meta) {
      db->set_meta(key, value);
    }
  }
  // The build that last started on the folder: recorded, not compared (a resume by another
  // build replays to the same rows, or fails).
  db->set_meta("version", program_version());
  if (o.clock == runtime::ClockKind::real_time) {
    db->set_meta("speed", sim::format_number(o.speed)); // as adea world's; a virtual run has none
  }
  db->commit();
  return db;
}

// The recorder: every robot's reports into `db` (if any) and into `summary`, which, like `o`,
// must outlive the runtime.
runtime::ActorRef spawn_recorder(runtime::Runtime& rt, const SwarmOptions& o,
                                 const proto::Config& config,
                                 std::shared_ptr<results::ResultsDb> db,
                                 const results::ResumeSkip& skip, SwarmSummary& summary) {
  const results::RecorderConfig rc{
      std::move(db), o.run, o.robots,
      [&o, &summary](const proto::GenerationReport& r) {
        ++summary.generations;
        summary.evaluations += static_cast<std::uint64_t>(r.outcomes_size());
        summary.simulated_steps += r.simulated_steps();
        if (r.generation() + 1 == o.generations) {
          summary.last.add(r);
        }
        if (o.on_generation) {
          o.on_generation(r);
        }
      },
      // With a second thread, SQLite works beside the event loop (DbWriter).
      /*write_in_background=*/rt.threads() > 1, skip,
      /*time_offset_s=*/0.0, config.record().receptions_every()};
  return rt.spawn("recorder", [rc] { return std::make_unique<results::Recorder>(rc); });
}

// Each robot's actor group on its own port; returns the groups' GAs, in robot order.
std::vector<runtime::ActorRef> spawn_robots(runtime::Runtime& rt, const SwarmOptions& o,
                                            const robot::RobotSetup& setup, const Ports& ports,
                                            const runtime::ActorRef& recorder) {
  std::vector<runtime::ActorRef> gas;
  for (std::uint32_t i = 0; i < o.robots; ++i) {
    robot::RobotGroupConfig rc =
        virtual_robot_config(rt, setup, i, o.seed, o.generations, ports[i], recorder);
    // Under either clock a generation takes its steps / sim_rate of clock time (the real clock
    // running at o.speed): the GAs keep the pace of the world, and genes flow between them.
    rc.pace_by_cost = true;
    rc.jobs_per_generation = o.jobs_per_generation;
    gas.push_back(robot::spawn_robot_group(rt, rc).ga);
  }
  return gas;
}

} // namespace

SwarmSummary run_swarm(const SwarmOptions& o) {
  const VirtualSwarmSetup setup = make_virtual_swarm_setup(o.config, o.robots, o.generations);
  const proto::Config& config = setup.config;

  SwarmSummary summary;
  std::optional<results::FolderClaim> claim; // held to the end of the run
  results::ResumeSkip skip;
  const std::shared_ptr<results::ResultsDb> db = open_results(o, claim, skip, summary);
  if (summary.already_complete) {
    return summary;
  }

  runtime::RuntimeOptions ro;
  ro.clock = o.clock;
  ro.threads = o.threads;
  ro.real_time_speed = o.speed;
  runtime::Runtime rt(ro);
  const runtime::ActorRef recorder = spawn_recorder(rt, o, config, db, skip, summary);
  // Under the virtual clock the world drives every robot's SPI exchange and IR poll inside its
  // own tick (one event per tick); under the real clock each driver keeps its timer.
  const Ports ports =
      make_ports(o.robots, o.clock == runtime::ClockKind::virtual_time && !o.drivers_on_timers);
  WorldActor* world_actor = nullptr;
  // Recording nothing (no out_dir): no world record to keep either.
  WorldActorConfig wc{setup.world, o.robots, o.seed, ports, db ? config.world().poses_every() : 0,
                      recorder,    {}};
  wc.on_tick = o.on_tick;
  spawn_world(rt, std::move(wc), world_actor);
  for (const auto& ga : spawn_robots(rt, o, setup.robot, ports, recorder)) {
    rt.send(ga, proto::StartEvolution{});
  }
  rt.run_until_quiescent();
  summary.virtual_time_s = runtime::to_seconds(rt.now());
  if (world_actor != nullptr) { // the run has stopped: nothing else touches the world now
    summary.genes_delivered = world_actor->medium().delivered();
    summary.genes_lost = world_actor->medium().lost();
    summary.genes_unheard = world_actor->medium().deaf();
    summary.world_ticks = world_actor->physics().tick();
  }
  rt.shutdown();
  return summary;
}

} // namespace adea::world

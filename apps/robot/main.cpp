// adea-robot: one robot's actor group (GA, simulation pool, SPI driver, IR transceiver) on the
// real clock, for a physical e-puck (--hal spidev:...) or a remote world (--hal tcp:...).
// Links no world code: the world is whatever is on the other side of the hal.
#include <google/protobuf/text_format.h>

#include <cstdio>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "apps/cli/config_loader.hpp"
#include "apps/cli/options.hpp"
#include "apps/cli/stop_signals.hpp"
#include "apps/robot/robot_hal.hpp"
#include "results/output_folder.hpp"
#include "results/recorder.hpp"
#include "results/results_db.hpp"
#include "robot/robot_group.hpp"
#include "sim/config_error.hpp"
#include "sim/model.hpp"
#include "sim/world_physics.hpp"

namespace {

using namespace adea;

const cli::CommandSpec& spec() {
  static const cli::CommandSpec s{
      "adea-robot",
      "Run one robot: its GA, embedded simulator, SPI driver and IR transceiver on the real "
      "clock, talking to an e-puck over Linux spidev or to an `adea world` over TCP. SIGINT or "
      "SIGTERM stops the motors (a zero-speed frame) and exits 0.",
      {
          {"id", "K", "this robot's id (its random streams and its body in a world)", "0"},
          {"hal", "BACKEND", "spidev:/dev/spidevB.C (an e-puck) or tcp:HOST:PORT (adea world)", ""},
          {"generations", "G",
           "generations to run, 0: until stopped (resumed: in all, those recorded included)", "0"},
          {"seed", "S", "run seed; the robot's streams derive from (seed, id)", "1"},
          {"sim-rate", "R",
           "pace the embedded simulator to R steps per wall second (sets "
           "ga.sim_rate_steps_per_s); without it, as fast as the CPU allows",
           ""},
          {"out", "DIR",
           "record generations, receptions, injections in DIR/results.sqlite; DIR is locked "
           "while the robot runs and must be new, empty or this robot's (same id, seed, "
           "config): then it resumes from the last recorded generation",
           ""},
          {"threads", "T", "runtime threads (0: all hardware threads)", "0"},
          {"config", "FILE", "text-format adea.proto.Config (see proto/adea/config.proto)", ""},
          {"set", "PATH=VALUE", "override one config field, e.g. sim.evaluation_steps=500", "",
           true},
          {"quiet", "", "no line per generation on stdout", ""},
      },
      {}};
  return s;
}

using cli::StopSignals;

int run(const cli::ParsedOptions& options, StopSignals& signals) {
  const auto id = static_cast<std::uint32_t>(*options.get_int("id", 0, 1000000));
  const auto generations =
      static_cast<std::uint32_t>(*options.get_int("generations", 0, 100000000));
  const auto seed = *options.get_u64("seed");
  const auto threads = static_cast<unsigned>(*options.get_int("threads", 0, 1024));
  const auto hal_spec = options.get("hal");
  if (!hal_spec) {
    throw cli::UsageError("--hal is required: spidev:/dev/spidevB.C or tcp:HOST:PORT");
  }
  proto::Config config = cli::load_config(options.get("config"), options.all("set"));
  const bool paced = options.has("sim-rate");
  if (paced) {
    const auto rate = *options.get_int("sim-rate", 1, 100000000);
    config.mutable_ga()->set_sim_rate_steps_per_s(static_cast<float>(rate));
  }
  const auto model = std::make_shared<const sim::Model>(sim::make_model(config.sim()));
  const sim::GaParams ga = sim::make_ga_params(config.ga());
  sim::check_run_time(ga, *model, generations);
  // The robot's hardware figures live in WorldConfig (tick, wheel speed, gene timing), checked
  // as adea swarm checks them.
  const sim::RobotTiming timing = sim::robot_timing(config.world());
  const float tick_s = timing.tick_s;
  const float gene_period_s = timing.ir_gene_period_s;
  const int max_speed = timing.max_wheel_speed_steps_s;

  std::optional<results::RobotFolder> folder; // locked while the robot runs; resumed if its own
  if (const auto out = options.get("out")) {
    std::string config_text;
    google::protobuf::TextFormat::PrintToString(config, &config_text);
    try {
      folder.emplace(results::open_robot_folder(*out, id,
                                                {{"config", config_text},
                                                 {"seed", std::to_string(seed)},
                                                 {"robot", std::to_string(id)},
                                                 {"clock", "real"}},
                                                {{"hal", *hal_spec}}, ga.population_size));
    } catch (const results::FolderRefused& e) {
      throw cli::UsageError(std::string("--out: ") + e.what());
    }
  }
  const auto db = folder ? folder->db : nullptr;

  app::RobotHal hal = app::open_robot_hal(*hal_spec, id);

  runtime::RuntimeOptions ro;
  ro.clock = runtime::ClockKind::real_time;
  ro.threads = threads;
  runtime::Runtime rt(ro);
  const bool quiet = options.has("quiet");
  const auto recorder = rt.spawn("recorder", [&] {
    results::RecorderConfig c{db, 0, 1, [quiet](const proto::GenerationReport& r) {
                                if (!quiet) {
                                  std::printf("generation %u best %.4f mean %.4f t %.2f s\n",
                                              r.generation(), r.best_utility(), r.mean_utility(),
                                              r.t_end_s());
                                  std::fflush(stdout);
                                }
                              }};
    c.time_offset_s = folder ? folder->time_offset_s : 0.0; // resumed: times go on
    return std::make_unique<results::Recorder>(std::move(c));
  });
  robot::RobotGroupConfig rc;
  rc.robot = id;
  rc.seed = seed;
  rc.model = model;
  rc.ga = ga;
  rc.generations = generations;
  rc.pace_by_cost = paced;
  rc.jobs_per_generation = static_cast<int>(rt.threads()); // the process's only robot
  rc.bus = hal.bus;
  rc.link = hal.link;
  rc.max_wheel_speed_steps_s = max_speed;
  rc.tick = runtime::from_seconds(tick_s);
  rc.gene_period = runtime::from_seconds(gene_period_s);
  rc.recorder = recorder;
  if (folder && folder->last) {
    const auto& last = *folder->last;
    rc.resume = robot::GaResume{last.generation, last.genomes, last.utilities, last.injected};
  }
  const auto group = robot::spawn_robot_group(rt, rc);
  rt.send(group.ga, proto::StartEvolution{});

  signals.watch([&rt] { rt.request_stop(); });
  rt.run_until_quiescent();
  rt.shutdown(); // no actor can drive the wheels after this
  // Motors first: the last frame the e-puck (or the world) sees says stand still.
  hal.bus->exchange(proto::MotorCommand{});
  const std::string hal_stats = hal.stats(); // before close: "lost" must mean lost while running
  hal.close();
  if (db) {
    db->commit();
  }
  std::fprintf(stderr, "adea-robot %u: stopped (%s), motors at zero; %s\n", id,
               signals.signalled() != 0 ? "signal" : "generations done", hal_stats.c_str());
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  StopSignals signals; // before any thread exists, so that every thread inherits the mask
  return cli::run_command(spec(), "", {argv + 1, argv + argc},
                          [&](const cli::ParsedOptions& options) { return run(options, signals); });
}

// rteb_sim: one closed-loop run of the planner in a simulated world, with the simulated
// Ackermann drive and RTK-GPS receiver in the loop. Writes a JSON record and an SVG picture.
//
//   rteb_sim --world SPEC [--seed N] [--noise-seed N] [--planner rteb|teb] [--options FILE.yaml]
//            [--rate HZ] [--time-limit S] [--sensor-range M] [--no-gnss]
//            [--json FILE] [--svg FILE] [--log-cycles] [--verbose] [--print-options]
//
// SPEC: density:D | narrow:P | parking:L | map:FILE[:TEST]   (see tools/sim/scenario.hpp)
// --seed seeds the world generator and, unless --noise-seed is given, the simulated noise.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "closed_loop.hpp"
#include "evaluation.hpp"
#include "scenario.hpp"

namespace {

int Usage(const char* why) {
  std::fprintf(stderr,
               "rteb_sim: %s\n"
               "usage: rteb_sim --world SPEC [--seed N] [--noise-seed N] [--planner rteb|teb]\n"
               "                [--options FILE.yaml] [--rate HZ] [--time-limit S] [--sensor-range M] [--no-gnss]\n"
               "                [--json FILE] [--svg FILE] [--log-cycles] [--verbose] [--print-options]\n"
               "SPEC: density:D | narrow:P | parking:L | map:FILE[:TEST]\n",
               why);
  return 2;
}

bool ToDouble(const char* s, double* out) {
  char* end = nullptr;
  *out = std::strtod(s, &end);
  return end != s && *end == '\0' && std::isfinite(*out);
}

// A seed: a whole number that fits the generators' 32 bits.
bool IsSeed(double v) { return v >= 0.0 && v < 4294967296.0 && v == std::floor(v); }

}  // namespace

int main(int argc, char** argv) {
  std::string world_spec, planner_name = "rteb", options_path, json_path, svg_path;
  double seed = 1.0, noise_seed = -1.0;
  bool print_options = false;
  rteb::sim::SimOptions sim;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    // The argument after a flag, or null when there is none or it is empty (an unset shell
    // variable, not a value).
    auto value = [&]() -> const char* { return i + 1 < argc && argv[i + 1][0] != '\0' ? argv[++i] : nullptr; };
    const char* v = nullptr;
    double d = 0.0;
    if (a == "--world") {
      if (!(v = value())) return Usage("--world needs a value");
      world_spec = v;
    } else if (a == "--seed") {
      if (!(v = value()) || !ToDouble(v, &seed) || !IsSeed(seed)) return Usage("--seed needs a whole number in [0, 2^32)");
    } else if (a == "--noise-seed") {
      if (!(v = value()) || !ToDouble(v, &noise_seed) || !IsSeed(noise_seed))
        return Usage("--noise-seed needs a whole number in [0, 2^32)");
    } else if (a == "--planner") {
      if (!(v = value())) return Usage("--planner needs rteb or teb");
      planner_name = v;
      if (planner_name != "rteb" && planner_name != "teb") return Usage("--planner must be rteb or teb");
    } else if (a == "--options") {
      if (!(v = value())) return Usage("--options needs a file");
      options_path = v;
    } else if (a == "--rate") {
      if (!(v = value()) || !ToDouble(v, &d) || d < 1 || d > 100) return Usage("--rate needs 1..100 Hz");
      sim.control_rate_hz = d;
    } else if (a == "--time-limit") {
      if (!(v = value()) || !ToDouble(v, &d) || d <= 0) return Usage("--time-limit needs seconds > 0");
      sim.time_limit_s = d;
    } else if (a == "--sensor-range") {
      if (!(v = value()) || !ToDouble(v, &d) || d <= 0) return Usage("--sensor-range needs metres > 0");
      sim.sensor_range_m = d;
    } else if (a == "--no-gnss") {
      sim.use_gnss = false;
    } else if (a == "--json") {
      if (!(v = value())) return Usage("--json needs a file");
      json_path = v;
    } else if (a == "--svg") {
      if (!(v = value())) return Usage("--svg needs a file");
      svg_path = v;
    } else if (a == "--verbose") {
      sim.verbose = true;
    } else if (a == "--log-cycles") {
      sim.record_cycles = true;
    } else if (a == "--print-options") {
      print_options = true;
    } else if (a == "--help" || a == "-h") {
      Usage("help");
      return 0;
    } else {
      return Usage(("unknown argument '" + a + "'").c_str());
    }
  }

  rteb::PlannerOptions options;
  if (!options_path.empty()) {
    rteb::Result<rteb::PlannerOptions> loaded = rteb::LoadPlannerOptions(options_path);
    if (!loaded) {
      std::fprintf(stderr, "rteb_sim: %s\n", loaded.error().c_str());
      return 1;
    }
    options = loaded.value();
  }
  // As rteb_eval's goal-alignment experiment: without --options, a parking world gets the
  // parking adjustment (the default 0.5 m band margin does not fit the slot).
  if (options_path.empty() && world_spec.rfind("parking:", 0) == 0) {
    options = rteb::sim::ParkingAdjustment(options);
    std::fprintf(stderr, "rteb_sim: parking world without --options: using the parking adjustment "
                         "(goal_aligner.approach_in_reverse, teb.min_obstacle_dist_m 0.25, inflation 0.4)\n");
  }
  if (planner_name == "teb") options = rteb::sim::TebBaselineOptions(options);
  if (print_options) {
    std::printf("%s", rteb::PlannerOptionsToYaml(options).c_str());
    return 0;
  }
  if (world_spec.empty()) return Usage("--world is required");

  rteb::Result<rteb::sim::World> world = rteb::sim::MakeWorld(world_spec, static_cast<std::uint32_t>(seed));
  sim.seed = static_cast<std::uint32_t>(noise_seed >= 0.0 ? noise_seed : seed);
  if (!world) {
    std::fprintf(stderr, "rteb_sim: %s\n", world.error().c_str());
    return 1;
  }
  const rteb::Status valid = rteb::sim::ValidateWorld(world.value(), options.footprint);
  if (!valid) {
    std::fprintf(stderr, "rteb_sim: %s\n", valid.message().c_str());
    return 1;
  }

  const rteb::sim::RunRecord run = rteb::sim::RunClosedLoop(world.value(), options, sim);
  const rteb::sim::RunMetrics& m = run.metrics;
  std::printf("%s %s: %s after %.1f s, %.2f m, effort %.2f, %d recoveries, planning median %.2f ms (%.0f Hz), p95 %.2f ms\n",
              world.value().name.c_str(), planner_name.c_str(), m.end_reason.c_str(), m.time_s, m.distance_m,
              m.control_effort, m.recoveries, m.plan_ms_median, m.planning_hz_median, m.plan_ms_p95);
  int rc = m.success ? 0 : 3;
  if (!json_path.empty()) {
    std::ofstream out(json_path, std::ios::trunc);
    out << rteb::sim::RunToJson(world.value(), planner_name, run) << "\n";
    out.close();  // a write error may show only when the buffer is flushed
    if (!out) {
      std::fprintf(stderr, "rteb_sim: cannot write '%s'\n", json_path.c_str());
      rc = 1;
    }
  }
  if (!svg_path.empty()) {
    if (rteb::sim::WriteRunSvg(world.value(), run, options.footprint, world.value().name + " / " + planner_name,
                               svg_path)) {
      std::printf("picture: %s\n", svg_path.c_str());
    } else {
      std::fprintf(stderr, "rteb_sim: cannot write '%s'\n", svg_path.c_str());
      rc = 1;
    }
  }
  return rc;
}

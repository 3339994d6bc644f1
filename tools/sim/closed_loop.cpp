#include "closed_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "rteb/core/collision.hpp"
#include "rteb/hal/nmea_stream_reader.hpp"
#include "rteb/hal/rtk_gps_localizer.hpp"
#include "rteb/hal/simulated_drive.hpp"
#include "rteb/hal/simulated_gnss_receiver.hpp"
#include "sensor.hpp"
#include "text.hpp"
#include "rteb/core/svg_writer.hpp"

namespace rteb::sim {

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double pos = p * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(values.size() - 1, lo + 1);
  return values[lo] + (values[hi] - values[lo]) * (pos - static_cast<double>(lo));
}

PeriodMotion DriveControlPeriod(hal::SimulatedAckermannDrive& drive, double t_s, double dt_s,
                                const OccupancyGrid& truth, const Footprint& footprint, RunMetrics* metrics) {
  RunMetrics& m = *metrics;
  const int sub_steps = std::max(1, static_cast<int>(std::ceil(dt_s / drive.options().max_integration_step_s - 1e-9)));
  const double h = dt_s / sub_steps;
  PeriodMotion motion;
  motion.pose = drive.pose();
  motion.speed_mps = drive.speed_mps();
  for (int i = 0; i < sub_steps && !motion.collided; ++i) {
    drive.Step(h);
    const Pose2 after = drive.pose();
    const double v = drive.speed_mps();
    const double w = AngleDiff(after.theta(), motion.pose.theta()) / h;
    m.distance_m += Distance(motion.pose, after);
    m.control_effort += (v * v + w * w) * h;
    m.time_s = t_s + (i + 1) * h;
    motion.pose = after;
    motion.speed_mps = v;
    motion.collided = FootprintCollides(truth, footprint, after);
  }
  return motion;
}

RunRecord RunClosedLoop(const World& world, const PlannerOptions& planner_options, const SimOptions& sim) {
  RunRecord run;
  RunMetrics& m = run.metrics;
  const AckermannModel& model = planner_options.vehicle;
  const Footprint& footprint = planner_options.footprint;
  const double dt = 1.0 / sim.control_rate_hz;

  Planner planner(planner_options);
  RouteFollower route;
  route.SetRoute(world.route);

  hal::SimulatedDriveOptions drive_options;
  drive_options.model = model;
  hal::SimulatedAckermannDrive drive(drive_options);
  drive.Reset(world.start);

  hal::SimulatedGnssOptions gnss_options;
  gnss_options.seed = sim.seed;
  hal::SimulatedGnssReceiver receiver(gnss_options);
  hal::NmeaStreamReader reader;
  hal::RtkGpsLocalizer localizer(gnss_options.datum);

  RangeSensor sensor(RangeSensor::Options{sim.sensor_range_m, 1440});
  run.known = OccupancyGrid(world.truth.width(), world.truth.height(), world.truth.resolution(),
                            world.truth.origin(), CellState::kUnknown, world.truth.frame_id());

  std::vector<double> plan_ms;
  Pose2 estimate = world.start;
  int last_direction = 0;
  const double max_time = sim.time_limit_s;
  m.end_reason = "timeout";
  for (int k = 0;; ++k) {
    const double t = k * dt;
    const Pose2 truth = drive.pose();
    run.driven.push_back(truth);
    run.speeds.push_back(drive.speed_mps());
    m.final_position_error_m = Distance(truth, world.goal());
    m.final_heading_error_rad = std::abs(AngleDiff(truth.theta(), world.goal().theta()));
    if (m.final_position_error_m <= sim.goal_position_tolerance_m &&
        m.final_heading_error_rad <= sim.goal_heading_tolerance_rad) {
      m.success = true;
      m.end_reason = "goal";
      break;
    }
    if (t >= max_time) {
      m.timeout = true;
      break;
    }
    // No progress for stuck_time_s: the run has failed (it would only time out).
    const std::size_t window_cycles = static_cast<std::size_t>(sim.stuck_time_s * sim.control_rate_hz);
    if (sim.stuck_time_s > 0.0 && run.driven.size() > window_cycles &&
        Distance(run.driven.back(), run.driven[run.driven.size() - 1 - window_cycles]) < sim.stuck_distance_m) {
      m.timeout = true;
      m.end_reason = "stuck";
      break;
    }

    // Localisation: receiver -> NMEA bytes -> parser -> localiser.
    if (sim.use_gnss) {
      for (const std::string& sentence : receiver.Sample(truth, t))
        for (const hal::NmeaParseResult& r : reader.Feed(sentence)) localizer.AddParseResult(r, t);
      const hal::LocalizedPose fix = localizer.GetPose(t);
      if (fix.ok()) {
        estimate = fix.pose_in_map;
      } else {  // dead reckoning from the last fix
        const double v = drive.speed_mps(), w = v * std::tan(drive.steering_rad()) / model.wheelbase_m;
        estimate = Pose2(estimate.x() + v * std::cos(estimate.theta()) * dt,
                         estimate.y() + v * std::sin(estimate.theta()) * dt, estimate.theta() + w * dt);
      }
    } else {
      estimate = truth;
    }

    // Sensing and the local window.
    sensor.Observe(world.truth, truth.position(), &run.known);
    const OccupancyGrid window = ExtractWindow(run.known, estimate.position(), sim.local_window_m, CellState::kOccupied);

    RobotState state;
    state.pose = estimate;
    state.v_mps = drive.speed_mps();
    state.omega_radps = state.v_mps * std::tan(drive.steering_rad()) / model.wheelbase_m;
    const GlobalPath path = route.Update(estimate);
    const auto t0 = std::chrono::steady_clock::now();
    const PlanResult plan = planner.Plan(state, path, window);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    plan_ms.push_back(ms);
    run.last_message = plan.message;
    if (sim.verbose)
      std::fprintf(stderr, "t=%.1f pose (%.2f, %.2f, %.2f) goal (%.2f, %.2f) %s\n", t, estimate.x(), estimate.y(),
                   estimate.theta(), plan.diagnostics.local_goal.x(), plan.diagnostics.local_goal.y(),
                   plan.BriefReport().c_str());
    if (plan.diagnostics.recovery_ran) {
      ++m.recoveries;
      run.recovery_points.push_back(truth.position());
    }
    if (sim.band_every_n_cycles > 0 && k % sim.band_every_n_cycles == 0 && !plan.trajectory.empty())
      run.bands.push_back(plan.trajectory);

    hal::DriveCommand command;
    if (!plan.command.stop) {
      command.speed_mps = plan.command.speed_mps;
      command.steering_rad = plan.command.steering_rad;
    }
    drive.SendCommand(command);
    if (sim.record_cycles) {
      CycleRecord c;
      c.time_s = t;
      c.truth = truth;
      c.estimate = estimate;
      c.speed_mps = command.speed_mps;
      c.steering_rad = command.steering_rad;
      c.status = plan.status;
      c.recovery = plan.diagnostics.recovery_ran;
      c.plan_ms = ms;
      run.cycles.push_back(c);
    }

    const PeriodMotion motion = DriveControlPeriod(drive, t, dt, world.truth, footprint, &m);
    const double v = motion.speed_mps;
    ++m.cycles;
    const int direction = std::abs(v) < 1e-3 ? 0 : (v > 0 ? 1 : -1);
    if (direction != 0) {
      if (last_direction != 0 && direction != last_direction) ++m.direction_changes;
      last_direction = direction;
    }
    if (motion.collided) {
      run.driven.push_back(motion.pose);
      run.speeds.push_back(v);
      // The final errors are those of the pose the run ends at, the colliding one.
      m.final_position_error_m = Distance(motion.pose, world.goal());
      m.final_heading_error_rad = std::abs(AngleDiff(motion.pose.theta(), world.goal().theta()));
      m.collision = true;
      m.end_reason = "collision";
      break;
    }
  }
  m.plan_ms_median = Percentile(plan_ms, 0.5);
  m.plan_ms_p95 = Percentile(plan_ms, 0.95);
  m.plan_ms_max = plan_ms.empty() ? 0.0 : *std::max_element(plan_ms.begin(), plan_ms.end());
  m.planning_hz_median = m.plan_ms_median > 0.0 ? 1000.0 / m.plan_ms_median : 0.0;
  return run;
}

bool WriteRunSvg(const World& world, const RunRecord& run, const Footprint& footprint, const std::string& title,
                 const std::string& path) {
  const OccupancyGrid& g = world.truth;
  const double w = g.width() * g.resolution(), h = g.height() * g.resolution();
  const double scale = std::max(4.0, std::min(25.0, 1600.0 / std::max(w, h)));
  SvgWriter svg(g.origin().x(), g.origin().y(), w, h, scale);
  svg.Cells(g, CellState::kOccupied, "#c8c8c8");
  svg.Cells(run.known, CellState::kOccupied, "#303030");
  std::vector<Eigen::Vector2d> route = {world.start.position()};
  for (const Pose2& p : world.route) route.push_back(p.position());
  svg.Polyline(route, "#7a7aff", 1.5, 0.8, "6,4");
  for (const Trajectory& band : run.bands) {
    std::vector<Eigen::Vector2d> pts;
    for (const auto& p : band.points) pts.push_back(p.pose.position());
    svg.Polyline(pts, "#2ca02c", 1.0, 0.5);
  }
  double vmax = 1e-3;
  for (double v : run.speeds) vmax = std::max(vmax, std::abs(v));
  for (std::size_t i = 1; i < run.driven.size(); ++i) {
    const double v = run.speeds[i];
    svg.Polyline({run.driven[i - 1].position(), run.driven[i].position()}, SvgWriter::Ramp(std::abs(v) / vmax), 3.0,
                 1.0, v < -1e-3 ? "3,2" : "");
  }
  for (const auto& p : run.recovery_points) svg.Circle(p, 0.25, "none", "#d62728");
  svg.Body(footprint, world.start, "#1f77b4", 2.0);
  svg.Body(footprint, world.goal(), "#ff7f0e", 2.0);
  if (!run.driven.empty()) svg.Body(footprint, run.driven.back(), run.metrics.success ? "#2ca02c" : "#d62728", 2.0);
  std::ostringstream caption;
  caption.precision(3);
  caption << title << " — " << run.metrics.end_reason << ", " << run.metrics.distance_m << " m, " << run.metrics.time_s
          << " s, effort " << run.metrics.control_effort << ", recoveries " << run.metrics.recoveries
          << " (speed: blue slow, red fast; dashed = reverse; red circles = recovery)";
  svg.Text({g.origin().x() + 0.5, g.origin().y() + h - 0.8}, caption.str(), 14);
  return svg.Save(path);
}

std::string RunToJson(const World& world, const std::string& planner_name, const RunRecord& run) {
  const RunMetrics& m = run.metrics;
  std::ostringstream os;
  os << "{\"world\": " << JsonString(world.name) << ", \"planner\": " << JsonString(planner_name)
     << ", \"success\": " << (m.success ? "true" : "false") << ", \"collision\": " << (m.collision ? "true" : "false")
     << ", \"timeout\": " << (m.timeout ? "true" : "false") << ", \"end_reason\": " << JsonString(m.end_reason)
     << ", \"distance_m\": " << JsonNumber(m.distance_m) << ", \"time_s\": " << JsonNumber(m.time_s)
     << ", \"control_effort\": " << JsonNumber(m.control_effort)
     << ", \"final_position_error_m\": " << JsonNumber(m.final_position_error_m)
     << ", \"final_heading_error_rad\": " << JsonNumber(m.final_heading_error_rad)
     << ", \"plan_ms_median\": " << JsonNumber(m.plan_ms_median)
     << ", \"plan_ms_p95\": " << JsonNumber(m.plan_ms_p95) << ", \"plan_ms_max\": " << JsonNumber(m.plan_ms_max)
     << ", \"planning_hz_median\": " << JsonNumber(m.planning_hz_median)
     << ", \"cycles\": " << m.cycles << ", \"recoveries\": " << m.recoveries
     << ", \"direction_changes\": " << m.direction_changes << ", \"last_message\": " << JsonString(run.last_message);
  if (!run.cycles.empty()) {
    os << ", \"cycle_log\": [";
    for (std::size_t i = 0; i < run.cycles.size(); ++i) {
      const CycleRecord& c = run.cycles[i];
      os << (i ? ", " : "") << "{\"t\": " << JsonNumber(c.time_s) << ", \"x\": " << JsonNumber(c.truth.x())
         << ", \"y\": " << JsonNumber(c.truth.y()) << ", \"theta\": " << JsonNumber(c.truth.theta())
         << ", \"est_x\": " << JsonNumber(c.estimate.x()) << ", \"est_y\": " << JsonNumber(c.estimate.y())
         << ", \"v\": " << JsonNumber(c.speed_mps)
         << ", \"steering\": " << JsonNumber(c.steering_rad) << ", \"status\": " << JsonString(ToString(c.status))
         << ", \"recovery\": " << (c.recovery ? "true" : "false") << ", \"plan_ms\": " << JsonNumber(c.plan_ms) << "}";
    }
    os << "]";
  }
  os << "}";
  return os.str();
}

}  // namespace rteb::sim

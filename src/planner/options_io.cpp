// PlannerOptions <-> YAML. One list of fields per options struct (the Visit* functions) serves
// both reading and writing, so the two cannot drift apart, and reading rejects every key that
// is not in the list.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "rteb/core/file_io.hpp"
#include "rteb/planner/planner.hpp"

namespace rteb {
namespace {

// An enum's values with their names (the component's ToString).
template <typename E>
struct EnumNames {
  std::vector<E> values;
};

template <typename E>
std::vector<std::string> NamesOf(const EnumNames<E>& names) {
  std::vector<std::string> out;
  for (E v : names.values) out.push_back(ToString(v));
  return out;
}

// Reads the fields of one section from a YAML mapping, recording errors.
class Reader {
 public:
  Reader(const YAML::Node& node, std::string section, std::string* error)
      : node_(node), section_(std::move(section)), error_(error) {}

  void operator()(const char* key, double& v, bool allow_infinity = false) {
    double x;
    if (!Convert(key, &x, "a number")) return;
    if (std::isnan(x) || (std::isinf(x) && !(allow_infinity && x > 0)))
      return Fail(key, "must be finite, got '" + Text(node_[key]) + "'");
    v = x;
  }
  // Integers are read in base 10 only: yaml-cpp's own conversion would read "010" as octal 8.
  void operator()(const char* key, int& v) {
    const YAML::Node n = Take(key);
    if (!n || !error_->empty()) return;
    const std::string text = n.IsScalar() ? n.Scalar() : std::string();
    const char* first = text.c_str() + (!text.empty() && text[0] == '+' ? 1 : 0);
    const char* last = text.c_str() + text.size();
    int x = 0;
    const auto [end, ec] = std::from_chars(first, last, x, 10);
    if (text.empty() || ec != std::errc() || end != last) return Fail(key, "must be an integer, got '" + Text(n) + "'");
    v = x;
  }
  void operator()(const char* key, bool& v) { Convert(key, &v, "true or false"); }
  void operator()(const char* key, std::string& v) {
    const YAML::Node n = Take(key);
    if (!n || !error_->empty()) return;
    if (!n.IsScalar()) return Fail(key, "must be a string");
    v = n.Scalar();
  }
  template <typename E>
  void Enum(const char* key, E& v, const EnumNames<E>& names) {
    const YAML::Node n = Take(key);
    if (!n || !error_->empty()) return;
    const std::string text = n.IsScalar() ? n.Scalar() : std::string();
    for (E candidate : names.values) {
      if (text == ToString(candidate)) {
        v = candidate;
        return;
      }
    }
    std::string all;
    for (const std::string& s : NamesOf(names)) all += (all.empty() ? "" : ", ") + s;
    Fail(key, "must be one of " + all + ", got '" + Text(n) + "'");
  }
  // A nested section.
  template <typename F>
  void Section(const char* key, F&& visit) {
    const YAML::Node n = Take(key);
    if (!n || !error_->empty()) return;
    if (!n.IsMap()) return Fail(key, "must be a mapping of options");
    Reader inner(n, Name(key), error_);
    visit(inner);
    inner.CheckUnknownKeys();
  }
  // Any key of the mapping no field asked for, and any key given twice (of which yaml-cpp
  // would return the first and drop the rest).
  void CheckUnknownKeys() {
    if (!error_->empty()) return;
    std::set<std::string> seen;
    for (const auto& kv : node_) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
      if (!taken_.count(key)) {
        *error_ = "unknown option '" + Name(key.c_str()) + "'";
        return;
      }
      if (!seen.insert(key).second) {
        *error_ = "option '" + Name(key.c_str()) + "' given twice";
        return;
      }
    }
  }

 private:
  // Reads `key` as a T into *out; false when it is absent, an error was already recorded, or
  // it does not convert (then the error says it "must be <what>").
  template <typename T>
  bool Convert(const char* key, T* out, const char* what) {
    const YAML::Node n = Take(key);
    if (!n || !error_->empty()) return false;
    try {
      *out = n.as<T>();
      return true;
    } catch (const YAML::Exception&) {
      Fail(key, std::string("must be ") + what + ", got '" + Text(n) + "'");
      return false;
    }
  }
  YAML::Node Take(const char* key) {
    taken_.insert(key);
    return node_[key];
  }
  std::string Name(const char* key) const { return section_.empty() ? key : section_ + "." + key; }
  static std::string Text(const YAML::Node& n) { return n.IsScalar() ? n.Scalar() : "<not a scalar>"; }
  void Fail(const char* key, const std::string& what) {
    if (error_->empty()) *error_ = "option '" + Name(key) + "' " + what;
  }

  YAML::Node node_;
  std::string section_;
  std::string* error_;
  std::set<std::string> taken_;
};

// The shortest decimal text that reads back as exactly `v`.
std::string ShortestRoundTrip(double v) {
  char buf[40];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof(buf), "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

// Writes the fields of one section as YAML.
class Writer {
 public:
  explicit Writer(YAML::Emitter* out) : out_(out) {}
  void operator()(const char* key, double v, bool = false) {
    *out_ << YAML::Key << key << YAML::Value;
    if (std::isnan(v)) {
      *out_ << ".nan";
    } else if (std::isinf(v)) {
      *out_ << (v > 0 ? ".inf" : "-.inf");
    } else {
      *out_ << ShortestRoundTrip(v);
    }
  }
  void operator()(const char* key, int v) { *out_ << YAML::Key << key << YAML::Value << v; }
  void operator()(const char* key, bool v) { *out_ << YAML::Key << key << YAML::Value << v; }
  void operator()(const char* key, const std::string& v) { *out_ << YAML::Key << key << YAML::Value << v; }
  template <typename E>
  void Enum(const char* key, E v, const EnumNames<E>&) {
    *out_ << YAML::Key << key << YAML::Value << ToString(v);
  }
  template <typename F>
  void Section(const char* key, F&& visit) {
    *out_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
    visit(*this);
    *out_ << YAML::EndMap;
  }

 private:
  YAML::Emitter* out_;
};

// ---- the field lists (O is the options struct, const or not; V a Reader or Writer) ----

template <typename V, typename O>
void VisitVehicle(V& v, O& o) {
  v("wheelbase_m", o.wheelbase_m);
  v("max_steering_rad", o.max_steering_rad);
  v("max_speed_mps", o.max_speed_mps);
  v("max_reverse_speed_mps", o.max_reverse_speed_mps);
  v("max_accel_mps2", o.max_accel_mps2);
  v("max_steering_rate_radps", o.max_steering_rate_radps);
}

template <typename V, typename O>
void VisitFootprint(V& v, O& o) {
  v("front_m", o.front_m);
  v("rear_m", o.rear_m);
  v("width_m", o.width_m);
}

template <typename V, typename O>
void VisitCollisionPolicy(V& v, O& o) {
  v("unknown_is_occupied", o.unknown_is_occupied);
  v("outside_is_occupied", o.outside_is_occupied);
}

template <typename V, typename O>
void VisitDistanceMap(V& v, O& o) {
  v.Enum("unknown_cells", o.unknown_cells, EnumNames<UnknownCellPolicy>{{UnknownCellPolicy::kFree, UnknownCellPolicy::kObstacle}});
  v.Enum("outside", o.outside, EnumNames<OutsideMapPolicy>{{OutsideMapPolicy::kFree, OutsideMapPolicy::kWall}});
  v("max_distance_m", o.max_distance_m, true);
  v("d_obs_max_m", o.d_obs_max_m);
  v("lambda_v_m", o.lambda_v_m);
  v.Enum("falloff", o.falloff, EnumNames<VoronoiFalloff>{{VoronoiFalloff::kPaper, VoronoiFalloff::kDolgov}});
  v("prune_spurs", o.prune_spurs);
  v("spur_min_angle_rad", o.spur_min_angle_rad);
}

template <typename V, typename O>
void VisitFeasibility(V& v, O& o) {
  v("check_poses", o.check_poses);
  v("lookahead_m", o.lookahead_m);
  v("collision_lookahead_m", o.collision_lookahead_m);
  v("interpolation_step_m", o.interpolation_step_m);
  v("interpolation_step_rad", o.interpolation_step_rad);
  v("velocity_tolerance", o.velocity_tolerance);
  v("turning_radius_tolerance", o.turning_radius_tolerance);
  v("check_turning_radius", o.check_turning_radius);
  v("nonholonomic_tolerance_rad", o.nonholonomic_tolerance_rad);
  v.Section("collision_policy", [&](auto& s) { VisitCollisionPolicy(s, o.collision_policy); });
}

template <typename V, typename O>
void VisitTeb(V& v, O& o) {
  v("footprint_circles", o.footprint_circles);
  v("max_angular_speed_radps", o.max_angular_speed_radps);
  v("max_angular_accel_radps2", o.max_angular_accel_radps2);
  v("dt_ref_s", o.dt_ref_s);
  v("dt_hysteresis_s", o.dt_hysteresis_s);
  v("min_samples", o.min_samples);
  v("max_samples", o.max_samples);
  v("auto_resize", o.auto_resize);
  v("min_dt_s", o.min_dt_s);
  v("allow_init_with_backwards_motion", o.allow_init_with_backwards_motion);
  v("reinit_goal_distance_m", o.reinit_goal_distance_m);
  v("reinit_goal_angle_rad", o.reinit_goal_angle_rad);
  v("prune_lookahead_poses", o.prune_lookahead_poses);
  v("free_goal_velocity", o.free_goal_velocity);
  v("outer_iterations", o.outer_iterations);
  v("inner_iterations", o.inner_iterations);
  v("penalty_epsilon", o.penalty_epsilon);
  v("function_tolerance", o.function_tolerance);
  v.Enum("linear_solver", o.linear_solver,
         EnumNames<TebLinearSolver>{{TebLinearSolver::kSparseNormalCholeskySuiteSparse,
                                     TebLinearSolver::kSparseNormalCholeskyEigen,
                                     TebLinearSolver::kSparseNormalCholeskyCxSparse,
                                     TebLinearSolver::kDenseNormalCholesky, TebLinearSolver::kDenseQr,
                                     TebLinearSolver::kDenseSchur, TebLinearSolver::kSparseSchur,
                                     TebLinearSolver::kIterativeSchur, TebLinearSolver::kCgnr}});
  v("weight_optimal_time", o.weight_optimal_time);
  v("weight_max_velocity", o.weight_max_velocity);
  v("weight_max_angular_velocity", o.weight_max_angular_velocity);
  v("weight_acceleration", o.weight_acceleration);
  v("weight_angular_acceleration", o.weight_angular_acceleration);
  v("weight_kinematics_nh", o.weight_kinematics_nh);
  v("weight_kinematics_turning_radius", o.weight_kinematics_turning_radius);
  v("weight_kinematics_forward_drive", o.weight_kinematics_forward_drive);
  v("weight_obstacle", o.weight_obstacle);
  v("weight_inflation", o.weight_inflation);
  v("weight_viapoint", o.weight_viapoint);
  v("weight_shortest_path", o.weight_shortest_path);
  v("weight_adapt_factor", o.weight_adapt_factor);
  v("min_obstacle_dist_m", o.min_obstacle_dist_m);
  v("inflation_dist_m", o.inflation_dist_m);
  v("obstacle_samples_per_segment", o.obstacle_samples_per_segment);
  v("check_feasibility", o.check_feasibility);
  v("retime_speed_violations", o.retime_speed_violations);
  v.Section("feasibility", [&](auto& s) { VisitFeasibility(s, o.feasibility); });
}

template <typename V, typename O>
void VisitHybridAStar(V& v, O& o) {
  v("steering_resolution", o.steering_resolution);
  v("arc_resolution", o.arc_resolution);
  v("max_arc_length_m", o.max_arc_length_m);
  v("allow_reverse", o.allow_reverse);
  v("forward_weight", o.forward_weight);
  v("backward_weight", o.backward_weight);
  v("steering_weight", o.steering_weight);
  v("steering_change_weight", o.steering_change_weight);
  v("gear_switch_penalty", o.gear_switch_penalty);
  v.Enum("heuristic", o.heuristic,
         EnumNames<HybridAStarHeuristic>{{HybridAStarHeuristic::kPaper, HybridAStarHeuristic::kAdmissible,
                                          HybridAStarHeuristic::kObstacleAware}});
  v("heuristic_weight", o.heuristic_weight);
  v("tie_breaking", o.tie_breaking);
  v("heuristic_cell_m", o.heuristic_cell_m);
  v("xy_bin_m", o.xy_bin_m);
  v("heading_bins", o.heading_bins);
  v("collision_step_m", o.collision_step_m);
  v("goal_position_tolerance_m", o.goal_position_tolerance_m);
  v("goal_heading_tolerance_rad", o.goal_heading_tolerance_rad);
  v("analytic_shot_interval", o.analytic_shot_interval);
  v("bound_analytic_shots", o.bound_analytic_shots);
  v("max_expansions", o.max_expansions);
  v("max_planning_time_s", o.max_planning_time_s);
  v("path_spacing_m", o.path_spacing_m);
  v("record_search_tree", o.record_search_tree);
}

template <typename V, typename O>
void VisitCollisionChecker(V& v, O& o) {
  v("num_circles", o.num_circles);
  v("max_circle_excess_m", o.max_circle_excess_m);
  v("safety_margin_m", o.safety_margin_m);
}

template <typename V, typename O>
void VisitSmoother(V& v, O& o) {
  v("obstacle_weight", o.obstacle_weight);
  v("curvature_weight", o.curvature_weight);
  v("path_weight", o.path_weight);
  v("resample_spacing_m", o.resample_spacing_m);
  v("curvature_tolerance", o.curvature_tolerance);
  v("clearance_slack_m", o.clearance_slack_m);
  v("curvature_weight_growth", o.curvature_weight_growth);
  v("max_curvature_weight_increases", o.max_curvature_weight_increases);
  v("max_num_iterations", o.max_num_iterations);
  v("max_solver_time_s", o.max_solver_time_s);
  v("initial_trust_region_radius", o.initial_trust_region_radius);
  v("function_tolerance", o.function_tolerance);
  v("gradient_tolerance", o.gradient_tolerance);
  v("parameter_tolerance", o.parameter_tolerance);
  v.Enum("linear_solver", o.linear_solver,
         EnumNames<SmootherLinearSolver>{{SmootherLinearSolver::kSparseNormalCholesky,
                                          SmootherLinearSolver::kDenseNormalCholesky, SmootherLinearSolver::kDenseQr}});
  v.Enum("trust_region", o.trust_region,
         EnumNames<SmootherTrustRegion>{{SmootherTrustRegion::kDogleg, SmootherTrustRegion::kLevenbergMarquardt}});
  v.Enum("obstacle_term", o.obstacle_term,
         EnumNames<SmootherObstacleTerm>{{SmootherObstacleTerm::kSquaredField, SmootherObstacleTerm::kLinearField}});
  v("obstacle_epsilon", o.obstacle_epsilon);
  v("collision_check_step_m", o.collision_check_step_m);
  v.Section("collision_policy", [&](auto& s) { VisitCollisionPolicy(s, o.collision_policy); });
}

template <typename V, typename O>
void VisitGoalAligner(V& v, O& o) {
  v("enabled", o.enabled);
  v("intermediate_distance_m", o.intermediate_distance_m);
  v("switch_radius_m", o.switch_radius_m);
  v("activation_distance_m", o.activation_distance_m);
  v("approach_in_reverse", o.approach_in_reverse);
  v("goal_change_tolerance", o.goal_change_tolerance);
}

template <typename V, typename O>
void VisitPlanner(V& v, O& o) {
  v.Section("vehicle", [&](auto& s) { VisitVehicle(s, o.vehicle); });
  v.Section("footprint", [&](auto& s) { VisitFootprint(s, o.footprint); });
  v("frame_id", o.frame_id);
  v("recovery_enabled", o.recovery_enabled);
  v("local_goal_margin_m", o.local_goal_margin_m);
  v("local_goal_max_distance_m", o.local_goal_max_distance_m);
  v("local_goal_backoff_m", o.local_goal_backoff_m);
  v("goal_position_tolerance_m", o.goal_position_tolerance_m);
  v("goal_heading_tolerance_rad", o.goal_heading_tolerance_rad);
  v("recovery_hold_distance_m", o.recovery_hold_distance_m);
  v("recovery_curvature_share", o.recovery_curvature_share);
  v("recovery_margin_share", o.recovery_margin_share);
  v("recovery_min_obstacle_dist_m", o.recovery_min_obstacle_dist_m);
  v("recovery_resume_cycles", o.recovery_resume_cycles);
  v("recovery_resume_start_m", o.recovery_resume_start_m);
  v("recovery_resume_heading_rad", o.recovery_resume_heading_rad);
  v("recovery_resume_goal_m", o.recovery_resume_goal_m);
  v("brake_factor", o.brake_factor);
  v("aligning_max_speed_mps", o.aligning_max_speed_mps);
  v("stall_speed_mps", o.stall_speed_mps);
  v("stall_cycles", o.stall_cycles);
  v.Section("distance_map", [&](auto& s) { VisitDistanceMap(s, o.distance_map); });
  v.Section("teb", [&](auto& s) { VisitTeb(s, o.teb); });
  v.Section("hybrid_astar", [&](auto& s) { VisitHybridAStar(s, o.hybrid_astar); });
  v.Section("collision_checker", [&](auto& s) { VisitCollisionChecker(s, o.collision_checker); });
  v.Section("smoother", [&](auto& s) { VisitSmoother(s, o.smoother); });
  v.Section("goal_aligner", [&](auto& s) { VisitGoalAligner(s, o.goal_aligner); });
}

}  // namespace

Result<PlannerOptions> ParsePlannerOptions(const std::string& yaml_text, const std::string& source) {
  auto fail = [&source](const std::string& what) { return Result<PlannerOptions>::Error("options '" + source + "': " + what); };
  YAML::Node root;
  try {
    const std::vector<YAML::Node> documents = YAML::LoadAll(yaml_text);
    if (documents.size() > 1) return fail("holds " + std::to_string(documents.size()) + " YAML documents, expected one");
    if (!documents.empty()) root = documents.front();
  } catch (const YAML::Exception& e) {
    return fail(std::string("not valid YAML: ") + e.what());
  }
  PlannerOptions options;
  if (root.IsNull()) return Result<PlannerOptions>::Ok(options);  // empty file: the defaults
  if (!root.IsMap()) return fail("expected a mapping of options");
  std::string error;
  Reader reader(root, "", &error);
  VisitPlanner(reader, options);
  reader.CheckUnknownKeys();
  if (!error.empty()) return fail(error);
  std::string why;
  if (!options.IsValid(&why)) return fail(why);
  return Result<PlannerOptions>::Ok(std::move(options));
}

Result<PlannerOptions> LoadPlannerOptions(const std::string& yaml_path) {
  Result<std::string> text = ReadFile(yaml_path);
  if (!text) return Result<PlannerOptions>::Error("options: " + text.error());
  return ParsePlannerOptions(text.value(), yaml_path);
}

std::string PlannerOptionsToYaml(const PlannerOptions& options) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  Writer writer(&out);
  VisitPlanner(writer, options);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace rteb

#include "solvers/mapping/mapper_options.h"

#include <sstream>

namespace evtrack {

void StereoMapperOptions::Read(YamlReader& r) {
  r.Get("rate_hz", &rate_hz);
  r.Get("inv_depth_min", &inv_depth_min);
  r.Get("inv_depth_max", &inv_depth_max);
  r.Get("events_per_tick", &events_per_tick);
  r.Get("event_window_s", &event_window_s);
  r.Get("init_event_window_s", &init_event_window_s);
  r.Get("init_min_points", &init_min_points);
  r.Get("sgbm_num_disparities", &sgbm_num_disparities);
  r.Get("sgbm_block_size", &sgbm_block_size);
  r.Get("sgbm_uniqueness_ratio", &sgbm_uniqueness_ratio);
  r.Get("init_inv_depth_std", &init_inv_depth_std);
  r.Get("patch_x", &patch_x);
  r.Get("patch_y", &patch_y);
  r.Get("bm_min_disparity", &bm_min_disparity);
  r.Get("bm_max_disparity", &bm_max_disparity);
  r.Get("bm_step", &bm_step);
  r.Get("bm_zncc_threshold", &bm_zncc_threshold);
  r.Get("bm_max_flat_fraction", &bm_max_flat_fraction);
  r.Get("student_t_nu", &student_t_nu);
  r.Get("student_t_scale", &student_t_scale);
  r.Get("student_t_stdvar", &student_t_stdvar);
  r.Get("max_iterations", &max_iterations);
  r.Get("std_threshold", &std_threshold);
  r.Get("residual_threshold", &residual_threshold);
  r.Get("fusion_strategy", &fusion_strategy);
  r.Get("max_fusion_points", &max_fusion_points);
  r.Get("max_fusion_frames", &max_fusion_frames);
  r.Get("fusion_radius", &fusion_radius);
  r.Get("age_threshold", &age_threshold);
  r.Get("min_map_points", &min_map_points);
  r.Get("regularization", &regularization);
  r.Get("regularization_radius", &regularization_radius);
  r.Get("regularization_min_neighbours", &regularization_min_neighbours);
  r.Get("regularization_min_close_neighbours", &regularization_min_close_neighbours);
  r.Get("pose_tolerance_s", &pose_tolerance_s);
  r.Get("num_threads", &num_threads);
  if (r.Has("time_surface")) {
    YamlReader ts = r.Child("time_surface");
    time_surface.Read(ts);
  }
  r.Finish();
}

YAML::Node StereoMapperOptions::ToYaml() const {
  YAML::Node n;
  n["rate_hz"] = rate_hz;
  n["inv_depth_min"] = inv_depth_min;
  n["inv_depth_max"] = inv_depth_max;
  n["events_per_tick"] = events_per_tick;
  n["event_window_s"] = event_window_s;
  n["init_event_window_s"] = init_event_window_s;
  n["init_min_points"] = init_min_points;
  n["sgbm_num_disparities"] = sgbm_num_disparities;
  n["sgbm_block_size"] = sgbm_block_size;
  n["sgbm_uniqueness_ratio"] = sgbm_uniqueness_ratio;
  n["init_inv_depth_std"] = init_inv_depth_std;
  n["patch_x"] = patch_x;
  n["patch_y"] = patch_y;
  n["bm_min_disparity"] = bm_min_disparity;
  n["bm_max_disparity"] = bm_max_disparity;
  n["bm_step"] = bm_step;
  n["bm_zncc_threshold"] = bm_zncc_threshold;
  n["bm_max_flat_fraction"] = bm_max_flat_fraction;
  n["student_t_nu"] = student_t_nu;
  n["student_t_scale"] = student_t_scale;
  n["student_t_stdvar"] = student_t_stdvar;
  n["max_iterations"] = max_iterations;
  n["std_threshold"] = std_threshold;
  n["residual_threshold"] = residual_threshold;
  n["fusion_strategy"] = fusion_strategy;
  n["max_fusion_points"] = max_fusion_points;
  n["max_fusion_frames"] = max_fusion_frames;
  n["fusion_radius"] = fusion_radius;
  n["age_threshold"] = age_threshold;
  n["min_map_points"] = min_map_points;
  n["regularization"] = regularization;
  n["regularization_radius"] = regularization_radius;
  n["regularization_min_neighbours"] = regularization_min_neighbours;
  n["regularization_min_close_neighbours"] = regularization_min_close_neighbours;
  n["pose_tolerance_s"] = pose_tolerance_s;
  n["num_threads"] = num_threads;
  YAML::Node ts;
  ts["decay_s"] = time_surface.decay_s;
  ts["blur_kernel"] = time_surface.blur_kernel;
  ts["blur_sigma"] = time_surface.blur_sigma;
  ts["polarity"] = time_surface.polarity;
  ts["median_filter"] = time_surface.median_filter;
  n["time_surface"] = ts;
  return n;
}

namespace {

template <typename T>
bool Fail(std::string* why, const std::string& key, const std::string& rule, T value) {
  std::ostringstream os;
  os << "mapper." << key << " must be " << rule << ", got " << value;
  *why = os.str();
  return false;
}

bool Odd(int v) { return v >= 1 && v % 2 == 1; }

}  // namespace

bool StereoMapperOptions::Check(std::string* why) const {
  if (!(rate_hz > 0.0 && rate_hz <= 1000.0)) return Fail(why, "rate_hz", "in (0, 1000]", rate_hz);
  if (!(inv_depth_min > 0.0)) return Fail(why, "inv_depth_min", "> 0", inv_depth_min);
  if (!(inv_depth_max > inv_depth_min))
    return Fail(why, "inv_depth_max", "> inv_depth_min (" + std::to_string(inv_depth_min) + ")",
                inv_depth_max);
  if (events_per_tick < 1) return Fail(why, "events_per_tick", ">= 1", events_per_tick);
  if (!(event_window_s > 0.0 && event_window_s <= 1.0))
    return Fail(why, "event_window_s", "in (0, 1]", event_window_s);
  if (!(init_event_window_s > 0.0 && init_event_window_s <= 1.0))
    return Fail(why, "init_event_window_s", "in (0, 1]", init_event_window_s);
  if (init_min_points < 1) return Fail(why, "init_min_points", ">= 1", init_min_points);
  if (sgbm_num_disparities < 16 || sgbm_num_disparities % 16 != 0)
    return Fail(why, "sgbm_num_disparities", "a positive multiple of 16", sgbm_num_disparities);
  if (!Odd(sgbm_block_size) || sgbm_block_size < 3 || sgbm_block_size > 31)
    return Fail(why, "sgbm_block_size", "odd in [3, 31]", sgbm_block_size);
  if (sgbm_uniqueness_ratio < 0 || sgbm_uniqueness_ratio > 100)
    return Fail(why, "sgbm_uniqueness_ratio", "in [0, 100]", sgbm_uniqueness_ratio);
  if (!(init_inv_depth_std > 0.0)) return Fail(why, "init_inv_depth_std", "> 0", init_inv_depth_std);
  if (!Odd(patch_x) || patch_x < 3) return Fail(why, "patch_x", "odd and >= 3", patch_x);
  if (!Odd(patch_y) || patch_y < 1) return Fail(why, "patch_y", "odd and >= 1", patch_y);
  if (bm_min_disparity < 0) return Fail(why, "bm_min_disparity", ">= 0", bm_min_disparity);
  if (bm_max_disparity < bm_min_disparity)
    return Fail(why, "bm_max_disparity", ">= bm_min_disparity", bm_max_disparity);
  if (bm_step < 1) return Fail(why, "bm_step", ">= 1", bm_step);
  if (!(bm_zncc_threshold > 0.0 && bm_zncc_threshold <= 1.0))
    return Fail(why, "bm_zncc_threshold", "in (0, 1]", bm_zncc_threshold);
  if (!(bm_max_flat_fraction >= 0.0 && bm_max_flat_fraction <= 1.0))
    return Fail(why, "bm_max_flat_fraction", "in [0, 1]", bm_max_flat_fraction);
  if (!(student_t_nu > 2.0)) return Fail(why, "student_t_nu", "> 2 (finite variance)", student_t_nu);
  if (!(student_t_scale > 0.0)) return Fail(why, "student_t_scale", "> 0", student_t_scale);
  if (!(student_t_stdvar > 0.0)) return Fail(why, "student_t_stdvar", "> 0", student_t_stdvar);
  if (max_iterations < 1 || max_iterations > 1000)
    return Fail(why, "max_iterations", "in [1, 1000]", max_iterations);
  if (!(std_threshold > 0.0)) return Fail(why, "std_threshold", "> 0", std_threshold);
  if (!(residual_threshold > 0.0)) return Fail(why, "residual_threshold", "> 0", residual_threshold);
  if (fusion_strategy != "const_points" && fusion_strategy != "const_frames")
    return Fail(why, "fusion_strategy", "const_points or const_frames", fusion_strategy);
  if (max_fusion_points < 1) return Fail(why, "max_fusion_points", ">= 1", max_fusion_points);
  if (max_fusion_frames < 1) return Fail(why, "max_fusion_frames", ">= 1", max_fusion_frames);
  if (fusion_radius < 0 || fusion_radius > 10) return Fail(why, "fusion_radius", "in [0, 10]", fusion_radius);
  if (age_threshold < 0) return Fail(why, "age_threshold", ">= 0", age_threshold);
  if (min_map_points < 1) return Fail(why, "min_map_points", ">= 1", min_map_points);
  if (regularization_radius < 1) return Fail(why, "regularization_radius", ">= 1", regularization_radius);
  if (regularization_min_neighbours < 0)
    return Fail(why, "regularization_min_neighbours", ">= 0", regularization_min_neighbours);
  if (regularization_min_close_neighbours < 0)
    return Fail(why, "regularization_min_close_neighbours", ">= 0", regularization_min_close_neighbours);
  if (!(pose_tolerance_s >= 0.0)) return Fail(why, "pose_tolerance_s", ">= 0", pose_tolerance_s);
  if (num_threads < 1 || num_threads > 64) return Fail(why, "num_threads", "in [1, 64]", num_threads);
  std::string ts_why;
  if (!time_surface.Check(&ts_why)) {
    *why = "mapper.time_surface: " + ts_why;
    return false;
  }
  return true;
}

}  // namespace evtrack

// Reads the pipeline's configuration (the keys of stage_schema.cpp) into the stages' config structs,
// checking what the YAML loader's type check cannot: list lengths, ranges, enumerations. Errors are
// config::ConfigError "key: expected ..., got ...".
#pragma once

#include <memory>
#include <span>
#include <string>

#include "config/values.hpp"
#include "model/robot_model.hpp"
#include "stages/pipeline.hpp"
#include "stages/pipeline_config.hpp"

namespace haptel::stages {

// The config schema of everything the pipeline reads (control.*, estimation.*, haptic_map.*, safety.*,
// robot.*), with documented defaults.
std::span<const config::SchemaEntry> stage_schema();

// Every key of stage_schema() must be present in `values` (the loader fills defaults).
PipelineConfig read_pipeline_config(const config::Values& values);

// The robot model's spec from robot.* (the URDF path is the core's robot.urdf, already resolved).
model::ModelSpec model_spec_from_config(const config::Values& values, const std::string& urdf_path);

// The pipeline of a trial config: read_pipeline_config(values) on `model`, whose hand and gravity must be
// the config's (build it from model_spec_from_config()). Throws config::ConfigError.
std::unique_ptr<Pipeline> make_pipeline(const config::Values& values, const model::RobotModel& model);

// A Values holding every stage_schema() default (tests, benchmarks).
config::Values default_stage_values();

}  // namespace haptel::stages

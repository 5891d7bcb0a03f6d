// `haptel calibrate` as a library: the trial config's backend (real or simulated), model and scene,
// through calibrate(); and reading a calibration file back as config overrides (`haptel run
// --calibration FILE`, `haptel bench contacts --calibration FILE`).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "calib/calibrate.hpp"

namespace haptel::calib {

// Loads the trial config (with `overrides`, key=value), creates its backend and runs the calibration.
// Throws config::ConfigError for a bad config (exit 2) and CalibrationError / plugin errors otherwise.
CalibrationResult calibrate_trial_backend(const std::string& config_path, const std::vector<std::string>& overrides,
                                          const std::string& asset_dir, const CalibrationOptions& options,
                                          std::string& backend_name);

// The estimation.* keys of a calibration file as key=value overrides. Throws CalibrationError naming the
// file, line and key for anything else in it.
std::vector<std::string> calibration_overrides_from_file(const std::string& path);

}  // namespace haptel::calib

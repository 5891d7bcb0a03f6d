// One cycle's log row from what the loop read and what the pipeline returned: the columns of
// log/log_row.hpp up to `iso`, except `t` and the motor values sent (fa_m, ua_m), which the loop fills
// once the haptic lane has sent them. The gt_* columns are the ground truth's (truth_worker.hpp).
#pragma once

#include "haptel/backend_abi.h"
#include "haptel/input_abi.h"
#include "log/log_row.hpp"
#include "stages/pipeline.hpp"

namespace haptel::loop {

void log_cycle(const haptel_robot_state& state, const haptel_hand_sample& hand, const stages::CycleResult& result,
               log::LogRow& row);

}  // namespace haptel::loop

// params.hpp -- access to the parameter table (params.inc).
#pragma once

#include "common.hpp"
#include "tpot/tpot.h"

namespace tp {

int param_count();
bool param_info(int index, tp_param_info *out);
void params_default(tp_params &p, int preset);
// True if every parameter is in range and the cross-parameter rules hold; else writes why.
bool params_validate(const tp_params &p, char *err, size_t err_len);

}  // namespace tp

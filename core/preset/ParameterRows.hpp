// Internal to core/preset: the rows ParameterTable.cpp builds its table from (ParameterRows.cpp).
#pragma once

#include "preset/ParameterTable.hpp"

#include <vector>

namespace semshade {

/// Every parameter, in table order (presets, CLI help and studio panels follow it).
std::vector<ParamDef> parameterRows();

} // namespace semshade

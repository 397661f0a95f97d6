// The support polygon of the DCM controllers is the planner's (planner/polygon.hpp, planner::SupportPolygon):
// one type for both layers; these names keep the controllers' code short.
#pragma once

#include "dcmwalk/planner/polygon.hpp"

namespace dcmwalk::simplified {
using planner::HalfPlanes;
using planner::minimizeOverPolygon;
}  // namespace dcmwalk::simplified

#pragma once
/// @file
/// Face-to-face hand-overs on request (PlannerSettings::face_handovers): a planned corridor whose
/// consecutive polyhedra overlap is cut so that each pair meets on one plane without overlap, as
/// box-inflation planners hand their corridors over. For flying and testing the controller on
/// such corridors; our own planner asks for overlaps otherwise. Math only, no I/O.

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/planning/global_planner.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::planning {

/// Each consecutive pair (i, i + 1), and (last, first) for a closed reference, is cut by the
/// plane through the reference's point deepest inside both (sampled every 5 ms), normal to the
/// reference's tangent there (box corridors: to the coordinate axis nearest the tangent, so that
/// boxes stay boxes): i keeps the side the reference comes from, i + 1 the other. The faces the
/// cut makes redundant are dropped. Throws std::invalid_argument naming the pair when the
/// reference is never inside both, and when the cut corridor no longer covers the reference
/// (naming the first uncovered time).
Corridor cutToFaceHandovers(const Corridor& corridor, const Trajectory& reference,
                            CorridorKind kind);

}  // namespace cmpcc::planning

#pragma once
/// The solver side of the far-field point-vortex correction (flow/farfield_vortex.hpp): the
/// circulation of a state and the span of the 2-D grid it is taken over.
#include <span>
#include <string>

#include "core/mpi_comm.hpp"
#include "flow/flow_geometry.hpp"
#include "flow/forces.hpp"
#include "flow/residual.hpp"

namespace rmdo::flow {

/// Γ = L′/(ρ∞ U∞) of the conservative state `q` (5 per local node): L′ the pressure lift on the
/// walls (the slip-wall kernel's node pressures, integrate_forces) over
/// residual.farfield_vortex.span. Collective on `comm`.
double farfield_vortex_circulation(const FlowGeometry& geometry, std::span<const double> q,
                                   const ResidualParams& residual, const ForceParams& forces,
                                   const Communicator& comm);

/// Span of a one-layer extrusion along y (every node on one of two planes y = y_min, y_max:
/// the span is y_max − y_min), the grids `rotormdo grid airfoil` writes; 0 when every node lies
/// on one plane y = const (the 2-D mode's folded points, whose span the fold knows). InputError
/// naming `where` for any other grid (3-D, or extruded along another axis), for which the 2-D
/// point vortex means nothing. Collective on `comm`.
double one_layer_span(const FlowGeometry& geometry, const Communicator& comm, const std::string& where);

}  // namespace rmdo::flow

#pragma once
/// What a flow run writes besides its history (DESIGN §8): probe values, surface pressure
/// tables per wall patch and VTK volume fields. All collective on the communicator given.
#include <array>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "core/config_sections.hpp"
#include "core/mpi_comm.hpp"
#include "flow/flow_geometry.hpp"
#include "flow/gas.hpp"
#include "flow/residual.hpp"
#include "grids/distributed_mesh.hpp"

namespace rmdo::flow {

/// A node quantity by its probe name: "pressure", "cp", "density", "mach", "temperature"
/// (T/T∞ = γp/ρ), "velocity_x|y|z" (non-dimensional, FUN3D's scaling: ρ∞ = a∞ = 1).
/// InputError for a quantity this solver does not carry ("nut" without a turbulence model).
double node_quantity(const Prim<double>& w, const std::string& quantity, const GasModel& gas,
                     const Freestream& freestream);

/// One probe's value at the grid node nearest to its location (no interpolation: the value a
/// node-centred scheme actually computes there; `node_distance` says how far off it is).
struct ProbeResult {
  std::string name;
  std::string quantity;
  double value = 0.0;
  Index node = -1;                     ///< global node id
  std::array<double, 3> node_coords{};
  double node_distance = 0.0;          ///< |x_node − location|
};

struct ViscousOutputs;

/// True for the probe quantities read from the wall skin friction (cf_x, cf_y, cf_z).
bool is_wall_probe_quantity(const std::string& quantity);

/// Collective. `q`: 5 conservative values per local node; `local_to_global` the global id of
/// each local node (the identity when empty). Ties in distance go to the lower global id.
/// cf_x|y|z probes take the owned no-slip wall node nearest to the location and its skin
/// friction from `viscous` (InputError without it or without such a wall).
std::vector<ProbeResult> evaluate_probes(const FlowGeometry& geometry, std::span<const Index> local_to_global,
                                         std::span<const double> q, const GasModel& gas,
                                         const Freestream& freestream, const std::vector<ProbeSpec>& probes,
                                         const Communicator& comm, const ViscousOutputs* viscous = nullptr);

/// Wall and volume quantities of a viscous run (docs/theory.md, Eqs. V.12 and V.14).
struct ViscousOutputs {
  /// Per FlowGeometry::boundary entry (zero on entries that are not no-slip walls): skin
  /// friction c_f (body axes, as wall_skin_friction) and the first-cell y⁺ = y₁ u_τ/ν_w, y₁ the
  /// wall-normal distance of the nearest off-wall edge neighbour.
  std::vector<std::array<double, 3>> cf;
  std::vector<double> wall_y_plus;
  /// Per local node: μ_t/μ∞ (empty: laminar) and the local y⁺ estimate d √(ρ|τ|)/ν (empty
  /// without a wall distance).
  std::vector<double> eddy_viscosity;
  std::vector<double> y_plus;
};

/// The viscous outputs at state `q` (5 per local node, ghosts exchanged): one residual
/// evaluation for the node gradients of the viscous terms, with `eddy_viscosity` (μ_t/μ∞ per
/// local node, empty = laminar) added to μ; `wall_distance` (per local node, may be empty) for
/// the volume y⁺. Local: no communication beyond the residual's gradient exchange.
ViscousOutputs compute_viscous_outputs(const FlowGeometry& geometry, const ResidualParams& residual,
                                       std::span<const double> q, std::vector<double> eddy_viscosity,
                                       std::span<const double> wall_distance, const ParallelContext& parallel = {});

/// Collective. Writes `<dir>/surface_<patch>.csv` (columns node,x,y,z,cp; with `viscous` also
/// cf_x,cf_y,cf_z,y_plus on no-slip walls; rows by global node id) for every wall patch,
/// atomically, from rank 0; returns the paths written.
std::vector<std::filesystem::path> write_surface_tables(const std::filesystem::path& dir,
                                                        const FlowGeometry& geometry,
                                                        std::span<const Index> local_to_global,
                                                        std::span<const double> q, const GasModel& gas,
                                                        const Freestream& freestream, const Communicator& comm,
                                                        const ViscousOutputs* viscous = nullptr);

/// Collective. Volume fields density, pressure, mach, cp (with `viscous` also eddy_viscosity
/// and y_plus when present): `<dir>/fields.vtu` on one rank; on P ranks one piece per rank
/// (`fields_<r>.vtu`, local nodes including ghosts) and `fields.pvtu`. Returns the file to open
/// in ParaView.
std::filesystem::path write_volume_fields(const std::filesystem::path& dir, const grids::Mesh& local_mesh,
                                          std::span<const double> q, const GasModel& gas,
                                          const Freestream& freestream, const Communicator& comm,
                                          const ViscousOutputs* viscous = nullptr);

}  // namespace rmdo::flow

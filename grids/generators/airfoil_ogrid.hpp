#pragma once
/// 2D O-grid around an airfoil section in the x-z plane, extruded one cell in y (FUN3D's way of
/// running 2D cases): prisms or hexes between two symmetry planes.
#include "grids/generators/airfoil_section.hpp"
#include "grids/mesh.hpp"

namespace rmdo::grids {

/// Trailing-edge treatment of the O-grid.
enum class TrailingEdgeShape {
  automatic,  ///< blunt when the section's gap exceeds 1e-6 chord, sharp otherwise
  sharp,      ///< one node at the trailing edge (an open section is closed first)
  blunt,      ///< a flat base meshed with n_base intervals (needs an open section)
};

/// Parameters of generate_airfoil_ogrid(); lengths are in chords of the section.
/// The defaults give 128 x 49 nodes in the plane: small enough for a quickstart, fine enough
/// for a real inviscid or coarse viscous run.
struct AirfoilOgridParams {
  Index n_around = 128;          ///< distinct surface nodes around the section (incl. base)
  Index n_layers = 48;           ///< cell layers from the wall to the farfield
  double first_spacing = 1e-4;   ///< wall-normal height of the first layer
  double farfield_radius = 100.0;  ///< circle radius, centred at mid-chord (>= 5 enforced)
  /// Surface spacing: 0 uniform in arc length, 1 cosine in arc length on each side (clustered
  /// at the leading and trailing edges), linear blend in between.
  double le_te_clustering = 1.0;
  TrailingEdgeShape trailing_edge = TrailingEdgeShape::automatic;
  Index n_base = 4;              ///< intervals across a blunt base
  bool hexes = false;            ///< hexes instead of prisms (2 per quad)
  /// Prism split of each quad: true mirrors the diagonal about the chord line (upper side and
  /// the upper half of a blunt base along (i, j)-(i+1, j+1), lower side along (i+1, j)-(i, j+1)),
  /// so a symmetric section gives a mirror-symmetric grid, node for node and cell for cell, and
  /// a symmetric flow (CL = CM = 0 at alpha = 0) to round-off. false (default): one diagonal
  /// direction everywhere (CL != 0 at alpha = 0). Not the default yet: on the mirrored grids the
  /// point-implicit M 0.5 run of 128x48 (2e-3 spacing) stalls at 2.6 orders and the 256x96
  /// Newton-Krylov start-up diverges at the trailing-edge node (docs/verification.md, open).
  bool mirrored_split = false;
  double span = 1.0;             ///< extrusion length in y
  int wall_bc = 4000;            ///< 3000 slip wall or 4000 no-slip wall
  int farfield_bc = 5000;
  int symmetry_bc = 6662;        ///< both y planes
};

/// Generates the grid: patches 1 `airfoil`, 2 `farfield`, 3 `symmetry_y_min` (y = 0),
/// 4 `symmetry_y_max` (y = span); extruded_from_2d = true. Deterministic. Throws InputError
/// for inconsistent parameters and AnalysisError if a cell would come out non-positive.
Mesh generate_airfoil_ogrid(const AirfoilSection& section, const AirfoilOgridParams& params);

/// Geometric growth ratio q with first_spacing (q^n - 1)/(q - 1) = distance (InputError when
/// n * first_spacing >= distance, which would need q < 1).
double geometric_growth_ratio(double first_spacing, Index n, double distance);

}  // namespace rmdo::grids

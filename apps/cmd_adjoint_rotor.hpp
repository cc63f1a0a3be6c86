#pragma once
/// The rotating-frame branch of `rotormdo adjoint` (apps/cmd_adjoint.cpp): a [motion] type =
/// "rotating-frame" hover case's primal (as `rotormdo flow` runs it, flow/rotating_frame_solver),
/// Newton with the exact Jacobian of the rotating-frame residual to machine level, then the
/// adjoint of the [[adjoint.function]] entries — rotor coefficients ct, cq, cp, fm, fm2, cmx,
/// cmy and their composites (flow/adjoint/rotor_output_functions.hpp) — and their gradients with
/// respect to the rotation rate: gradient.<f>.omega (per unit of the solver's Ω* = [rotor]
/// tip_mach / radius, rad per unit of t a∞/L) and gradient.<f>.tip_mach (per unit M_tip)
/// (flow/adjoint/rotor_sensitivities.hpp); with a [shape] section (a blade's section
/// parameterisation or an FFD lattice, grids/shape) also gradient.<f>.shape:* through the
/// rotating-frame grid sensitivities and the elasticity transpose
/// (flow/adjoint/rotor_shape_gradients.hpp; a frozen limiter keeps its frozen values). One rank.
#include <string>

#include "apps/commands.hpp"
#include "core/config.hpp"
#include "flow/flow_case.hpp"

namespace rmdo::apps {

/// Writes summary.json (rotormdo.summary/1 plus an "adjoint" object) in c.output_dir.
/// InputError (exit 2) naming the file and key for what it does not support.
void run_rotor_adjoint(const Config& cfg, const flow::FlowCase& c, const std::string& command,
                       const std::string& case_file, ExitStatus& status);

}  // namespace rmdo::apps

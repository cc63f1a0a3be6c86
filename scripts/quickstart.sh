#!/usr/bin/env bash
# One command from a fresh Debian 12 machine to a first RotorMDO result:
# installs the Debian packages, builds, generates the built-in NACA 0012 O-grid,
# inspects it (sizes, volumes, dual-closure check), partitions it, writes VTK for ParaView, and
# runs a first Euler solution on a coarse NACA 0012 grid, then the tiny loose-coupling hover trim of
# the UH-60A-like rotor (CFD/CA delta airloads, C_T/sigma = 0.07; the issue's stop
# rule in 6 exchanges, ~3 min of CPU on one core, docs/performance.md "Coupling").
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" release
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
out="${1:-$root/runs/quickstart}"
mkdir -p "$out"
exe="$root/build/apps/rotormdo"
"$exe" grid airfoil --naca 0012 --output "$out"
"$exe" grid info "$out/airfoil.ugrid" --json "$out/grid_info.json"
"$exe" grid partition "$out/airfoil.ugrid" --parts 4 --output "$out"
"$exe" grid convert "$out/airfoil.ugrid" "$out/airfoil.vtu"
# A first flow solution: Euler, NACA 0012 at M = 0.5, alpha = 1.25 deg, on a coarse O-grid with
# a slip wall, 4 orders of residual drop (cases/naca0012-euler/README.md has the full case).
"$exe" grid airfoil --naca 0012 --trailing-edge sharp --wall slip --first-spacing 2e-3 \
  --around 64 --layers 24 --name naca0012-euler --output "$out"
"$exe" flow "$root/cases/naca0012-euler/m0.50-a1.25.toml" --set grid.file="$out/naca0012-euler.ugrid" \
  --set solver.residual_drop_orders=4 --output "$out/flow"
# Loose CFD/CA coupling, UH-60A-like rotor in hover (C9605, cases/uh60a/README.md): the tiny grid,
# then delta-airloads iterations with the CA trim until the controls change by < 0.001 deg and
# the thrust by < 0.01 % (the case's stop rule; Newton-Krylov on a held frozen limiter takes each
# steady flow 8 orders down: coupling/README.md, docs/verification.md).
"$exe" grid rotor "$root/cases/uh60a/rotor.toml" --preset tiny --output "$out/uh60a-tiny"
"$exe" couple "$root/cases/uh60a/hover-c9605-tiny.toml" --mode loose \
  --set grid.file="$out/uh60a-tiny/uh60a.lb8.ugrid" --output "$out/hover" ||
  echo "quickstart: the hover trim stopped before converging (exit $?): see $out/hover/history.csv"
echo
echo "quickstart: results are in $out"
echo "  grid:        $out/airfoil.ugrid (+ .mapbc)"
echo "  report:      $out/grid_info.json"
echo "  partitions:  $out/partition.json"
echo "  ParaView:    $out/airfoil.vtu"
echo "  flow run:    $out/flow/summary.json (CL, CD, CM, residual drop, timing), $out/flow/history.csv"
echo "  hover trim:  $out/hover/summary.json (status, trimmed controls, CT, CP, FM, CMX, CMY), history.csv"
echo "  plots:       $out/hover/coupling.png (theta0 and CT/CT* per coupling iteration),"
echo "               $out/hover/airloads.png (M^2 Cn vs r/R: CFD and lifting line; data in airloads_radial.csv)"
echo "  airloads:    $out/hover/airloads.csv (M^2 Cn, M^2 Cm, M^2 Cc vs azimuth at r/R = 0.675 ... 0.965)"

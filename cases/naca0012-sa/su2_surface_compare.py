# CD/CL split (pressure, friction) from rotormdo's surface_airfoil.csv (one span layer of the
# one-layer extrusion, section in the x-z plane, alpha 10 deg), and the surface Cp against SU2's
# surface_flow.csv (SU2 writes conservative variables only, so pressure only: no friction there;
# SU2's nondimensionalisation FREESTREAM_PRESS_EQ_ONE gives p_inf = 1, q_inf = gamma M^2 / 2).
# Usage: python3 su2_surface_compare.py RUN/surface_airfoil.csv [SU2/surface_flow.csv]
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
rows = [{k: float(v) for k, v in r.items()} for r in rows]
span = min(r['y'] for r in rows)
layer = [r for r in rows if abs(r['y'] - span) < 1e-9]
# ring order: upper surface (z >= 0 side of the chord line) by x descending, then lower by x ascending
up = sorted([r for r in layer if r['z'] >= 0], key=lambda r: -r['x'])
lo = sorted([r for r in layer if r['z'] < 0], key=lambda r: r['x'])
ring = up + lo
a = math.radians(10.0)
fpx = fpz = ffx = ffz = 0.0
n = len(ring)
for k in range(n):
    r0, r1 = ring[k], ring[(k + 1) % n]
    dx, dz = r1['x'] - r0['x'], r1['z'] - r0['z']
    ds = math.hypot(dx, dz)
    cp = 0.5 * (r0['cp'] + r1['cp'])
    # ring runs TE -> upper -> LE -> lower: outward normal = (dz, -dx)/ds
    nx, nz = dz / ds, -dx / ds
    fpx += -cp * nx * ds
    fpz += -cp * nz * ds
    ffx += 0.5 * (r0['cf_x'] + r1['cf_x']) * ds
    ffz += 0.5 * (r0['cf_z'] + r1['cf_z']) * ds
def dl(fx, fz):
    return fx * math.cos(a) + fz * math.sin(a), -fx * math.sin(a) + fz * math.cos(a)
cdp, clp = dl(fpx, fpz); cdf, clf = dl(ffx, ffz)
print(f"nodes/layer {n}: pressure CD {cdp:.6f} CL {clp:.5f}; friction CD {cdf:.6f} CL {clf:.6f}; total CD {cdp+cdf:.6f} CL {clp+clf:.5f}")
if len(sys.argv) > 2:
    su = list(csv.DictReader(open(sys.argv[2]), skipinitialspace=True))
    su = [{k.strip().strip('"'): float(v) for k, v in r.items()} for r in su]
    q = 0.5 * 1.4 * 0.15 ** 2
    import bisect
    def cp_su2(r):
        p = 0.4 * (r['Energy'] - 0.5 * (r['Momentum_x'] ** 2 + r['Momentum_y'] ** 2) / r['Density'])
        return (p - 1.0) / q
    worst = 0.0; diffs = []
    ours = {(round(r['x'], 6), 1 if r['z'] >= 0 else -1): r['cp'] for r in layer}
    for r in su:
        key = (round(r['x'], 6), 1 if r['y'] >= 0 else -1)
        if key in ours:
            d = ours[key] - cp_su2(r); diffs.append((abs(d), r['x'], key[1], ours[key], cp_su2(r)))
    diffs.sort()
    print(f"Cp matched at {len(diffs)} of {len(su)} SU2 points; |dCp| median {diffs[len(diffs)//2][0]:.4f}, max {diffs[-1][0]:.4f} at x={diffs[-1][1]:.4f} side {diffs[-1][2]} (ours {diffs[-1][3]:.4f}, SU2 {diffs[-1][4]:.4f})")
    le = min(su, key=lambda r: cp_su2(r))
    ol = min(layer, key=lambda r: r['cp'])
    print(f"suction peak: SU2 Cp {cp_su2(le):.4f} at x = {le['x']:.5f}; ours {ol['cp']:.4f} at x = {ol['x']:.5f}")
    te = [d for d in diffs if d[1] > 0.5]
    print(f"aft half (x > 0.5): |dCp| max {max(d[0] for d in te):.4f}")

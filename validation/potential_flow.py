#!/usr/bin/env python3
"""Linear potential-flow reference for the floating bodies in waves (issue 8).

The barge's roll and the breakwaters' heave in the flume's regular wave, from
Capytaine (a boundary-element solver for linear potential flow, independent of
wavesph), for the same 2D sections as cases/barge.ron, breakwater-a.ron and
breakwater-b.ron.

Capytaine is three-dimensional, so each section is extruded into a long box
(length `span`, beam along the wave) in beam seas, and the 2D coefficients are
taken from the pressure on the middle strip of the hull, away from the ends:
per metre of the strip, added mass a, radiation damping b and wave exciting
force F (diffraction plus Froude–Krylov) of the one degree of freedom. The
motion per metre of the 2D section then solves

    (−ω² (m + a) − iω b + c) X = F          (Capytaine's e^(−iωt) convention)

with m the section's mass (or roll inertia about the centre of gravity) and c
its hydrostatic stiffness: ρ g B for heave, ρ g ∇ GM for roll. Each result is
given for two spans, so what the ends still do to the middle strip shows.

Output: a Markdown body on stdout (RAO and phase lag behind the incident crest
at the body's centre), as `sph-cli validate --suite in-waves` defines them.

Usage: validation/potential_flow.py [quick|full]
       validation/potential_flow.py curve CASE T1,T2,... [quick|full]

The `curve` form writes CSV `period,dof,rao,lag_deg` on stdout for one case's
section over the given wave periods: the potential-flow curve that
`sph-cli sweep --potential-flow FILE` draws beside the swept responses.
"""
import math
import sys

import capytaine as cpt
import numpy as np

RHO, G = 1000.0, 9.81


def wavenumber(period, depth):
    """Linear dispersion ω² = g k tanh(k d), by Newton iteration."""
    omega = 2 * math.pi / period
    k = omega * omega / G
    for _ in range(100):
        f = G * k * math.tanh(k * depth) - omega * omega
        df = G * math.tanh(k * depth) + G * k * depth / math.cosh(k * depth) ** 2
        k -= f / df
    return k


# The cases' sections: beam B, draught D, depth d, wave period T, the degree of
# freedom, the section's mass (kg/m) and, for roll, the centre of gravity's
# height above the still level and the roll inertia about it (kg m²/m).
BODIES = [
    dict(case="barge", beam=0.3, draught=0.05, depth=0.9, period=1.2, dof="roll",
         mass=15.0, z_g=0.0, inertia=0.125),
    dict(case="breakwater-a", beam=0.15, draught=0.1, depth=0.3, period=0.8, dof="heave",
         mass=15.0),
    dict(case="breakwater-b", beam=0.3, draught=0.084, depth=0.3, period=1.0, dof="heave",
         mass=25.2),
]


def hull(b, span, panel, along):
    """The wetted hull of the extruded section: beam along x, span along y,
    keel at z = −D; no lid (the waterplane is not a panel). Panels of about
    `panel` across the section and `along` along the span, where the flow
    varies slowly."""
    beam, draught = b["beam"], b["draught"]
    nx = max(4, round(beam / panel))
    ny = max(4, round(span / along))
    nz = max(2, round(draught / panel))
    mesh = cpt.mesh_parallelepiped(
        size=(beam, span, draught), center=(0, 0, -draught / 2),
        resolution=(nx, ny, nz), missing_sides={"top"},
    )
    body = cpt.FloatingBody(mesh=mesh, name=b["case"])
    if b["dof"] == "heave":
        body.add_translation_dof(direction=(0, 0, 1), name="heave")
    else:
        # About −y: positive anticlockwise with x to the right and z up, as
        # the 2D cases' angle.
        body.add_rotation_dof(rotation_center=(0, 0, b["z_g"]), direction=(0, -1, 0), name="roll")
    return body


def strip_force(body, pressure, half_width):
    """The force (or moment) of `pressure` on the hull's panels with
    |y| < half_width, per metre of span."""
    dof = body.dofs[next(iter(body.dofs))]
    motion = dof.evaluate_motion(body.mesh) if hasattr(dof, "evaluate_motion") else dof
    centres = body.mesh.faces_centers
    inside = np.abs(centres[:, 1]) < half_width
    normal_motion = -np.sum(motion * body.mesh.faces_normals, axis=1)
    total = np.sum((pressure * normal_motion * body.mesh.faces_areas)[inside])
    return total / (2 * half_width)


def strip_radiation(b, body, omega):
    """Added mass (inertia) and radiation damping per metre of the middle
    strip at frequency ω, from the strip's pressure."""
    solver = cpt.BEMSolver()
    pb = cpt.RadiationProblem(body=body, omega=omega, water_depth=b["depth"], rho=RHO, g=G,
                              radiating_dof=b["dof"])
    f = strip_force(body, solver.solve(pb).pressure, 0.1 * body_span(body))
    return f.real / omega**2, f.imag / omega


def body_span(body):
    y = body.mesh.vertices[:, 1]
    return y.max() - y.min()


def free_decay(b, span, panel, along, inertia, stiffness):
    """The natural period with the added inertia at its own frequency, by
    fixed-point iteration from the dry estimate, and the radiation damping
    ratio there: what a free-decay test measures, without viscosity."""
    body = hull(b, span, panel, along)
    period = 2 * math.pi * math.sqrt(inertia / stiffness)
    for _ in range(6):
        added, damping = strip_radiation(b, body, 2 * math.pi / period)
        new = 2 * math.pi * math.sqrt((inertia + added) / stiffness)
        if abs(new - period) < 1e-4 * period:
            period = new
            break
        period = new
    zeta = damping / (2 * math.sqrt((inertia + added) * stiffness))
    return period, zeta


def section_response(b, span, panel, along):
    """Per-metre coefficients of the middle strip and the 2D response."""
    omega = 2 * math.pi / b["period"]
    k = wavenumber(b["period"], b["depth"])
    body = hull(b, span, panel, along)
    solver = cpt.BEMSolver()
    common = dict(body=body, omega=omega, water_depth=b["depth"], rho=RHO, g=G)
    rad = solver.solve(cpt.RadiationProblem(radiating_dof=b["dof"], **common))
    diff_pb = cpt.DiffractionProblem(wave_direction=0.0, **common)
    diff = solver.solve(diff_pb)
    half = 0.1 * span
    # The whole body's radiation force through the same integral as the
    # strip's, against Capytaine's own: the convention is the same.
    f_rad_all = strip_force(body, rad.pressure, span / 2)
    assert abs(f_rad_all - rad.forces[b["dof"]] / span) < 1e-6 * abs(f_rad_all) + 1e-9
    f_rad = strip_force(body, rad.pressure, half)
    added = f_rad.real / omega**2
    damping = f_rad.imag / omega
    fk = cpt.bem.airy_waves.airy_waves_pressure(body.mesh.faces_centers, diff_pb)
    exciting = strip_force(body, diff.pressure + fk, half)
    beam, draught = b["beam"], b["draught"]
    if b["dof"] == "heave":
        inertia = b["mass"]
        stiffness = RHO * G * beam
    else:
        volume = beam * draught
        gm = -draught / 2 + beam**2 / (12 * draught) - b["z_g"]
        inertia = b["inertia"]
        stiffness = RHO * G * volume * gm
    x = exciting / (-(omega**2) * (inertia + added) - 1j * omega * damping + stiffness)
    # Incident elevation at the body's centre, per metre of amplitude.
    eta0 = cpt.bem.airy_waves.airy_waves_free_surface_elevation(np.array([[0.0, 0.0]]), diff_pb)
    eta0 = complex(np.ravel(eta0)[0])
    ratio = x / eta0
    rao = abs(ratio) / (k if b["dof"] == "roll" else 1.0)
    # e^(−iωt): Re(X e^(−iωt)) peaks arg X / ω after the incident crest.
    lag = math.degrees(np.angle(ratio))
    return dict(added=added, damping=damping, exciting=abs(exciting), rao=rao, lag=lag,
                inertia=inertia, stiffness=stiffness, panels=body.mesh.nb_faces, k=k)


def main():
    tier = sys.argv[1] if len(sys.argv) > 1 else "quick"
    if tier not in ("quick", "full"):
        sys.exit(f"tier must be quick or full, not '{tier}'")
    # The full tier halves the panels across the section: the along-span
    # size hardly matters in the middle strip (the two spans agree to 1%).
    panel, along = (0.025, 0.1) if tier == "quick" else (0.0125, 0.1)
    spans = (20, 40)
    print(
        "Capytaine " + cpt.__version__ + ", linear potential flow in the frequency domain; "
        f"each section extruded into a box of span {spans[0]} and {spans[1]} beams in beam "
        f"seas, panels of about {1e3 * panel:.1f} mm across the section and {1e3 * along:.0f} mm "
        "along the span, and the 2D coefficients taken from the "
        "middle fifth of the span. RAO and lag as in the in-waves tables: roll amplitude over "
        "k a_I, heave amplitude over a_I, and the motion's phase behind the incident crest at "
        "the body's centre. *T_0*: the natural period without added inertia; *T_n*, *ζ*: with the "
        "added inertia at the natural frequency itself, and the radiation damping ratio there "
        "(what a free-decay test in still water would show without viscosity).\n"
    )
    print("| case | dof | span / B | panels | added (kg/m, kg m²/m) | damping | RAO | lag (deg) | "
          "T_0 (s) | T_n (s) | ζ |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for b in BODIES:
        for s in spans:
            r = section_response(b, s * b["beam"], panel, along)
            t0 = 2 * math.pi * math.sqrt(r["inertia"] / r["stiffness"])
            tn, zeta = free_decay(b, s * b["beam"], panel, along, r["inertia"], r["stiffness"])
            print(
                f"| {b['case']} | {b['dof']} | {s} | {r['panels']} | {r['added']:.4g} | "
                f"{r['damping']:.4g} | {r['rao']:.3f} | {r['lag']:.0f} | {t0:.3f} | {tn:.3f} | "
                f"{zeta:.3f} |"
            )
            sys.stdout.flush()


def curve(case, periods, tier):
    """RAO and lag of one section over `periods`, as CSV on stdout (the
    shorter span: the two agree to about 1%)."""
    matches = [b for b in BODIES if b["case"] == case]
    if not matches:
        sys.exit(f"no section for case '{case}'; known: " + ", ".join(b["case"] for b in BODIES))
    panel, along = (0.025, 0.1) if tier == "quick" else (0.0125, 0.1)
    cpt.set_logging("ERROR")
    print(f"# Capytaine {cpt.__version__}, {tier} panels, span 20 B: "
          f"validation/potential_flow.py curve {case} {','.join(str(t) for t in periods)} {tier}")
    print("period,dof,rao,lag_deg")
    for t in periods:
        b = dict(matches[0], period=t)
        r = section_response(b, 20 * b["beam"], panel, along)
        print(f"{t},{b['dof']},{r['rao']:.5f},{r['lag']:.2f}")
        sys.stdout.flush()


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "curve":
        if len(sys.argv) < 4:
            sys.exit("usage: potential_flow.py curve CASE T1,T2,... [quick|full]")
        curve(sys.argv[2], [float(v) for v in sys.argv[3].split(",")],
              sys.argv[4] if len(sys.argv) > 4 else "quick")
    else:
        main()

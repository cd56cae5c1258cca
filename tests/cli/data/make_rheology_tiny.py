#!/usr/bin/env python3
"""Writes rheology_tiny.csv and the constant eta_in tables beside it: TEST
DATA in the campaign format of docs/dense.md, made up from closed forms, not
simulation results.  Used by tests/cli/test_cli_compare.c and
tests/jamming/test_jam_cli_campaign.c.

  phi 0.05 (unglued, 3 Ca):  eta_rel = exp(2.5 phi) (1 + d), d = +1, -0.5, +0.5 %,
                             error 1 %: the dilute model of a constant
                             eta_in = 2.5 (eq_lim_visceff1) within 1 sigma
  phi 0.3 (glued, 3 Ca):     eta_rel_bulk = (1 - phi)^-2.5 (1 + d), error 2 %:
                             krieger (eq_lim_visceff2) within 1 sigma, dilute
                             13 % below
  phi 0.75, 0.85 (glued, 6 Ca each): Herschel-Bulkley (eq_HB) sigma-hat =
                             ca_eff = s_y + k Ca^p with s_y = 0.05, 0.12,
                             k = 2, p = 0.56, times (1 + 1 % x a fixed
                             pattern), error 1 %; eta_rel_bulk = ca_eff/ca
Run: /usr/bin/python3 tests/cli/data/make_rheology_tiny.py (from anywhere)."""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
COLS = ("phi_eff_nominal,phi_eff,phi_bare,ca,ca_err,ca_eff,ca_eff_err,shear_rate,"
        "shear_rate_bulk,shear_rate_bulk_err,cells,cells_glued,cell_radius,kappa_s,"
        "eta_rel,eta_rel_err,eta_rel_bulk,eta_rel_bulk_err,eta_rel_stresslet,"
        "eta_rel_stresslet_err,share_shear,share_bending,share_area,share_volume,share_int,"
        "particle_pressure,particle_pressure_err,N1,N1_err,N2,N2_err,taylor_D,taylor_D_err,"
        "inclination_xz,inclination_xz_err,marked_node_rate_cell0,body_rotation_rate_cell0,"
        "motion_cell0,mach,reynolds,steps,strain,transient_strain,wall_seconds,commit,summary").split(",")
PATTERN = (1.0, -0.7, 0.4, -1.2, 0.9, -0.3)  # fixed "noise", in % of the value


def row(phi, ca, eta, err_rel, glued, i):
    ncell = max(1, round(phi * 100))
    rate = 1e-3
    rate_bulk = rate * (0.8 if glued else 1.0)
    eta_nominal = eta * rate_bulk / rate  # wall stress over the nominal rate
    r = dict(phi_eff_nominal=phi, phi_eff=phi, phi_bare=phi / 1.295, ca=ca, ca_err=0.01 * ca if glued else 0,
             ca_eff=ca * eta, ca_eff_err=ca * eta * err_rel, shear_rate=rate,
             shear_rate_bulk=rate_bulk, shear_rate_bulk_err=0.01 * rate_bulk, cells=ncell,
             cells_glued=2 * max(1, ncell // 10) if glued else 0, cell_radius=6,
             kappa_s=0.16666666666666666 * rate * 6 / ca,
             eta_rel=eta_nominal if glued else eta, eta_rel_err=err_rel * (eta_nominal if glued else eta),
             eta_rel_bulk=eta if glued else eta * 1.1, eta_rel_bulk_err=err_rel * eta,
             eta_rel_stresslet=eta, eta_rel_stresslet_err=err_rel * eta,
             share_shear=0.75, share_bending=0.15, share_area=0.02, share_volume=0.0,
             share_int=0.08, particle_pressure=1e-6 * phi, particle_pressure_err=2e-7,
             N1=-1e-6 if phi < 0.4 else 1e-6, N1_err=3e-7, N2=-2e-7, N2_err=1e-7,
             taylor_D=0.2, taylor_D_err=0.01, inclination_xz=0.3, inclination_xz_err=0.05,
             marked_node_rate_cell0=0.35, body_rotation_rate_cell0=0.3,
             motion_cell0="tumbling" if ca < 0.05 else "tank-treading", mach=0.02, reynolds=0.1,
             steps=20000, strain=20, transient_strain=5, wall_seconds=100 + i,
             commit="0000000test0", summary=f"test-data/point{i:02d}.json")
    return ",".join(f"{r[c]:.10g}" if isinstance(r[c], float) else str(r[c]) for c in COLS)


def main():
    rows = []
    for j, (ca, d) in enumerate(zip((0.001, 0.01, 0.1), (1.0, -0.5, 0.5))):
        rows.append(row(0.05, ca, math.exp(2.5 * 0.05) * (1 + d / 100), 0.01, False, len(rows)))
    for j, (ca, d) in enumerate(zip((0.001, 0.01, 0.1), (-1.0, 1.5, 0.5))):
        rows.append(row(0.3, ca, (1 - 0.3) ** -2.5 * (1 + d / 100), 0.02, True, len(rows)))
    for phi, sy in ((0.75, 0.05), (0.85, 0.12)):
        for j, ca in enumerate((1e-4, 4e-4, 1.6e-3, 6.4e-3, 2.56e-2, 0.1)):
            s = (sy + 2 * ca ** 0.56) * (1 + PATTERN[j] / 100)
            rows.append(row(phi, ca, s / ca, 0.01, True, len(rows)))
    with open(os.path.join(HERE, "rheology_tiny.csv"), "w") as f:
        f.write("# TEST DATA, NOT SIMULATION RESULTS: made up from closed forms by\n"
                "#   tests/cli/data/make_rheology_tiny.py in the campaign format of docs/dense.md\n"
                "# units: lattice units; eta_rel dimensionless; ca = eta0 rate r/kappa_s at the rate eta refers to\n")
        f.write(",".join(COLS) + "\n")
        f.write("\n".join(rows) + "\n")
    with open(os.path.join(HERE, "eta_in_const.csv"), "w") as f:
        f.write("# TEST TABLE: eta_in = 2.5 at every Ca (closed forms eq_lim_visceff1, eq_lim_visceff2)\n"
                "# written by tests/cli/data/make_rheology_tiny.py\nca,eta_in\n1e-6,2.5\n10,2.5\n")
    with open(os.path.join(HERE, "eta_in_const_chi.csv"), "w") as f:
        f.write("# TEST TABLE: eta_in = 2.5 at every Ca and chi (confined = dilute)\n"
                "# written by tests/cli/data/make_rheology_tiny.py\nca,chi,eta_in\n"
                "1e-6,0.1,2.5\n10,0.1,2.5\n1e-6,3,2.5\n10,3,2.5\n")


if __name__ == "__main__":
    main()

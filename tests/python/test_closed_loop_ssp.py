"""The closed loop as an SSP archive (examples/closed_loop_ssp.py) in libcosim, Ecos and fmpy.

The three masters run the same archive and do not give the same trajectory.
Each one is reproduced to the last bit by the Python loop of closed_loop.py
with that master's coupling (closed_loop.simulate's options), which says what
each does differently; all three have the one-step delay of a Jacobi master
(x over [t_k, t_k+1] = law(s_k-1)):

| master | pendulum's x in initialization mode | x over [t_0, t_1], [t_1, t_2] | clock |
|---|---|---|---|
| libcosim | law(s_0): it passes the initial outputs through the controller | law(s_0), law(s_0) | nanoseconds |
| Ecos | law(0, 0) = 0: one transfer, from the controller's start inputs (0) | law(s_0), law(s_0) | t + h |
| fmpy simulate_ssp | not set (its start value 0) | 0, law(0, 0) = 0: connectors start at 0 | t + h |

With the point-mass fibres the initial state depends on x (the masses start
on the straight lines to the anchors displaced by x), so Ecos' pendulum starts
with the fibres to the undisplaced anchors and the first command then moves
both anchors by 29 mm at once: that is the libcosim/Ecos difference (phi(2 s)
2.07e-5 vs 6.2e-6 rad, max |dphi| 8.1e-4 rad).  Evidence beyond the replays:
with massless fibres the initial state does not depend on x and the two agree
to the clocks' last bits; and with the controller's inputs started at the
pendulum's initial outputs (``--consistent-inputs``) Ecos' one transfer carries
the first command and Ecos agrees with libcosim, point masses included.  The
difference is the masters' (what they transfer when), not the FMU's.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from conftest import REPO_ROOT
from test_closed_loop import CONTROLLER_FMU, PHI_5, SETTLE_AFTER

sys.path.insert(0, str(REPO_ROOT / "examples"))
import closed_loop as cl  # noqa: E402
import closed_loop_ssp as cs  # noqa: E402
import masters  # noqa: E402

COUPLINGS = {  # closed_loop.simulate's options that reproduce each master
    "libcosim": dict(x_in_initialization=True, transfer_before_first_step=True, clock=masters.nanosecond_clock),
    "ecos": dict(x_in_initialization=False, transfer_before_first_step=True, clock=masters.accumulated_clock),
    "fmpy": dict(x_in_initialization=False, transfer_before_first_step=False, clock=masters.accumulated_clock),
}


@pytest.fixture(scope="module")
def ssp_of(fmu_path, tmp_path_factory):
    """ssp_of(n_masses, consistent=False) -> the archive for the 5 deg case, written by
    the documented command (``--consistent-inputs`` if consistent)."""
    cache = {}

    def get(n_masses: int, consistent: bool = False):
        if (n_masses, consistent) not in cache:
            out = tmp_path_factory.mktemp("ssp") / "closed_loop.ssp"
            done = subprocess.run(
                [sys.executable, str(REPO_ROOT / "examples" / "closed_loop_ssp.py"), "--no-run", "--out", str(out),
                 "--fmu", str(fmu_path), "--controller", str(CONTROLLER_FMU), "--n-masses", str(n_masses)]
                + (["--consistent-inputs"] if consistent else []),
                capture_output=True, text=True, timeout=300)
            assert done.returncode == 0, done.stderr
            cache[(n_masses, consistent)] = out
        return cache[(n_masses, consistent)]

    return get


@pytest.fixture(scope="module")
def runs(ssp_of):
    """runs(n_masses, master, consistent=False) -> Trajectory of the master on the archive, cached."""
    cache = {}

    def get(n_masses: int, master: str, consistent: bool = False) -> cl.Trajectory:
        key = (n_masses, master, consistent)
        if key not in cache:
            cache[key] = cs.MASTERS[master](ssp_of(n_masses, consistent))
        return cache[key]

    return get


@pytest.fixture(scope="module")
def replays(fmu_path):
    """replays(n_masses, master, **changes) -> the Python loop with the master's coupling."""
    cache = {}

    def get(n_masses: int, master: str, **changes) -> cl.Trajectory:
        key = (n_masses, master, tuple(sorted(changes.items())))
        if key not in cache:
            case = cl.closed_loop_case(n_masses, PHI_5)
            gains = cl.design(cl.Plant.from_parameters(cl.fmu_parameters(fmu_path, case)))
            cache[key] = cl.simulate(fmu_path, gains, case, **{**COUPLINGS[master], **changes})
        return cache[key]

    return get


def test_the_archive_holds_the_loop_and_its_parameter_sets(ssp_of, fmu_path):
    """fmpy reads it with schema validation (.ssd and both .ssv); the
    components, connections and parameters are the loop's."""
    import zipfile

    from fmpy.ssp.ssd import get_connections, read_ssd, read_ssv

    ssp = ssp_of(10)
    with zipfile.ZipFile(ssp) as z:
        assert sorted(z.namelist()) == ["SystemStructure.ssd", "resources/FibrePendulum.fmu",
                                        "resources/PdController.fmu", "resources/controller.ssv",
                                        "resources/pendulum.ssv"]
        assert z.read("resources/FibrePendulum.fmu") == fmu_path.read_bytes()
    system = read_ssd(str(ssp)).system  # validates against the SSP 1.0 schema
    assert [e.name for e in system.elements] == ["pendulum", "controller"]
    links = {(a.parent.name, a.name, b.parent.name, b.name) for a, b in get_connections(system)}
    assert links == {("pendulum", "phi", "controller", "phi"), ("pendulum", "omega", "controller", "omega"),
                     ("controller", "x", "pendulum", "x")}
    want = cs.parameters(fmu_path, cl.closed_loop_case(10, PHI_5))
    for instance, values in want.items():
        got = {p.name: p.value for p in read_ssv(str(ssp), cs.ssv_path(instance)).parameters}  # strings
        assert {name: type(values[name])(text) for name, text in got.items()} == values, instance


@pytest.mark.parametrize("n_masses", [10, 0])
@pytest.mark.parametrize("master", ["libcosim", "ecos", "fmpy"])
def test_each_master_is_a_replay_of_its_coupling(runs, replays, report, n_masses, master):
    """Bit for bit: phi and omega at every communication point, and the
    commands.  libcosim and fmpy record the command held over the next step
    (x[k] at t_k); Ecos reads the controller after the transfer of the new
    inputs, so its x at t_k is the command of the step after, law(s_k).
    fmpy records no initial row: its trajectory starts at t_1."""
    got, want = runs(n_masses, master), replays(n_masses, master)
    first = 1 if master == "fmpy" else 0
    n = got.t.size
    np.testing.assert_array_equal(got.t, want.t[first:first + n])
    np.testing.assert_array_equal(got.phi, want.phi[first:first + n])
    np.testing.assert_array_equal(got.omega, want.omega[first:first + n])
    if master == "ecos":
        np.testing.assert_array_equal(got.x[:-1], want.x[1:n])
    else:
        np.testing.assert_array_equal(got.x, want.x[first:first + n])
    report[f"closed-loop SSP {master}, n_masses {n_masses}: phi(2 s) [rad]"] = float(got.phi[-1])


@pytest.mark.parametrize("n_masses", [10, 0])
def test_the_masters_differ_by_their_couplings(runs, report, n_masses):
    """What the couplings do (measured): with point masses, x in
    initialization or not moves the trajectory by ~1e-3 rad (libcosim vs Ecos);
    with massless fibres it does not matter and libcosim and Ecos agree to
    their clocks' last bits.  fmpy's two uncontrolled first steps move it by
    ~1e-3 rad either way.  All three settle as designed."""
    lc, ec, fp = (runs(n_masses, m) for m in ("libcosim", "ecos", "fmpy"))
    d_ecos = float(np.max(np.abs(lc.phi - ec.phi)))
    d_fmpy = float(np.max(np.abs(lc.phi[1:] - fp.phi)))
    report[f"closed-loop SSP n_masses {n_masses}: max |dphi| libcosim-Ecos, libcosim-fmpy [rad]"] = [d_ecos, d_fmpy]
    if n_masses:
        assert 1e-4 < d_ecos < 2e-3
    else:
        assert d_ecos < 1e-12
    assert 1e-4 < d_fmpy < 2e-3
    bound = cl.SETTLED_FRACTION * PHI_5
    for r in (lc, ec, fp):
        assert np.max(np.abs(r.phi[r.t >= SETTLE_AFTER])) < bound
        assert np.max(np.abs(r.x)) <= cl.X_MAX



def test_consistent_controller_inputs_make_ecos_agree_with_libcosim(runs, replays, report):
    """The intervention that confirms the cause: with the controller's inputs
    started at phi_start, omega_start (``--consistent-inputs``), Ecos' one
    transfer in initialization carries the first command law(s_0), so Ecos is
    libcosim's coupling on its own clock (bit for bit) and agrees with libcosim
    to the clocks' last bits with the point-mass fibres too; libcosim does not
    change (it already passed s_0 through the controller)."""
    ecos, lc = runs(10, "ecos", True), runs(10, "libcosim", True)
    want = replays(10, "ecos", x_in_initialization=True)
    np.testing.assert_array_equal(ecos.phi, want.phi)
    np.testing.assert_array_equal(lc.phi, runs(10, "libcosim").phi)
    d = float(np.max(np.abs(ecos.phi - lc.phi)))
    report["closed-loop SSP point masses, consistent inputs: max |dphi| libcosim-Ecos [rad]"] = d
    assert d < 1e-12

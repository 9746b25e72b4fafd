"""The Python package against the command line: every function's numbers equal the
binary's ``--json`` for the same inputs (the default design and tests/data/variant-b.toml),
bad input raises fullcircle.Error with the command line's message, ik_many equals ik pose
by pose, long calls release the GIL and stop on Ctrl+C, and the Dask sweep's costs equal
``allocate --method optimum --json`` design by design.

The binary is $FULLCIRCLE_BIN, else target/debug/fullcircle or target/release/fullcircle of
the repository (the README's test command builds the debug one).
"""

import json
import math
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import fullcircle as fc

ROOT = Path(__file__).resolve().parents[2]
VARIANT_B = ROOT / "tests" / "data" / "variant-b.toml"


def binary() -> str:
    env = os.environ.get("FULLCIRCLE_BIN")
    if env:
        return env
    for p in (ROOT / "target" / "debug" / "fullcircle", ROOT / "target" / "release" / "fullcircle"):
        if p.exists():
            return str(p)
    pytest.fail("no fullcircle binary: build it (cargo build) or set FULLCIRCLE_BIN")


def cli(*args, ok=True):
    r = subprocess.run([binary(), *map(str, args)], capture_output=True, text=True)
    if ok:
        assert r.returncode == 0, r.stderr
        return json.loads(r.stdout)
    assert r.returncode != 0
    return r.stderr.strip()


def cli_error(*args) -> str:
    """The command line's one-line message (without its 'error: ')."""
    line = cli(*args, ok=False)
    assert line.count("\n") == 0, line
    return line.removeprefix("error: ")


def without(d, *keys):
    return {k: v for k, v in d.items() if k not in keys}


def plain(v):
    """numpy arrays as lists, for comparing with JSON."""
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, dict):
        return {k: plain(x) for k, x in v.items()}
    if isinstance(v, list):
        return [plain(x) for x in v]
    return v


DESIGNS = [
    pytest.param(None, id="default"),
    pytest.param(VARIANT_B, id="variant-b"),
]


def design_of(path):
    return fc.Design.load(path) if path else fc.Design.default()


def design_args(path):
    return ["--design", path] if path else []


@pytest.mark.parametrize("path", DESIGNS)
def test_sensitivity_equals_the_cli(path):
    py = fc.sensitivity(design_of(path), grid=(12, 8))
    assert py == cli(*design_args(path), "sensitivity", "--grid", "12x8", "--json")


@pytest.mark.parametrize("path", DESIGNS)
def test_allocate_optimum_equals_the_cli(path):
    py = fc.allocate(design_of(path), method="optimum", grid="36x21")
    c = cli(*design_args(path), "allocate", "--method", "optimum", "--grid", "36x21", "--json")
    assert without(py, "seconds") == without(c, "seconds")
    assert math.isfinite(py["cost"]) and py["feasible"]


@pytest.mark.parametrize("path", DESIGNS)
def test_allocate_ga_equals_the_cli(path):
    py = fc.allocate(design_of(path), method="both", grid=(12, 8), seed=3, population=20,
                     generations=15)
    c = cli(*design_args(path), "allocate", "--method", "both", "--grid", "12x8", "--seed", 3,
            "--population", 20, "--generations", 15, "--json")
    assert without(py, "seconds", "optimum") == without(c, "seconds", "optimum")
    assert without(py["optimum"], "seconds") == without(c["optimum"], "seconds")


@pytest.mark.parametrize("path", DESIGNS)
def test_ik_and_errmap_equal_the_cli(path):
    d = design_of(path)
    pose = (500.0, 0.0, 100.0) if path is None else (480.0, 50.0, 90.0)
    text = ",".join(repr(x) for x in pose)
    py = fc.ik(d, pose)
    c = cli(*design_args(path), "ik", "--pose", text, "--json")
    assert without(plain(py), "angles_deg") == c
    assert py["angles_deg"].tolist() == c["phi_deg"]
    e = fc.errmap(d, pose)
    c = cli(*design_args(path), "errmap", "--pose", text, "--json")
    assert without(plain(e), "j_theta", "j_r") == c
    assert e["j_theta"].shape == (3, 15) and e["j_r"].shape == (3, 48)
    assert e["j_theta"].tolist() == c["orientation"]["J"]
    assert e["j_r"].tolist() == c["position"]["J"]


@pytest.mark.parametrize("path", DESIGNS)
def test_montecarlo_equals_the_cli(path):
    py = fc.montecarlo(design_of(path), samples=300, seed=5, grid=(6, 4))
    c = cli(*design_args(path), "montecarlo", "--samples", 300, "--seed", 5, "--grid", "6x4",
            "--json")
    assert without(py, "seconds") == without(c, "seconds")


def test_montecarlo_of_a_given_set_equals_the_cli(tmp_path):
    sigma = dict(zip(fc.KINDS, [0.2, 0.5, 3.0, 3.0, 0.4, 1.0, 2.0, 6.0, 4.0]))
    tol = tmp_path / "sigma"
    tol.write_text("[sigma]\n" + "".join(f"{k} = {v!r}\n" for k, v in sigma.items()))
    py = fc.montecarlo(fc.Design.default(), sigma, samples=300, grid=(6, 4))
    c = cli("montecarlo", "--tolerances", tol, "--samples", 300, "--grid", "6x4", "--json")
    c["tolerances"] = "sigma"
    assert without(py, "seconds") == without(c, "seconds")
    # Nine numbers in KINDS order are the same set.
    same = fc.montecarlo(fc.Design.default(), list(sigma.values()), samples=300, grid=(6, 4))
    assert without(same, "seconds") == without(py, "seconds")


def test_calibrate_equals_the_cli_from_a_file_and_from_an_array(tmp_path):
    m = tmp_path / "m.csv"
    cli("calibrate", "--simulate", "--poses", 40, "--noise", 1, "--outliers", 2, "--seed", 4,
        "--save-measurements", m, "--json")
    c = cli("calibrate", "--measurements", m, "--prior", "auto", "--json")
    py = fc.calibrate(fc.Design.default(), m, prior="auto")
    assert py == c
    rows = np.loadtxt(m, delimiter=",", comments="#", skiprows=1)
    assert rows.shape[1] == 6
    from_array = fc.calibrate(fc.Design.default(), rows, prior="auto")
    assert from_array == c
    assert len(py["rejected"]) == 2


def test_a_review_reads_as_the_cli_reads_it(tmp_path):
    r = tmp_path / "r.toml"
    r.write_text(
        '[review]\nname = "bracket"\ndesign = "%s"\n\n[sigma]\n' % VARIANT_B
        + "".join(f"{k} = 1.5\n" for k in fc.KINDS)
        + '\n[[configuration]]\nname = "far corner"\nangles_deg = [95.0, 325.0, 65.0]\n'
    )
    rev = fc.Review.load(r)
    assert rev.name == "bracket"
    assert rev.design == fc.Design.load(VARIANT_B)
    assert rev.sigma.tolist() == [1.5] * 9
    (c,) = rev.configurations
    assert c["name"] == "far corner"
    np.testing.assert_allclose(c["angles_deg"], [95.0, 325.0, 65.0], atol=1e-9)


def test_the_design_reads_replaces_and_writes(tmp_path):
    d = fc.Design.default()
    d2 = d.replace({"chain12.active_length": 330.0})
    assert d2["chain12.active_length"] == 330.0 and d["chain12.active_length"] == 325.0
    p = tmp_path / "d.toml"
    d2.save(p)
    assert fc.Design.load(p) == d2 == fc.Design.loads(d2.dumps())
    assert "chain12.active_length" in d.keys()
    assert len(fc.SOURCES) == 48 and len(fc.KINDS) == 9 and fc.KINDS[0] == "dld12"


def test_ik_many_equals_ik_pose_by_pose():
    d = fc.Design.default()
    rng = np.random.default_rng(7)
    n = 100_000
    theta = rng.uniform(0, 2 * np.pi, n)
    rho = rng.uniform(250, 700, n)  # partly beyond the task section: some unreachable
    z = rng.uniform(-50, 250, n)
    poses = np.column_stack([rho * np.cos(theta), rho * np.sin(theta), z])
    angles, ok = fc.ik_many(d, poses)
    assert angles.shape == (n, 3) and ok.shape == (n,) and ok.dtype == bool
    assert 0 < ok.sum() < n
    for i in rng.choice(n, 400, replace=False):
        try:
            r = fc.ik(d, tuple(poses[i]))
        except fc.Error:
            assert not ok[i] and np.isnan(angles[i]).all()
            continue
        assert ok[i]
        assert angles[i].tolist() == r["angles_deg"].tolist()


def test_bad_input_raises_the_cli_messages(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(fc.Design.default().dumps().replace("active_length = 325", "active_length = -325"))
    with pytest.raises(fc.Error) as e:
        fc.Design.load(bad)
    assert str(e.value) == cli_error("--design", bad, "ik", "--pose", "500,0,100")
    assert isinstance(e.value, ValueError)
    with pytest.raises(fc.Error) as e:
        fc.ik(fc.Design.default(), (2000.0, 0.0, 0.0))
    # (The pose as --pose would spell it: the shortest text of each number.)
    assert str(e.value) == cli_error("ik", "--pose", "2000,0,0")
    tol = tmp_path / "sigma"
    tol.write_text("[sigma]\nfoo = 1.0\n")
    with pytest.raises(fc.Error) as e:
        fc.montecarlo(fc.Design.default(), {"foo": 1.0})
    assert str(e.value) == cli_error("montecarlo", "--tolerances", tol).replace(str(tol), "sigma")
    with pytest.raises(fc.Error) as e:
        fc.sensitivity(fc.Design.default(), grid="1x1")
    assert str(e.value) == cli_error("sensitivity", "--grid", "1x1")


def test_a_long_call_releases_the_gil():
    d = fc.Design.default()
    done = threading.Event()
    t = threading.Thread(
        target=lambda: (fc.montecarlo(d, samples=6000, grid=(15, 9)), done.set())
    )
    ticks = 0
    t.start()
    while not done.is_set() and t.is_alive():
        ticks += 1
        time.sleep(0.001)
    t.join()
    assert done.is_set(), "the call failed"
    # The main thread ran all along (with the GIL held it would not have run at all).
    assert ticks > 20, ticks


def test_ctrl_c_stops_a_long_call():
    # The child installs Python's own Ctrl+C handler, as an interactive session has it: a
    # process started in the background by a non-interactive shell (CI run with `&`)
    # inherits SIGINT ignored, and Python then leaves it ignored.
    code = (
        "import fullcircle as fc, signal, sys\n"
        "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
        "print('start', flush=True)\n"
        "try:\n"
        "    fc.montecarlo(fc.Design.default(), samples=200000, grid=(71, 41))\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted', flush=True); sys.exit(3)\n"
    )
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "start"
    time.sleep(1.0)
    t0 = time.perf_counter()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=60)
    assert p.returncode == 3 and "interrupted" in out
    assert time.perf_counter() - t0 < 20


def test_the_dask_sweep_costs_equal_allocate_design_by_design(tmp_path):
    out = tmp_path / "sweep"
    r = subprocess.run(
        [sys.executable, str(ROOT / "examples" / "dask_sweep.py"), "--steps", "3", "--workers",
         "2", "--out", str(out)],
        capture_output=True, text=True, timeout=600,
    )
    assert r.returncode == 0, r.stderr
    assert (out / "sweep.png").stat().st_size > 1000
    lines = (out / "sweep.csv").read_text().splitlines()
    header = lines[0].split(",")
    assert header == ["chain12.active_length", "chain12.strut_length", "cost", "feasible"]
    assert len(lines) == 1 + 9
    for line in lines[1:]:
        a, b, cost, feasible = line.split(",")
        d = fc.Design.default().replace({header[0]: float(a), header[1]: float(b)})
        f = tmp_path / "d.toml"
        d.save(f)
        c = cli("--design", f, "allocate", "--method", "optimum", "--grid", "36x21", "--json")
        assert float(cost) == c["cost"], line
        check = cli("check-design", f, "--grid", "36x21", "--json")
        ok = check["reachable_share"] == 1.0 and check["beta_limit_violations"] == 0
        assert (feasible == "true") == ok, (line, check)


def test_out_of_range_settings_and_shapes_are_refused_as_the_cli_refuses_them():
    d = fc.Design.default()
    with pytest.raises(fc.Error) as e:
        fc.allocate(d, method="ga", generations=10**11)
    first = cli("allocate", "--generations", 10**11, ok=False).splitlines()[0]
    assert str(e.value) == first.removeprefix("error: ")
    with pytest.raises(fc.Error) as e:
        fc.allocate(d, cp=-1.0)
    assert str(e.value) == cli_error("--cp", "-1", "allocate", "--method", "optimum")
    for call in (
        lambda: fc.ik_many(d, [[1.0, 2.0]]),
        lambda: fc.calibrate(d, [[1.0, 2.0, 3.0]]),
        lambda: fc.montecarlo(d, [float("nan")] * 9),
        lambda: fc.check_design(d, clearance_mm=-1.0),
    ):
        with pytest.raises(fc.Error):
            call()
    # An integer array is an array of numbers like any other.
    angles, ok = fc.ik_many(d, np.array([[500, 0, 100]], dtype=np.int64))
    assert ok.tolist() == [True]


def _box_stl(lo, hi):
    """A closed box as binary STL bytes (written here, not by the package)."""
    import struct

    c = lambda i: (hi[0] if i & 1 else lo[0], hi[1] if i & 2 else lo[1], hi[2] if i & 4 else lo[2])
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    tris = [t for q in quads for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))]
    out = bytearray(80) + struct.pack("<I", len(tris))
    for t in tris:
        out += struct.pack("<3f", 0, 0, 0)
        for i in t:
            out += struct.pack("<3f", *c(i))
        out += b"\0\0"
    return bytes(out)


def test_a_design_reads_its_meshes_and_checks_them(tmp_path):
    (tmp_path / "cad").mkdir()
    # A bracket reaching from P past the Z axis: it meets the axis at every node.
    (tmp_path / "cad" / "bracket.stl").write_bytes(_box_stl((-700, -5, -5), (-20, 5, 5)))
    text = fc.Design.default().dumps() + '\n[meshes]\n"platform.bracket" = "cad/bracket.stl"\n'
    p = tmp_path / "d.toml"
    p.write_text(text)
    d = fc.Design.load(p)
    plain = fc.check_design(fc.Design.default(), grid="6x4")
    c = fc.check_design(d, grid="6x4")
    assert plain["collisions"] == 0
    assert c["collisions"] == c["reachable"] > 0
    # Saved elsewhere, it names the file relative to itself and reads back the same.
    (tmp_path / "out").mkdir()
    d.save(tmp_path / "out" / "d.toml")
    assert "../cad/bracket.stl" in (tmp_path / "out" / "d.toml").read_text()
    assert fc.Design.load(tmp_path / "out" / "d.toml") == d
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace("cad/bracket.stl", "cad/missing.stl"))
    with pytest.raises(fc.Error) as e:
        fc.Design.load(bad)
    assert 'meshes."platform.bracket"' in str(e.value) and "missing.stl" in str(e.value)


def test_a_design_from_text_names_its_meshes_rightly_when_saved(tmp_path, monkeypatch):
    (tmp_path / "cad").mkdir()
    (tmp_path / "cad" / "b.stl").write_bytes(_box_stl((0, 0, 0), (1, 1, 1)))
    monkeypatch.chdir(tmp_path)
    d = fc.Design.loads(fc.Design.default().dumps() + '\n[meshes]\nplatform = "cad/b.stl"\n')
    (tmp_path / "out").mkdir()
    d.save(tmp_path / "out" / "d.toml")
    assert "../cad/b.stl" in (tmp_path / "out" / "d.toml").read_text()
    assert fc.Design.load(tmp_path / "out" / "d.toml") == d

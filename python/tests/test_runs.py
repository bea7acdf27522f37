"""Runs from Python: the GIL is released, progress is reported, Ctrl-C and exceptions from the callback stop a run,
and the solver gives the series of the CLI."""

import os
import signal
import threading
import time

import numpy as np
import pytest

import bsgen
from conftest import run_cli


def test_generation_releases_the_gil(archipelago):
    ticks = []
    done = threading.Event()

    def other():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=other)
    t.start()
    t0 = time.perf_counter()
    bsgen.generate(archipelago, blocks=120, block_elements=128, ranks=2, threads=2)
    t1 = time.perf_counter()
    done.set()
    t.join()
    during = [x for x in ticks if t0 < x < t1]
    # With the GIL held the other thread would not run at all during the generation; released, it ticks every ms
    # (fewer on a loaded machine, but hundreds in a run of a second or more).
    assert t1 - t0 > 0.3
    assert len(during) >= 100


def test_progress_reports_every_stage(archipelago):
    seen = []
    bsgen.generate(archipelago, blocks=30, block_elements=32, progress=lambda s, f, d: seen.append((s, f, d)))
    stages = [s for s, f, _ in seen if f == 0.0]
    for s in ("simplify", "refine", "adapt", "partition"):
        assert s in stages
    assert all(0.0 <= f <= 1.0 for _, f, _ in seen)
    assert any(d for _, f, d in seen if f == 1.0)


def test_progress_true_prints_a_line_per_stage(archipelago, capfd):
    bsgen.generate(archipelago, blocks=12, block_elements=32, progress=True)
    lines = capfd.readouterr().err.splitlines()
    assert any(line.startswith("simplify") for line in lines) and any(line.startswith("partition") for line in lines)


def test_an_exception_in_the_callback_stops_the_run(archipelago):
    class Stop(Exception):
        pass

    def progress(stage, fraction, detail):
        if stage == "refine":
            raise Stop(stage)

    with pytest.raises(Stop, match="refine"):
        bsgen.generate(archipelago, blocks=30, block_elements=32, progress=progress)


def interrupted_after(seconds, run):
    """Sends SIGINT to this process `seconds` into run(); returns how long after the signal KeyboardInterrupt came."""
    fired = []

    def interrupt():
        fired.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(seconds, interrupt)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        run()
    late = time.perf_counter() - fired[0]
    timer.join()
    return late


def test_ctrl_c_interrupts_a_generation(archipelago, tmp_path):
    t0 = time.perf_counter()
    bsgen.generate(archipelago, blocks=120, block_elements=128, threads=2)
    full = time.perf_counter() - t0
    late = interrupted_after(0.3 * full, lambda: bsgen.generate(archipelago, blocks=120, block_elements=128, threads=2))
    assert late < max(0.5, 0.3 * full)


def test_ctrl_c_interrupts_a_simulation(examples):
    grid = bsgen.generate(str(examples / "inlet.14"), blocks=40, block_elements=32)
    late = interrupted_after(0.5, lambda: bsgen.simulate(grid, days=2, interval=60))
    assert late < 0.5


def test_simulation_gives_the_series_of_the_cli(examples, tmp_path):
    mesh = str(examples / "inlet.14")
    grid = bsgen.generate(mesh, blocks=40, block_elements=32)
    run = bsgen.simulate(grid, days=0.02, interval=120)
    assert run.values.shape == (len(run.times), len(run.stations)) and run.values.dtype == np.float64
    assert run.times[0] == 0 and run.times[-1] == pytest.approx(0.02 * 86400)
    assert run.kernel == "lattice" and run.steps > 0
    assert np.abs(run.values).max() > 0
    grid.write(str(tmp_path / "grid"))
    run_cli("simulate", tmp_path / "grid", "--days", 0.02, "--interval", 120, "-o", tmp_path / "sim")
    run.write(str(tmp_path / "py_sim"))
    assert (tmp_path / "sim" / "stations.csv").read_bytes() == (tmp_path / "py_sim" / "stations.csv").read_bytes()
    c = bsgen.compare(str(tmp_path / "sim" / "stations.csv"), run)
    assert c["stations"] and all(s["rms_m"] == 0 for s in c["stations"])
    with pytest.raises(bsgen.OptionError, match="--order"):
        bsgen.simulate(grid, days=0.02, order=3)


def test_runs_from_two_threads_at_once(archipelago, tmp_path):
    """netCDF-C is not thread-safe: writes of grid.nc and to_xarray from two threads must not crash it."""
    pytest.importorskip("xarray")
    grids = [bsgen.generate(archipelago, blocks=b, block_elements=32) for b in (20, 24)]
    errors = []

    def work(k):
        try:
            for i in range(4):
                grids[k].write(str(tmp_path / f"g{k}_{i}"), formats=["ugrid"])
                assert int(grids[k].to_xarray().mesh2d_mask.sum()) == int(grids[k].mask.sum())
        except Exception as e:  # noqa: BLE001 - reported below
            errors.append(e)

    threads = [threading.Thread(target=work, args=(k,)) for k in (0, 1)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    first = [(tmp_path / f"g0_{i}" / "grid.nc").read_bytes() for i in range(4)]
    assert all(b == first[0] for b in first)


def test_simulating_an_unwritten_grid_leaves_no_folder_behind(examples):
    grid = bsgen.generate(str(examples / "inlet.14"), blocks=40, block_elements=32)
    a = bsgen.simulate(grid, days=0.005)
    assert grid.folder is None
    b = bsgen.simulate(grid, days=0.005)
    np.testing.assert_array_equal(a.values, b.values)


def test_a_mesh_is_simulated_as_it_was_read(examples):
    """A Mesh object runs with its own forcing and read options, also one built from arrays."""
    path = examples / "inlet.14"
    from_file = bsgen.simulate(str(path), days=0.005, kernel="general")
    m = bsgen.read_mesh(path)
    a = bsgen.Mesh.from_arrays(m.nodes, m.triangles, m.depth, geographic=False, forcing=path.with_suffix(".15"),
                               boundaries=[(b["kind"], b["nodes"]) for b in m.boundaries], name="no such file")
    for mesh in (m, a):
        run = bsgen.simulate(mesh, days=0.005, kernel="general")
        np.testing.assert_array_equal(run.values, from_file.values)
    with pytest.raises(bsgen.OptionError, match="give forcing= to read_mesh"):
        bsgen.simulate(m, days=0.005, forcing=str(path.with_suffix(".15")))


def test_simulate_and_compare_refuse_what_they_do_not_take(examples):
    with pytest.raises(TypeError, match="SimulationResult.write"):
        bsgen.simulate(str(examples / "inlet.14"), days=0.01, output="x")
    with pytest.raises(TypeError, match="stations.csv, got int"):
        bsgen.compare(42, str(examples / "inlet.14"))

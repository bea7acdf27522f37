"""bsgen.read_mesh and bsgen.Mesh: arrays with the documented shapes and dtypes, read-only views, meshes from
arrays checked as files are, bad files refused with the CLI's message."""

import warnings

import numpy as np
import pytest

import bsgen
from conftest import cli_error


def test_version_is_the_cli_version():
    from conftest import run_cli

    assert run_cli("--version").stdout.strip() == "bsgen " + bsgen.__version__


def test_arrays_have_documented_shapes_and_dtypes(archipelago):
    m = archipelago
    n, t = len(m.nodes), len(m.triangles)
    assert m.nodes.shape == (n, 2) and m.nodes.dtype == np.float64
    assert m.xy.shape == (n, 2) and m.xy.dtype == np.float64
    assert m.depth.shape == (n,) and m.depth.dtype == np.float64
    assert m.triangles.shape == (t, 3) and m.triangles.dtype == np.int32
    assert len(m) == t and t > 1000
    assert m.triangles.min() == 0 and m.triangles.max() == n - 1
    assert m.coordinates["kind"] in ("geographic", "cartesian")
    kinds = {b["kind"] for b in m.boundaries}
    assert "open_sea" in kinds and "island" in kinds
    for b in m.boundaries:
        assert b["nodes"].dtype == np.int32 and b["nodes"].max() < n


def test_views_are_read_only_and_keep_the_mesh_alive(examples):
    m = bsgen.read_mesh(str(examples / "archipelago.14"))
    depth = m.depth
    with pytest.raises(ValueError):
        depth[0] = 1.0
    expected = depth.copy()
    del m
    np.testing.assert_array_equal(depth, expected)


def test_from_arrays_gives_the_grid_of_the_file(examples, archipelago, small_grid):
    m = archipelago
    closed = [s for s in m.boundaries if s["closed"]]
    assert closed
    # Island rings with their first node repeated at the end, or as fort.14 files list them (closed by the geometry).
    for repeat in (True, False):
        b = [(s["kind"], np.append(s["nodes"], s["nodes"][0]) if s["closed"] and repeat else s["nodes"])
             for s in m.boundaries]
        a = bsgen.Mesh.from_arrays(m.nodes, m.triangles, m.depth, boundaries=b, geographic=False, name="arch")
        assert a.nodes.shape == m.nodes.shape and len(a.boundaries) == len(m.boundaries)
        assert [s["closed"] for s in a.boundaries] == [s["closed"] for s in m.boundaries]
    g = bsgen.generate(a, blocks=30, block_elements=32, ranks=2)
    np.testing.assert_array_equal(g.nodes, small_grid.nodes)
    np.testing.assert_array_equal(g.mask, small_grid.mask)


def test_from_arrays_repairs_clockwise_triangles_with_a_warning():
    nodes = np.array([[0, 0], [1000, 0], [1000, 1000], [0, 1000]], dtype=float)
    tris = np.array([[0, 2, 1], [0, 3, 2]])  # both clockwise
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        m = bsgen.Mesh.from_arrays(nodes, tris, np.full(4, 10.0))
    assert any(issubclass(x.category, bsgen.MeshWarning) for x in w)
    assert any("clockwise" in s for s in m.warnings)
    x, y = m.xy[m.triangles].transpose(2, 0, 1)
    area = (x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0]) - (x[:, 2] - x[:, 0]) * (y[:, 1] - y[:, 0])
    assert (area > 0).all()


def test_from_arrays_refuses_bad_arrays():
    nodes = np.array([[0, 0], [1000, 0], [0, 1000]], dtype=float)
    with pytest.raises(bsgen.InputError, match="triangle 0 names node 7"):
        bsgen.Mesh.from_arrays(nodes, [[0, 1, 7]], np.ones(3))
    with pytest.raises(bsgen.OptionError, match=r"depth: 2 values for 3 nodes"):
        bsgen.Mesh.from_arrays(nodes, [[0, 1, 2]], np.ones(2))
    with pytest.raises(bsgen.OptionError, match=r"nodes: expected shape \(n, 2\)"):
        bsgen.Mesh.from_arrays(np.zeros(6), [[0, 1, 2]], np.ones(3))
    with pytest.raises(bsgen.OptionError, match="list of \\(kind, nodes\\) pairs"):
        bsgen.Mesh.from_arrays(nodes, [[0, 1, 2]], np.ones(3), boundaries=np.arange(3))
    with pytest.raises(bsgen.OptionError, match="unknown kind 'coast'"):
        bsgen.Mesh.from_arrays(nodes, [[0, 1, 2]], np.ones(3), boundaries=[("coast", [0, 1])])


def test_bad_files_raise_the_cli_message(tmp_path):
    bad = tmp_path / "bad.14"
    bad.write_text("title\n2 3\n1 0 0 5\n2 1 0 5\n3 0 1 5\n1 3 1 2 3\n2 3 1 3 9\n")
    with pytest.raises(bsgen.InputError) as e:
        bsgen.read_mesh(str(bad))
    assert str(e.value) == cli_error("info", bad)
    assert str(bad) in str(e.value)
    with pytest.raises(bsgen.InputError) as e:
        bsgen.read_mesh(str(tmp_path / "missing.14"))
    assert str(e.value) == cli_error("info", tmp_path / "missing.14")


def test_load_options_are_checked_as_the_cli_checks_them(examples):
    path = str(examples / "archipelago.14")
    with pytest.raises(bsgen.OptionError) as e:
        bsgen.read_mesh(path, depth=-1)
    assert str(e.value) == cli_error("info", path, "--depth", "-1")
    with pytest.raises(bsgen.OptionError, match="open-boundary"):
        bsgen.read_mesh(path, open_boundary=["ocean"])

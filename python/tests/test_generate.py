"""bsgen.generate and bsgen.Grid: the same files as the CLI with the same options, arrays as documented, xarray
round trips, options refused with the CLI's messages."""

import filecmp
import json

import numpy as np
import pytest

import bsgen
from conftest import cli_error, run_cli

OPTIONS = dict(blocks=30, block_elements=32, ranks=2, q_hat=0.3, fit_rounds=3)
CLI_OPTIONS = ["-b", 30, "-U", 32, "-P", 2, "--q-hat", 0.3, "--fit-rounds", 3]


@pytest.fixture(scope="module")
def both(examples, tmp_path_factory):
    """The same run through the CLI and through Python, each written to its own folder."""
    d = tmp_path_factory.mktemp("generate")
    mesh = str(examples / "archipelago.14")
    run_cli("generate", mesh, *CLI_OPTIONS, "--stages", "-o", d / "cli")
    grid = bsgen.generate(mesh, **OPTIONS)
    files = grid.write(str(d / "py"), stages=True)
    return grid, files, d / "cli", d / "py"


def test_files_are_byte_identical_to_the_cli(both):
    grid, files, cli, py = both
    for name in ("grid.14", "grid.vtu", "grid.nc", "config.toml", "exastencils/archipelago.bsg"):
        assert filecmp.cmp(cli / name, py / name, shallow=False), name
    a, b = (json.loads((d / "report.json").read_text()) for d in (cli, py))
    for r in (a, b):
        r.pop("timings_s")
    assert a == b
    assert files == b["files"]
    assert grid.folder == str(py)


def test_arrays_have_documented_shapes_and_dtypes(both):
    grid = both[0]
    n, t = len(grid.nodes), len(grid.triangles)
    assert t == 30 * 32 == len(grid)
    assert (grid.blocks, grid.block_elements, grid.ranks) == (30, 32, 2)
    for name, shape, dtype in [("nodes", (n, 2), np.float64), ("triangles", (t, 3), np.int32), ("mask", (t,), np.uint8),
                               ("block", (t,), np.int32), ("rank", (t,), np.int32), ("quality", (t,), np.float64),
                               ("cfl", (t,), np.float64), ("depth", (n,), np.float64),
                               ("boundary_kind", (n,), np.uint8)]:
        a = getattr(grid, name)
        assert a.shape == shape and a.dtype == dtype, name
        assert not a.flags.writeable, name
    np.testing.assert_array_equal(grid.block, np.arange(t) // 32)
    assert set(np.unique(grid.rank)) == {0, 1}
    assert np.bincount(grid.rank[::32]).tolist() == [15, 15]
    r = grid.report
    assert r["triangles"] == t and r["active_triangles"] == int((grid.mask == 0).sum())
    assert abs(r["masked_fraction"] - grid.mask.mean()) < 1e-12
    assert grid.nodes.base is not None  # a view of the grid, not a copy
    active = grid.mask == 0
    assert grid.quality[active].min() == pytest.approx(r["quality"]["min"])


def test_to_xarray_matches_grid_nc_and_round_trips(both, tmp_path):
    xr = pytest.importorskip("xarray")
    grid, _, _, py = both
    ds = grid.to_xarray()
    with xr.open_dataset(py / "grid.nc") as f:
        xr.testing.assert_identical(ds, f.load())
    assert ds.mesh2d.attrs["cf_role"] == "mesh_topology"
    np.testing.assert_array_equal(ds.mesh2d_mask.values, grid.mask)
    np.testing.assert_array_equal(ds.mesh2d_face_nodes.values, grid.triangles)
    ds.to_netcdf(tmp_path / "rt.nc", engine="netcdf4")
    with xr.open_dataset(tmp_path / "rt.nc") as back:
        xr.testing.assert_identical(ds, back.load())


def test_bad_options_raise_the_cli_message(examples):
    mesh = str(examples / "archipelago.14")
    cases = [(dict(blocks=30, q_hat=2), ["-b", 30, "--q-hat", 2]),
             (dict(blocks=0), ["-b", 0]),
             (dict(blocks=30, balance="most"), ["-b", 30, "--balance", "most"]),
             (dict(blocks=30, blcks=4), ["-b", 30, "--blcks", 4]),
             (dict(blocks=30, block_elements=100), ["-b", 30, "-U", 100])]
    for kwargs, args in cases:
        with pytest.raises(bsgen.OptionError) as e:
            bsgen.generate(mesh, **kwargs)
        expected = cli_error("generate", mesh, *args, "-o", "never")
        assert str(e.value) == expected.replace("--blcks 4", "--blcks=4"), kwargs
    with pytest.raises(TypeError, match="option of Grid.write"):
        bsgen.generate(mesh, blocks=30, stages=True)


def test_write_refuses_a_folder_as_the_cli_does(small_grid, tmp_path):
    out = tmp_path / "out"
    small_grid.write(str(out), formats=["vtu"])
    assert sorted(p.name for p in out.iterdir()) == ["config.toml", "grid.vtu", "report.json"]
    with pytest.raises(bsgen.OptionError, match="use --force"):
        small_grid.write(str(out))
    small_grid.write(str(out), force=True, formats=["adcirc"])
    assert (out / "grid.14").exists() and not (out / "grid.vtu").exists()
    with pytest.raises(bsgen.OptionError, match="unknown format 'png'"):
        small_grid.write(str(tmp_path / "x"), formats=["png"])


def test_masks_off_keeps_every_triangle(archipelago):
    g = bsgen.generate(archipelago, blocks=12, block_elements=32, masks=False)
    assert g.mask.sum() == 0 and g.report["masked_fraction"] == 0


def test_off_flags_take_the_positive_name(archipelago, tmp_path):
    g = bsgen.generate(archipelago, blocks=12, block_elements=32, cfl_raise=False, keep_land_closed=False)
    g.write(str(tmp_path / "g"), formats=["vtu"])
    config = (tmp_path / "g" / "config.toml").read_text()
    assert "generate.no-cfl-raise=true" in config and "generate.keep-land-closed=false" in config
    with pytest.raises(TypeError, match="cfl_raise: expected True or False"):
        bsgen.generate(archipelago, blocks=12, cfl_raise="no")


def test_values_of_the_wrong_kind_are_refused(archipelago, examples, tmp_path):
    with pytest.raises(TypeError, match="blocks: expected one value"):
        bsgen.generate(archipelago, blocks=[4])
    with pytest.raises(TypeError, match="help"):
        bsgen.generate(archipelago, blocks=4, help=True)
    with pytest.raises(bsgen.OptionError, match="integer node indices"):
        bsgen.Mesh.from_arrays(archipelago.nodes, archipelago.triangles + 0.5, archipelago.depth)
    g = bsgen.generate(examples / "archipelago.14", blocks=12, block_elements=32)  # a pathlib.Path
    with pytest.raises(bsgen.OptionError, match="at least one"):
        g.write(tmp_path / "x", formats=[])
    assert "grid.vtu" in g.write(tmp_path / "y", formats=["VTU"])


def test_options_lists_what_generate_takes(archipelago):
    table = {o["name"]: o for o in bsgen.options()}
    assert table["q_hat"]["cli"] == "--q-hat" and table["q_hat"]["default"] == "0.35"
    assert table["masks"]["flag"] and table["masks"]["default"] is True and table["masks"]["cli"] == "--no-masks"
    assert "stages" not in table and "stages" in {o["name"] for o in bsgen.options("write")}
    assert {"days", "friction", "coriolis"} <= {o["name"] for o in bsgen.options("simulate")}
    # The defaults listed are values generate takes back.
    for name in ("q_hat", "masks", "cfl_raise", "keep_land_closed", "balance"):
        bsgen.generate(archipelago, blocks=6, block_elements=32, **{name: table[name]["default"]})
    with pytest.raises(bsgen.OptionError, match="none of"):
        bsgen.options("blocks")

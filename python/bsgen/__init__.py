"""bsgen: load-balancing-aware block-structured grids for ocean domains (Zint et al., IMR 2022).

Read a mesh, generate a grid of exactly N_B blocks of U triangles each, look at it with numpy, matplotlib or xarray,
write the files of ``bsgen generate`` and run the validation solver; see docs/python.md.

    >>> import bsgen
    >>> mesh = bsgen.read_mesh("archipelago.14")
    >>> grid = bsgen.generate(mesh, blocks=120, block_elements=128, ranks=4)
    >>> grid.mask.mean()              # the masked fraction
    >>> ds = grid.to_xarray()         # UGRID-1.0, the variables of grid.nc
    >>> grid.write("out")             # grid.vtu, grid.14, grid.nc, exastencils/, report.json, ...

Options take the CLI's names with '_' for '-' (``q_hat=0.35`` is ``--q-hat 0.35``), are checked by the same rules
and refused with the same messages (bsgen.OptionError). Bad files raise bsgen.InputError "file:line: problem". Runs
release the GIL, report to an optional ``progress(stage, fraction, detail)`` callable and stop on Ctrl-C.
"""

import os as _os  # json and tempfile are imported where used: `import bsgen` stays as quick as the CLI's start

from ._bsgen import (  # noqa: F401
    FeasibilityError,
    Grid,
    InputError,
    Mesh,
    MeshWarning,
    OptionError,
    OutputWarning,
    SimulationResult,
    __version__,
    compare,
    options,
    read_mesh,
)
from . import _bsgen

# Shown as bsgen.X (tracebacks, repr) rather than the compiled part's bsgen._bsgen.X.
for _name in ("FeasibilityError", "Grid", "InputError", "Mesh", "MeshWarning", "OptionError", "OutputWarning",
              "SimulationResult"):
    getattr(_bsgen, _name).__module__ = "bsgen"

__all__ = [
    "FeasibilityError", "Grid", "InputError", "Mesh", "MeshWarning", "OptionError", "OutputWarning",
    "SimulationResult", "__version__", "compare", "generate", "options", "read_mesh", "simulate",
]


class _ProgressLines:
    """progress=True: one line per stage on stderr when it ends, as the CLI prints off a terminal."""

    def __call__(self, stage, fraction, detail):
        import sys

        if fraction == 1.0:
            print(f"{stage:14s} {detail}", file=sys.stderr, flush=True)


def _progress(progress):
    return _ProgressLines() if progress is True else (None if progress is False else progress)


def generate(mesh, blocks, block_elements=128, ranks=1, masks=True, progress=None, threads=None, **advanced):
    """The whole pipeline of ``bsgen generate`` on ``mesh`` (a bsgen.Mesh, or a path read with the load options
    forcing=, geographic=, cartesian=, depth=, open_boundary=): exactly ``blocks`` blocks of ``block_elements``
    triangles on ``ranks`` ranks, masked (``masks=False``: every triangle active) and fitted to the coastline,
    measured against the input as report.json is. ``advanced`` takes every other option of ``bsgen generate --help``
    by its name with '_' (q_hat=, fit_rounds=, balance="active", component="largest", …; bsgen.options() lists
    them with their defaults and help). ``progress``: called as
    progress(stage, fraction, detail) on the calling thread; an exception from it stops the run; True prints one line
    per stage to stderr. ``threads``: OpenMP
    threads for this run (default all cores); the grid is the same for any count. Returns a bsgen.Grid."""
    return _bsgen._generate(mesh, progress=_progress(progress), blocks=blocks, block_elements=block_elements, ranks=ranks,
                            masks=masks, threads=threads, **advanced)


def _report(self):
    """report.json's measures as a dict (the same keys; Grid.write adds files, notes and coordinates)."""
    import json

    return json.loads(self._report_text)


def _to_xarray(self):
    """The grid as a UGRID-1.0 xarray.Dataset with the variables, attributes and encodings of grid.nc (made in
    memory by the same writer, read with netCDF4): masked faces included, filter with ``mesh2d_mask``."""
    import netCDF4
    import xarray

    data = self._ugrid_bytes()
    with _bsgen._netcdf_lock():  # netCDF-C is not thread-safe: one dataset at a time in this process
        nc = netCDF4.Dataset("grid.nc", mode="r", memory=data)
        try:
            return xarray.open_dataset(xarray.backends.NetCDF4DataStore(nc)).load()
        finally:
            nc.close()


Grid.report = property(_report)
Grid.to_xarray = _to_xarray


def simulate(target, days=None, forcing=None, stations=None, progress=None, threads=None, **options):
    """The validation solver of ``bsgen simulate`` on one process: ``target`` is a bsgen.Grid (run from the folder
    it was written to, else from a temporary one with its files), a bsgen.Mesh (simulated as it was read: its
    forcing and read options, also one built from arrays), or a path (a mesh file or a generate folder). ``days``
    (default the fort.15's RNDAY), ``forcing`` (a fort.15 for a path; default beside the mesh, grid.15 in a folder),
    ``stations`` (a CSV name,x,y or name,lon,lat; default the fort.15's) and the CLI's other options by name
    (interval=, friction="quadratic:0.0025", order=1, scheme="rk3", kernel="general", linear=True, coriolis=False,
    ramp_days=, cfl=, dt=, allow_no_tide=True). Returns a bsgen.SimulationResult."""
    kwargs = dict(options, days=days, forcing=forcing, stations=stations, threads=threads)
    if isinstance(target, Grid) and target.folder is None:
        import tempfile

        with tempfile.TemporaryDirectory(prefix="bsgen-") as tmp:
            path = _os.path.join(tmp, "grid")
            target._write_unrecorded(path, formats=["vtu", "adcirc", "ugrid"])
            return _bsgen._simulate(path, progress=_progress(progress), **kwargs)
    if isinstance(target, Grid):
        target = target.folder
    elif not isinstance(target, Mesh):
        target = _os.fspath(target)
    return _bsgen._simulate(target, progress=_progress(progress), **kwargs)

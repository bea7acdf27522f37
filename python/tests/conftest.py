"""Fixtures of the Python module's tests: the CLI of the same build, the built-in example domains written by it,
and grids generated once per session."""

import os
import subprocess

import pytest

import bsgen

CLI = os.environ.get("BSGEN_CLI", "bsgen")


def run_cli(*args, check=True):
    """Runs the bsgen CLI of this build; returns the CompletedProcess (text)."""
    return subprocess.run([CLI, "-q", *map(str, args)], capture_output=True, text=True, check=check)


def cli_error(*args):
    """The CLI's one-line error for a run that must fail with exit 2, without the "error: " prefix."""
    r = run_cli(*args, check=False)
    assert r.returncode == 2, r.stderr
    line = r.stderr.strip().splitlines()[-1]
    return line.split("error: ", 1)[1]


@pytest.fixture(scope="session")
def examples(tmp_path_factory):
    """The archipelago and inlet example domains (fort.14, the inlet with its fort.15)."""
    d = tmp_path_factory.mktemp("examples")
    for name in ("archipelago", "inlet"):
        run_cli("example", name, "-o", d / f"{name}.14")
    return d


@pytest.fixture(scope="session")
def archipelago(examples):
    return bsgen.read_mesh(str(examples / "archipelago.14"))


@pytest.fixture(scope="session")
def small_grid(archipelago):
    """Archipelago, 30 blocks of 32 triangles on 2 ranks."""
    return bsgen.generate(archipelago, blocks=30, block_elements=32, ranks=2)

"""The examples run: examples/python/paper.ipynb executes without error (and is
stored with its outputs cleared), and paper_sweep.py runs the study from the
command line."""

import subprocess
import sys

import nbformat
from nbclient import NotebookClient

from conftest import ROOT

EXAMPLES = ROOT / "examples" / "python"


def test_notebook_is_stored_without_outputs():
    nb = nbformat.read(EXAMPLES / "paper.ipynb", as_version=4)
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert code and all(c.outputs == [] and c.execution_count is None for c in code)


def test_notebook_executes(tmp_path):
    nb = nbformat.read(EXAMPLES / "paper.ipynb", as_version=4)
    NotebookClient(
        nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(EXAMPLES)}}
    ).execute()
    text = "".join(
        o.get("text", "") for c in nb.cells if c.cell_type == "code" for o in c.outputs
    )
    # Every run of the sweep is in the table, and the figures were drawn.
    assert text.count("r_M = ") >= 14 and "clusters, M_1..M_3" in text
    images = sum("image/png" in o.get("data", {}) for c in nb.cells for o in c.get("outputs", []))
    assert images == 3


def test_script_runs_the_study(tmp_path):
    png = tmp_path / "fig1.png"
    out = subprocess.run(
        [sys.executable, str(EXAMPLES / "paper_sweep.py"), "--n", "500", "--t-end", "0.3",
         "--plot", str(png)],
        check=True, capture_output=True, text=True,
    ).stdout
    runs = [line for line in out.splitlines() if line.startswith("r_M = ")]
    assert len(runs) == 14 and png.stat().st_size > 10_000
    # With the TC model off the most inelastic run collapses; with t_c = 1e-6 it
    # reaches the end time.
    assert "inelastic collapse" in runs[6] and "reached its time limit" in runs[13]

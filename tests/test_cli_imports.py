"""Import discipline of the start-up path (issue 22): what ``import pcaoa`` and ``pcaoa plan --no-plots`` load.

Each check runs in a new interpreter (this test process has imported everything already) and
looks at ``sys.modules`` afterwards; no timing is asserted (the CPU is measured in
``benchmarks/startup.py``).
"""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

_PLAN = r"""
import json, sys
from pcaoa.cli import main
out, presets = sys.argv[1], sys.argv[2:]
codes = [main(["plan", *([] if p == "-" else ["-s", p]), "--no-plots", "-q", "-o", f"{out}/{p}"]) for p in presets]
print(json.dumps({"codes": codes, "modules": sorted(sys.modules)}))
"""


def _modules(code: str, *args: str, tmp: Path) -> dict:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT / "src"), os.environ.get("PYTHONPATH", "")]),
               PCAOA_CACHE_DIR=str(tmp / "cache"))
    out = subprocess.run([sys.executable, "-c", code, *args], env=env, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    return json.loads(out.stdout.strip().splitlines()[-1])


def _loaded(modules: list[str], *prefixes: str) -> list[str]:
    return sorted(m for m in modules if any(m == p or m.startswith(p + ".") for p in prefixes))


def test_import_pcaoa_loads_no_scipy_and_no_plotting(tmp_path):
    doc = _modules("import json, sys, pcaoa; print(json.dumps({'modules': sorted(sys.modules)}))", tmp=tmp_path)
    assert _loaded(doc["modules"], "scipy", "matplotlib", "mpl_toolkits", "plotly", "rasterio", "pyproj") == []


def test_plan_without_plots_imports_neither_plotting_nor_scipy_optimize(tmp_path):
    presets = ["-", "dense"]  # "-": the no-argument default run (paper)
    if importlib.util.find_spec("matplotlib") is not None:
        presets.append("jacksboro")  # its DEM is matplotlib's sample data, read without importing matplotlib
    doc = _modules(_PLAN, str(tmp_path / "out"), *presets, tmp=tmp_path)
    assert doc["codes"] == [0] * len(presets)
    mods = doc["modules"]
    assert _loaded(mods, "matplotlib", "mpl_toolkits", "plotly") == []
    # scipy.optimize (0.13-0.25 s to import) only when a lift LP is not certified by its one-column optimum
    # (pcaoa.uav.safety.lift_lp); the presets' lifts are. scipy.special comes with the optimizers, not
    # needed by corridor.
    assert _loaded(mods, "scipy.optimize", "scipy.special", "scipy.interpolate", "scipy.spatial") == []
    assert _loaded(mods, "pcaoa.optimizers.compact", "pcaoa.viz", "pcaoa.uav.fleet") == []  # one vehicle, no figures


def test_single_vehicle_presets_are_not_fleet_presets():
    from pcaoa.uav.fleet.presets import fleet_preset_names
    from pcaoa.uav.presets import preset_names, real_preset_names

    assert not (set(preset_names()) | set(real_preset_names())) & set(fleet_preset_names())


@pytest.mark.parametrize("name", ["corridor", "pcaoa"])
def test_kind_of_finds_planners_and_optimizers(name):
    from pcaoa.registries import kind_of

    assert kind_of(name) == ("planner" if name == "corridor" else "optimizer")
    assert kind_of("no-such-name") is None

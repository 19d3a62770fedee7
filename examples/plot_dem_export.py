"""
A DEM scenario and an exported mission
======================================

A real mission starts from a digital elevation model. This example writes a small synthetic
GeoTIFF (a hill on a tilted plane, in WGS 84 degrees) so that it needs no download, plans across
it between two geographic points, and exports the plan as a QGroundControl mission whose every
leg is checked against the terrain. Needs ``pip install "pcaoa[geo]"``.
"""

import json
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import rasterio
from rasterio.transform import from_origin

from pcaoa.uav import scenario_from_dict
from pcaoa.uav.export import export_files
from pcaoa.uav.planner import plan

work = Path(tempfile.mkdtemp())
lon = np.linspace(7.0, 7.2, 241)
lat = np.linspace(46.2, 46.0, 241)                     # north-up: first row is the north edge
LON, LAT = np.meshgrid(lon, lat)
heights = 600 + 300 * (LON - 7.0) + 800 * np.exp(-(((LON - 7.1) / 0.03) ** 2) - ((LAT - 46.1) / 0.025) ** 2)
tif = work / "hill.tif"
cell = 0.2 / 240                                        # degrees between samples
transform = from_origin(7.0 - cell / 2, 46.2 + cell / 2, cell, cell)   # pixel edges, half a cell out
with rasterio.open(tif, "w", driver="GTiff", height=241, width=241, count=1, dtype="float32",
                   crs="EPSG:4326", transform=transform) as ds:
    ds.write(heights.astype("float32"), 1)

doc = {"version": 1, "name": "synthetic hill", "terrain": {"kind": "dem", "path": str(tif), "resolution": 100.0},
       "bbox": [7.02, 46.02, 7.18, 46.18], "clearance": 30.0, "z_margin": 150.0,
       "start": {"lat": 46.05, "lon": 7.04, "alt_agl": 60.0}, "goal": {"lat": 46.15, "lon": 7.16, "alt_agl": 60.0}}
scenario = scenario_from_dict(doc)
p = plan(scenario, seed=1)
print(p.summary())

files = export_files(p.to_dict(), work, ["qgc-plan", "wpl"], stem="hill")
mission = json.loads(files[0].read_text())
print(f"{files[0].name}: {len(mission['mission']['items'])} mission items")

s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p.path, axis=0), axis=1))])
ground = scenario.terrain.height(p.path[:, 0], p.path[:, 1])
fig, ax = plt.subplots(figsize=(7, 3.5))
ax.fill_between(s, ground.min() - 50, ground, color="tan", label="terrain")
ax.plot(s, ground + scenario.clearance, "k:", label="terrain + clearance")
ax.plot(s, p.path[:, 2], "b-", label="planned altitude")
ax.set_xlabel("distance along the path (m)")
ax.set_ylabel("altitude (m, UTM frame)")
ax.legend()
fig.tight_layout()

"""World model: the ground under the UAV (SPEC §9.1, §9.6, §9.7, §9.10).

* :mod:`.terrain`: the terrain protocol and the analytic terrain of the paper (Eq. 1-2);
* :mod:`.dem`: gridded DEM terrains, coarsened with proof envelopes;
* :mod:`.raster`: reading DEM rasters (GeoTIFF tiles, SRTM ``.hgt``) as one grid;
* :mod:`.voids`: what filled DEM voids mean for a plan;
* :mod:`.geo`: georeference, the local metric frame and longitude / latitude;
* :mod:`.sample_dem`: the real DEM that ships with matplotlib (the ``jacksboro`` preset);
* :mod:`.slopes`: local slope (Lipschitz) bounds of a terrain, for the proof.

This room imports nothing of :mod:`pcaoa.uav` outside itself but the leaf cache helper
(tests/test_source_layout.py).
"""

"""fields.xdmf matches run.h5: runs a scene with [observe.fields] and frames,
then checks that every frame of the index is a BX x 1 x BZ structured grid
whose DataItems name datasets of run.h5 with their dimensions, and that the
grid's nodes are the fields' own column centres x and node heights z (as
run.h5's frames/NNNNNN/fields/x and z give them), in the plane y = W/2,
z fastest as the fields are stored.
Usage: read_fields_xdmf.py HEAPFLOW SCENE OUTDIR"""
import subprocess
import sys
import tomllib
import xml.etree.ElementTree as ET

import h5py
import numpy as np

heapflow, scene, out = sys.argv[1:4]
subprocess.run([heapflow, "run", scene, "--quiet", "--threads", "1", "--out", out], check=True)
grids = ET.parse(f"{out}/fields.xdmf").getroot().find("Domain/Grid").findall("Grid")
with h5py.File(f"{out}/run.h5", "r") as h5:
    width = tomllib.loads(h5["scene/text"][()].decode())["channel"]["width"]  # W [m], as run
    frames = sorted(h5["frames"].keys())
    assert len(grids) == len(frames) >= 2, (len(grids), len(frames))
    for grid, name in zip(grids, frames):
        f = h5["frames"][name]["fields"]
        bx, bz = f["x"].shape[0], f["z"].shape[0]
        assert grid.find("Topology").get("Dimensions") == f"{bx} 1 {bz}"
        assert float(grid.find("Time").get("Value")) == h5["frames"][name].attrs["time"]
        for item in grid.iter("DataItem"):
            path = item.text.split(":", 1)[1]
            dims = tuple(int(d) for d in item.get("Dimensions").split())
            assert h5[path].shape == dims, (path, h5[path].shape, dims)
        points = h5["fields_grid/points"][()].reshape(bx, bz, 3)
        assert np.array_equal(points[:, 0, 0], f["x"][()]) and np.array_equal(points[0, :, 2], f["z"][()])
        assert np.all(points[:, :, 1] == points[0, 0, 1])
assert points[0, 0, 1] == 0.5 * width, (points[0, 0, 1], width)
print(f"fields.xdmf: {len(grids)} frames of {bx} x 1 x {bz} nodes, matching run.h5, at y = W/2")

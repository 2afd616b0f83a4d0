"""run.xdmf is readable with meshio (Debian's python3-meshio), frame by frame:
runs a short channel scene with frames, reads every frame through meshio's
XDMF time-series reader and checks each value against run.h5 (read with
h5py) and the last frame against the run's final state: the SHA-256 over
(id, position, velocity, angular velocity) by id, as summary.json's
state_sha256 was computed from the simulation's own arrays.
Usage: read_run_meshio.py HEAPFLOW SCENE OUTDIR"""
import hashlib
import json
import subprocess
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np
from meshio.xdmf import TimeSeriesReader

heapflow, scene, out = sys.argv[1:4]
subprocess.run([heapflow, "run", scene, "--quiet", "--threads", "1", "--out", out,
                "--set", "output.frames_every_s=0.02"], check=True)
summary = json.load(open(f"{out}/summary.json"))
xdmf = f"{out}/run.xdmf"
root = ET.parse(xdmf).getroot()
assert root.get("Version") == "3.0", root.get("Version")
grids = root.find("Domain/Grid").findall("Grid")

with h5py.File(f"{out}/run.h5", "r") as h5, TimeSeriesReader(xdmf) as reader:
    names = sorted(h5["frames"].keys())
    assert reader.num_steps == len(names) == len(grids) >= 3, (reader.num_steps, len(names))
    points, cells = reader.read_points_cells()
    first = h5["frames"][names[0]]
    assert np.array_equal(points, first["position"][()])
    assert len(cells) == 1 and cells[0].type == "vertex" and len(cells[0]) == len(points)
    arrays = ["position", "velocity", "angular_velocity", "speed", "radius", "state", "id"]
    for k, name in enumerate(names):
        frame = h5["frames"][name]
        t, point_data, _ = reader.read_data(k)
        assert t == frame.attrs["time"], (k, t, frame.attrs["time"])
        n = frame["radius"].shape[0]
        for a in arrays:
            assert np.array_equal(point_data[a], frame[a][()]), (k, a)
            assert point_data[a].shape[0] == n, (k, a, point_data[a].shape)
        # This frame's own topology: n one-node elements 0 .. n-1.
        topo = grids[k].find("Topology")
        assert int(topo.get("NumberOfElements")) == n and topo.get("NodesPerElement") == "1"
        vertex = reader._read_data_item(topo.find("DataItem"))  # meshio's own HDF path
        assert np.array_equal(vertex, np.arange(n)), k

    last = reader.read_data(len(names) - 1)[1]
order = np.argsort(last["id"], kind="stable")
h = hashlib.sha256()
for i in order:
    h.update(np.int64(last["id"][i]).tobytes())
    h.update(np.concatenate([last["position"][i], last["velocity"][i],
                             last["angular_velocity"][i]]).astype("<f8").tobytes())
assert h.hexdigest() == summary["state_sha256"], (h.hexdigest(), summary["state_sha256"])
assert abs(t - summary["simulated_time_s"]) < 1e-12, (t, summary["simulated_time_s"])
print(f"meshio read {len(names)} frames of run.xdmf, {len(last['id'])} grains in the last, "
      f"equal to run.h5 and to the final state's SHA-256 {summary['state_sha256'][:8]}")

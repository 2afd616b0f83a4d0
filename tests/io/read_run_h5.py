"""run.h5 is readable with h5py (Debian's python3-h5py): runs a short channel
scene with frames and checks the layout of docs/data-format.md.
Usage: read_run_h5.py HEAPFLOW SCENE OUTDIR"""
import json
import subprocess
import sys

import h5py

heapflow, scene, out = sys.argv[1:4]
subprocess.run([heapflow, "run", scene, "--quiet", "--threads", "1", "--out", out,
                "--set", "output.frames_every_s=0.02"], check=True)
summary = json.load(open(f"{out}/summary.json"))
with h5py.File(f"{out}/run.h5", "r") as f:
    text = f["scene/text"][()].decode()
    assert "[hopper]" in text, "scene text missing"
    json.loads(f["scene/resolved"][()].decode())
    frames = sorted(f["frames"].keys())
    assert frames[0] == "000000" and len(frames) >= 3, frames
    last = f["frames"][frames[-1]]
    n = summary["particles"]
    assert last["position"].shape == (n, 3), last["position"].shape
    assert last["velocity"].shape == (n, 3) and last["radius"].shape == (n,)
    assert last["id"].dtype.kind == "i" and last["state"].dtype.kind == "u"
    assert abs(last.attrs["time"] - summary["simulated_time_s"]) < 1e-12
    area = f["series/heap_area_m2"]
    assert area["t"].shape == area["value"].shape and area["t"].shape[0] >= 5
    h = f["spacetime/h"]
    assert h["h"].shape == (h["t"].shape[0], h["x"].shape[0]), h["h"].shape
print(f"h5py read {len(frames)} frames, the last of {n} particles, and the series")

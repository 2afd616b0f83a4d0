"""A report opens in a browser: makes report.html (demo: `heapflow demo` on a
small scene; reproduce: `heapflow reproduce --report-only` on a copy of the
committed full-study results), copies the page alone to another folder (it
must not need its neighbours), opens it in headless Chromium (Debian's
chromium), and checks that every image decoded (the page's own count, read
from the DOM after load), that the tables are there, and that a screenshot is
not blank. The screenshot is left at OUT/report.png.
Usage: report_in_chromium.py HEAPFLOW demo SCENE OUT
       report_in_chromium.py HEAPFLOW reproduce RESULTS OUT"""
import re
import shutil
import subprocess
import sys
from pathlib import Path

from PIL import Image

heapflow, mode, source, out = sys.argv[1], sys.argv[2], sys.argv[3], Path(sys.argv[4])
shutil.rmtree(out, ignore_errors=True)
out.mkdir(parents=True)
if mode == "demo":
    subprocess.run([heapflow, "demo", "--scene", source, "--out", str(out / "run"),
                    "--threads", "1", "--no-movie"], check=True, stdout=subprocess.DEVNULL)
    made, min_figures, needed = out / "run" / "report.html", 2, ["tau (growth time)", "phi_inf"]
else:
    shutil.copytree(source, out / "results")
    subprocess.run([heapflow, "reproduce", "--report-only", "--out", str(out / "run"),
                    "--results", str(out / "results")], check=True, stdout=subprocess.DEVNULL)
    made, min_figures, needed = out / "run" / "report.html", 3, ["Verdicts", "w10_q225"]

alone = out / "alone"
alone.mkdir()
page = alone / "report.html"
shutil.copy(made, page)
shutil.rmtree(out / "run")  # nothing the page links to is left

browser = ["chromium", "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
           "--hide-scrollbars", "--virtual-time-budget=10000"]
dom = subprocess.run(browser + ["--dump-dom", page.as_uri()], check=True, capture_output=True,
                     text=True, timeout=120).stdout
m = re.search(r'data-figures="(\d+)/(\d+)"', dom)
assert m, "the page's load script did not run (no data-figures on <body>)"
shown, total = int(m.group(1)), int(m.group(2))
assert total >= min_figures and shown == total, f"{shown} of {total} figures shown"
for text in needed:
    assert text in dom, f"'{text}' not in the page"
assert "&plusmn;" in open(page).read() or "+-" in dom, "no error bars in the tables"

shot = out / "report.png"
subprocess.run(browser + ["--window-size=1280,2400", f"--screenshot={shot}", page.as_uri()],
               check=True, capture_output=True, timeout=120)
img = Image.open(shot).convert("L")
pixels = list(img.getdata())
dark = sum(p < 200 for p in pixels) / len(pixels)
levels = len(set(pixels))
assert dark > 0.02 and levels > 50, f"screenshot looks blank: {dark:.3%} dark, {levels} levels"
print(f"{mode} report: {shown} of {total} figures shown in Chromium, {dark:.1%} of the "
      f"screenshot dark, {levels} grey levels; screenshot {shot}")

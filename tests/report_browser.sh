#!/usr/bin/env bash
# report_browser.sh GAINTUNE SUITE WORKDIR: `gaintune report` as a person sees it. Runs a small
# suite, writes the report, opens report.html in headless Chromium and checks from the rendered
# DOM that every image decoded (naturalWidth > 0), that the numbers of figures and tables match
# the suite, and that the p-values shown equal those of report.json.
set -u
g=$1 suite=$2 work=$3
fail() { echo "FAIL: $*"; exit 1; }
command -v chromium > /dev/null || fail "chromium is not installed (scripts/setup installs it)"
rm -rf "$work" && mkdir -p "$work" || exit 1
"$g" run "$suite" --out "$work/suite" --threads 2 --quiet > /dev/null || fail "suite run"
"$g" report "$work/suite" --ioh "$work/ioh" --quiet > "$work/report.txt" || fail "report: $(cat "$work/report.txt")"
html="$work/suite/report/report.html"
[ -s "$html" ] || fail "no report.html"
timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --virtual-time-budget=10000 --window-size=1400,1000 \
  --dump-dom "file://$html" > "$work/dom.html" 2> "$work/chromium.log" || fail "chromium: $(tail -3 "$work/chromium.log")"
/usr/bin/python3 - "$work/dom.html" "$work/suite/report/report.json" "$work/ioh" <<'PY' || exit 1
import json, os, sys
from html.parser import HTMLParser

class Dom(HTMLParser):
    def __init__(self):
        super().__init__()
        self.body, self.imgs, self.tables, self.pvalues = {}, 0, 0, []
    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "body": self.body = a
        elif tag == "img": self.imgs += 1
        elif tag == "table" and "data" in a.get("class", ""): self.tables += 1
        elif tag == "td" and a.get("class") == "pvalue": self.pvalues.append(a.get("data-value", ""))

dom = Dom()
dom.feed(open(sys.argv[1]).read())
report = json.load(open(sys.argv[2]))
def fail(msg):
    print("FAIL:", msg); sys.exit(1)
problems = report["problems"]
# Closed-loop problems add their own figures (the figure list the report wrote) and two tables.
import os
closed = [i for i, p in enumerate(problems) if "closed_loop" in p["optimizers"][0]["best_run"]]
own = sum(len(json.load(open(os.path.join(os.path.dirname(sys.argv[2]), f"closed_loop_p{i}", "figures.json")))["figures"])
          for i in closed)
cd = 1 if "cd" in report["ranking"] else 0
figures = 3 * len(problems) + own + cd
tables = 4 * len(problems) + 2 * len(closed) + (1 if "mean_ranks" in report["ranking"] else 0)
total, loaded = dom.body.get("data-images-total"), dom.body.get("data-images-loaded")
if total is None: fail("the page's load script did not run (no data-images-total)")
if int(total) != figures or dom.imgs != figures: fail(f"{dom.imgs} images ({total} counted), expected {figures}")
if int(loaded) != figures: fail(f"only {loaded} of {figures} images decoded")
if dom.tables != tables: fail(f"{dom.tables} tables, expected {tables}")
# Long spec lines wrap: a 1400-pixel-wide window never scrolls sideways.
scroll, client = dom.body.get("data-scroll-width"), dom.body.get("data-client-width")
if scroll is None or client is None: fail("the page's load script did not measure its width")
if int(scroll) > int(client): fail(f"the page scrolls sideways in a 1400-pixel window: {scroll} px wide, {client} px shown")
expected = [pr["p_holm"] for p in problems for pr in p["pairwise"]]
shown = [float(v) for v in dom.pvalues]
if shown != expected: fail(f"p-values shown {shown[:5]}... differ from report.json {expected[:5]}...")
infos = [f for d, _, fs in os.walk(sys.argv[3]) for f in fs if f.endswith(".info")]
dats = [f for d, _, fs in os.walk(sys.argv[3]) for f in fs if f.endswith(".dat")]
if not infos or len(infos) != len(dats): fail(f"IOH export: {len(infos)} .info, {len(dats)} .dat files")
print(f"ok: {figures} images all decoded, width {scroll} of {client} px, {tables} tables, {len(shown)} Holm p-values equal report.json; "
      f"IOH export {len(infos)} .info + .dat")
PY

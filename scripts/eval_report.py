#!/usr/bin/python3
"""eval_report.py - the report of scripts/eval.sh (make eval): seed figures
6.2 and 6.3 from lrv-replay --json runs on the held-out worlds.

usage: scripts/eval_report.py OUT [--frames N] [--facts TEXT]
       scripts/eval_report.py --check-deps

Reads OUT/runs/*.json (named <biome>-<label>.json, online learning, and
<biome>-<label>-fixed.json, --fixed-w0) and, when present, OUT/manifest.tsv
(the runs eval.sh meant to make: name, biome, seed, label, features, mode;
runs in it without a JSON are reported as failed) and OUT/runs/*.status
(exit status and seconds of each run).  Writes OUT/eval.md, OUT/headline.txt
and the plots OUT/fig-6.2-error-by-world.png, OUT/fig-error-by-band.png,
OUT/fig-6.3-per-frame.png, OUT/fig-6.3-scatter.png.

Every error is lrv-replay's binarised error (its JSON "definitions"); the
figures pooled over worlds or bands are pixel-weighted (sum of error x pixels
over sum of pixels).  Nothing here is fitted or tuned: the report only counts.
"""
import glob
import json
import os
import sys

BIOMES = ["meadow", "forest", "scrub", "park", "hills"]
SEEDS = {"meadow": 9001, "forest": 9002, "scrub": 9003, "park": 9004, "hills": 9005}
BANDS = ["0-12", "12-30", "30-60", "60-100", "100+"]
NAMES = {"rbf": "RBF", "cnn": "supervised convnet", "conv": "supervised convnet", "ae": "auto-encoder",
         "ae-ft": "auto-encoder, fine-tuned", "drlim": "DrLIM", "drlim-ft": "DrLIM, fine-tuned"}
# Seed figure 6.2 / section 6.1.1, average error over its 160 hand-labelled frames.
THESIS = {("rbf", "online"): 19.37, ("cnn", "online"): 12.36, ("ae", "online"): 9.55, ("ae-ft", "online"): 8.46,
          ("drlim", "online"): 8.99, ("drlim-ft", "online"): 7.86, ("drlim-ft", "fixed"): 12.64}
GOAL = 7.86
FPS = 2.0   # lrv-sim's 512x384 frames


def check_deps():
    missing = []
    try:
        import numpy  # noqa: F401
    except ImportError:
        missing.append("numpy (Debian package python3-numpy)")
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        missing.append("matplotlib (Debian package python3-matplotlib: apt-get install python3-matplotlib)")
    if missing:
        sys.stderr.write("eval_report.py: /usr/bin/python3 has no " + "; no ".join(missing) + "\n")
        return 1
    return 0


def pct(x, nd=2):
    return "-" if x is None else f"{100 * x:.{nd}f}%"


def num(n):
    return "-" if n is None else f"{n:,}"


def pool(pairs):
    """(error, pixels) pairs -> (pixel-weighted error or None, pixels)."""
    s = px = 0
    for e, p in pairs:
        if e is None or not p:
            continue
        s += e * p
        px += p
    return (s / px if px else None), px


def conf_of(j, prefix=""):
    """(overall, by band) confusion counts of lrv-replay's JSON for a prefix, None when absent (older JSON)."""
    if prefix + "confusion" not in j:
        return None
    return j[prefix + "confusion"], j[prefix + "confusion_by_band"]


def balanced(c):
    """(balanced error, lethal recall, lethal precision) of confusion counts, None entries when undefined."""
    if c is None:
        return None, None, None
    pos, neg, called = c["tp"] + c["fn"], c["fp"] + c["tn"], c["tp"] + c["fp"]
    rates = [r for r in ((c["fn"] / pos) if pos else None, (c["fp"] / neg) if neg else None) if r is not None]
    be = sum(rates) / len(rates) if rates else None
    return be, (c["tp"] / pos if pos else None), (c["tp"] / called if called else None)


def label_name(label, feat):
    n = NAMES.get(label, label)
    return n if label == feat or NAMES.get(feat) == n else f"{n} (--features {feat})"


class Row:
    """One line of the tables: per biome the (error, pixels, frame-eyes) and by band (error, pixels)."""

    def __init__(self, key, title):
        self.key, self.title = key, title
        self.world = {}    # biome -> (error, pixels, frame-eyes)
        self.band = {}     # biome -> {band: (error, pixels)}
        self.gt = {}       # biome -> ground-truth pixels (for coverage)
        self.conf = {}     # biome -> (overall {tp, fn, fp, tn}, {band: {tp, fn, fp, tn}}) when the JSON has them

    def add(self, b, err, px, frames, bands, gt=None, conf=None):
        self.world[b] = (err, px, frames)
        self.band[b] = bands
        if gt is not None:
            self.gt[b] = gt
        if conf is not None:
            self.conf[b] = conf

    def confusion(self, band=None, biome=None):
        """Pooled confusion counts (over worlds, or one world), None without them."""
        bs = [biome] if biome else list(self.conf)
        if not bs or any(b not in self.conf for b in bs):
            return None
        tot = dict(tp=0, fn=0, fp=0, tn=0)
        for b in bs:
            c = self.conf[b][0] if band is None else self.conf[b][1][band]
            for k in tot:
                tot[k] += c[k]
        return tot

    def complete(self):
        return all(b in self.world for b in BIOMES)

    def overall(self):
        e, px = pool((v[0], v[1]) for v in self.world.values())
        return e, px, sum(v[2] for v in self.world.values())

    def by_band(self, band):
        return pool(self.band[b][band] for b in self.band)


def load(out):
    manifest = []
    mpath = os.path.join(out, "manifest.tsv")
    if os.path.exists(mpath):
        for line in open(mpath):
            f = line.rstrip("\n").split("\t")
            if len(f) == 6:
                manifest.append(dict(name=f[0], biome=f[1], seed=int(f[2]), label=f[3], feat=f[4], mode=f[5]))
    runs = {}
    for path in sorted(glob.glob(os.path.join(out, "runs", "*.json"))):
        name = os.path.basename(path)[:-5]
        j = json.load(open(path))
        biome, _, rest = name.partition("-")
        mode = "fixed" if rest.endswith("-fixed") else "online"
        label = rest[:-6] if mode == "fixed" else rest
        if biome not in BIOMES or not label:
            sys.stderr.write(f"eval_report.py: {path}: not <biome>-<label>[-fixed].json, skipped\n")
            continue
        if bool(j.get("fixed_w0")) != (mode == "fixed"):
            sys.exit(f"eval_report.py: {path}: fixed_w0 is {j.get('fixed_w0')} but the name says {mode}")
        st = os.path.join(out, "runs", name + ".status")
        secs = None
        if os.path.exists(st):
            f = open(st).read().split()
            secs = float(f[1]) if len(f) > 1 and f[1] != "?" else None
        runs[name] = dict(name=name, biome=biome, label=label, mode=mode, feat=j.get("features", label), j=j,
                          secs=secs)
    if not manifest:   # no manifest: what is there, in the seed's order
        order = ["rbf", "cnn", "conv", "ae", "ae-ft", "drlim", "drlim-ft"]
        for r in sorted(runs.values(), key=lambda r: (order.index(r["label"]) if r["label"] in order else len(order),
                                                      r["label"], r["mode"], BIOMES.index(r["biome"]))):
            manifest.append(dict(name=r["name"], biome=r["biome"], seed=SEEDS[r["biome"]], label=r["label"],
                                 feat=r["feat"], mode=r["mode"]))
    for m in manifest:
        if m["name"] in runs:
            runs[m["name"]]["feat_asked"] = m["feat"]
    return manifest, runs


def main(argv):
    if argv[1:] == ["--check-deps"]:
        return check_deps()
    if len(argv) < 2 or argv[1].startswith("-"):
        sys.stderr.write(__doc__)
        return 2
    out = argv[1]
    frames_opt, facts = None, ""
    k = 2
    while k < len(argv):
        if argv[k] == "--frames" and k + 1 < len(argv):
            frames_opt, k = int(argv[k + 1]), k + 2
        elif argv[k] == "--facts" and k + 1 < len(argv):
            facts, k = argv[k + 1], k + 2
        else:
            sys.exit(f"eval_report.py: unknown argument {argv[k]}")
    if check_deps():
        return 1
    import numpy as np
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    manifest, runs = load(out)
    if not runs:
        sys.exit(f"eval_report.py: no runs in {out}/runs/*.json")
    warnings = []
    failed = [m["name"] for m in manifest if m["name"] not in runs]

    # The rows, in manifest order: online extractors, then the fixed ones.
    keys = []
    for m in manifest:
        key = (m["label"], m["mode"])
        if key not in keys:
            keys.append(key)
    keys.sort(key=lambda km: km[1] == "fixed")
    feat_of = {(m["label"], m["mode"]): m["feat"] for m in manifest}
    rows = {}
    for key in keys:
        label, mode = key
        title = label_name(label, feat_of[key]) + (", fixed W0 (no online learning)" if mode == "fixed" else "")
        rows[key] = Row(key, title)
    by_biome = {b: [] for b in BIOMES}   # runs per biome, manifest order
    for m in manifest:
        r = runs.get(m["name"])
        if r is None:
            continue
        j = r["j"]
        rows[(m["label"], m["mode"])].add(
            r["biome"], j["error_overall"], j["pixels"], j["frames_gt"],
            {bd: (j["error_by_band"][bd], j["pixels_by_band"][bd]) for bd in BANDS}, j["gt_pixels"], conf_of(j))
        by_biome[r["biome"]].append(r)
        if j.get("series_dropped"):
            warnings.append(f"{r['name']}: lrv-replay dropped {j['series_dropped']} per-frame entries: the per-frame "
                            f"plots and the bootstrap miss them")
        if r.get("feat_asked") and r["feat_asked"] != r["feat"] and not (r["feat_asked"] == "conv" and r["feat"] == "cnn"):
            warnings.append(f"{r['name']}: asked for --features {r['feat_asked']}, the JSON says {r['feat']}")

    # Rows that do not depend on the features: the stereo labels and two references on the
    # classifier's pixels.  Taken from the first run of each world; every other run must agree.
    stereo = Row(("stereo", "labels"), "stereo labels (the training labels, on their own pixels)")
    floor = Row(("floor", "ref"), "reference: each window its pixels' ground-truth majority (the painting's floor)")
    alltrav = Row(("alltrav", "ref"), "reference: every covered pixel called traversable")

    def stereo_sig(j):
        return (j["stereo_label_error"], j["stereo_label_pixels"], j["frames_supervised"],
                tuple(j["stereo_label_error_by_band"][b] for b in BANDS),
                tuple(j["stereo_label_pixels_by_band"][b] for b in BANDS))

    def ref_sig(j):
        return (j["pixels"], j["error_floor"], j["error_all_traversable"],
                tuple(j["pixels_by_band"][b] for b in BANDS))

    ref_run = {}
    for b in BIOMES:
        rs = by_biome[b]
        if not rs:
            continue
        j0 = rs[0]["j"]
        ref_run[b] = rs[0]["name"]
        stereo.add(b, j0["stereo_label_error"], j0["stereo_label_pixels"], j0["frames_supervised"],
                   {bd: (j0["stereo_label_error_by_band"][bd], j0["stereo_label_pixels_by_band"][bd]) for bd in BANDS},
                   j0["gt_pixels"], conf_of(j0, "stereo_label_"))
        floor.add(b, j0["error_floor"], j0["pixels"], j0["frames_gt"],
                  {bd: (j0["error_floor_by_band"][bd], j0["pixels_by_band"][bd]) for bd in BANDS}, j0["gt_pixels"],
                  conf_of(j0, "floor_"))
        alltrav.add(b, j0["error_all_traversable"], j0["pixels"], j0["frames_gt"],
                    {bd: (j0["error_all_traversable_by_band"][bd], j0["pixels_by_band"][bd]) for bd in BANDS},
                    j0["gt_pixels"], conf_of(j0, "all_traversable_"))
        for r in rs[1:]:
            if stereo_sig(r["j"]) != stereo_sig(j0):
                warnings.append(f"{b}: the stereo labels of {r['name']} differ from {rs[0]['name']}'s "
                                f"({pct(r['j']['stereo_label_error'])} of {num(r['j']['stereo_label_pixels'])} px vs "
                                f"{pct(j0['stereo_label_error'])} of {num(j0['stereo_label_pixels'])} px); "
                                f"the table shows {rs[0]['name']}'s")
            if ref_sig(r["j"]) != ref_sig(j0):
                warnings.append(f"{b}: the classifier's pixels or references of {r['name']} differ from "
                                f"{rs[0]['name']}'s; the reference rows show {rs[0]['name']}'s")
    for w in warnings:
        sys.stderr.write(f"eval_report.py: warning: {w}\n")

    # The classifier on exactly the stereo labels' pixels (fig 6.3 on equal terms).
    there = {}
    for key in keys:
        row = Row(key, rows[key].title)
        for b in BIOMES:
            m = next((mm for mm in manifest if (mm["label"], mm["mode"]) == key and mm["biome"] == b), None)
            r = runs.get(m["name"]) if m else None
            if r is None:
                continue
            j = r["j"]
            row.add(b, j["classifier_error_on_label_pixels"], j["stereo_label_pixels"], j["frames_supervised"],
                    {bd: (j["classifier_error_on_label_pixels_by_band"][bd], j["stereo_label_pixels_by_band"][bd])
                     for bd in BANDS})
        there[key] = row

    online = [k for k in keys if k[1] == "online" and rows[k].complete()]
    ranked = sorted(online, key=lambda k: rows[k].overall()[0])
    best = ranked[0] if ranked else None

    def run_of(key, b):
        m = next((mm for mm in manifest if (mm["label"], mm["mode"]) == key and mm["biome"] == b), None)
        return runs.get(m["name"]) if m else None

    def frames_arrays(key, b):
        r = run_of(key, b)
        pf = r["j"]["per_frame"] if r else []
        t = np.array([e["frame"] / FPS for e in pf], dtype=float)
        err = np.array([np.nan if e.get("error") is None else e["error"] for e in pf], dtype=float)
        px = np.array([e.get("pixels") or 0 for e in pf], dtype=float)
        lerr = np.array([np.nan if e.get("stereo_label_error") is None else e["stereo_label_error"] for e in pf],
                        dtype=float)
        lpx = np.array([e.get("stereo_label_pixels") or 0 for e in pf], dtype=float)
        px[np.isnan(err)] = 0
        lpx[np.isnan(lerr)] = 0
        return t, err, px, lerr, lpx

    def frames_there(key, b):
        """Per frame, the classifier on the labels' pixels (None when lrv-replay does not write it)."""
        r = run_of(key, b)
        pf = r["j"]["per_frame"] if r else []
        if not pf or "classifier_error_on_label_pixels" not in pf[0]:
            return None
        return np.array([np.nan if e.get("classifier_error_on_label_pixels") is None
                         else e["classifier_error_on_label_pixels"] for e in pf], dtype=float)

    # Paired comparison of two extractors: block bootstrap over frames within each world.
    def paired(ka, kb, n_boot=4000, block=5):
        rng = np.random.default_rng(6)
        num_a = np.zeros(n_boot)
        den_a = np.zeros(n_boot)
        num_b = np.zeros(n_boot)
        den_b = np.zeros(n_boot)
        for b in BIOMES:
            _, ea, pa, _, _ = frames_arrays(ka, b)
            _, eb, pb, _, _ = frames_arrays(kb, b)
            if len(ea) != len(eb) or len(ea) == 0:
                return None
            wa, wb = np.nan_to_num(ea) * pa, np.nan_to_num(eb) * pb
            n = len(ea)
            L = min(block, n)
            nb = -(-n // L)
            starts = rng.integers(0, n - L + 1, size=(n_boot, nb))
            idx = (starts[:, :, None] + np.arange(L)).reshape(n_boot, -1)[:, :n]
            num_a += wa[idx].sum(1)
            den_a += pa[idx].sum(1)
            num_b += wb[idx].sum(1)
            den_b += pb[idx].sum(1)
        d = 100 * (num_a / den_a - num_b / den_b)
        return np.percentile(d, 2.5), np.percentile(d, 97.5)

    # ---- eval.md ----
    any_run = next(iter(runs.values()))["j"]
    frames = frames_opt or (max(r["j"]["frames"] for r in runs.values()) // 2)
    defs = any_run.get("definitions", {})
    run_facts = (f"held-out seeds 9001-9005, default course, {frames} frames at 2 Hz x 2 eyes per world, "
                 f"{any_run.get('eye', 'both')} eyes, 512x384")
    L = ["# Feature extractors vs simulator ground truth on held-out worlds (seed figures 6.2, 6.3)", "",
         f"Protocol of seed section 6.1 with the simulator's pixel-exact classes in place of hand labels: "
         f"{run_facts}; every trained weight was fitted on worlds with seeds < 9000 and nothing was tuned on these. "
         f"For each extractor lrv-replay runs the long-range slow loop with online learning from its own default "
         f"weights W0 (lrv-replay's SGD rate {any_run.get('sgd_lr')}, decay {any_run.get('sgd_decay')}); the fixed-W0 "
         f"row keeps W0 (no online learning). `scripts/eval.sh` regenerates this"
         + (f" ({facts})." if facts else "."), "",
         "The seed's figure 6.2 scores 160 hand-labelled frames of 25 real logs in 7 groups; here every frame of "
         "each log has ground truth, so the figures below pool far more pixels, on simulated worlds: compare the "
         "ranking and the gaps with the seed's, not the levels.", ""]
    if failed:
        L += [f"**{len(failed)} run(s) failed and are missing from every figure below: {', '.join(failed)} "
              f"(OUT/runs/<name>.err).**", ""]
    for w in warnings:
        L += [f"**Warning: {w}.**", ""]
    # headline
    head = []
    if best:
        e, px, fe = rows[best].overall()
        head.append(f"Best extractor (lowest overall error with online learning): **{rows[best].title}** "
                    f"(`{best[0]}`), {pct(e)} over the five worlds ({num(fe)} frame-eyes, {num(px)} pixels); "
                    f"the seed's best, DrLIM fine-tuned, has {GOAL:.2f}% (goal {'met' if 100 * e <= GOAL else 'not met'}"
                    f", {100 * e - GOAL:+.2f} points).")
        be, rec, prec = balanced(rows[best].confusion())
        if be is not None:
            head.append(f"Its balanced error is {pct(be)} (goal at most 15%), lethal recall {pct(rec)}, "
                        f"precision {pct(prec)}.")
        if len(ranked) > 1:
            head.append("Ranking: " + ", ".join(f"`{k[0]}` {pct(rows[k].overall()[0])}" for k in ranked) + ".")
        incomplete = [k[0] for k in keys if k[1] == "online" and not rows[k].complete()]
        if incomplete:
            head.append(f"Not ranked (a world is missing): {', '.join(incomplete)}.")
    else:
        head.append("No extractor has all five worlds: no ranking.")
    # the questions of issue 6: do the unsupervised / weakly supervised features beat cnn and rbf?
    cmp_lines = []
    for cand in ["ae", "ae-ft", "drlim", "drlim-ft"]:
        kc = (cand, "online")
        for base in ["cnn", "rbf"]:
            kb = (base, "online")
            if kc not in online or kb not in online:
                miss = [x + (" has not all five worlds" if (x, "online") in rows else " not in this evaluation")
                        for x, k in ((cand, kc), (base, kb)) if k not in online]
                cmp_lines.append(f"- `{cand}` vs `{base}`: not measured ({'; '.join(miss)}).")
                continue
            ec, eb = rows[kc].overall()[0], rows[kb].overall()[0]
            wins = sum(1 for b in BIOMES if rows[kc].world[b][0] < rows[kb].world[b][0])
            ci = paired(kc, kb)
            ci_s = f"; 95% block-bootstrap interval over frames {ci[0]:+.2f} .. {ci[1]:+.2f} points" if ci else ""
            cmp_lines.append(f"- `{cand}` vs `{base}`: {pct(ec)} vs {pct(eb)}, {100 * (ec - eb):+.2f} points "
                             f"({'beats' if ec < eb else 'does not beat'} it overall; lower error in {wins} of 5 "
                             f"worlds{ci_s}).")
    L += ["## Headline", ""] + [" ".join(head), "", "Do the auto-encoder and DrLIM features beat the supervised "
          "convnet and RBF (overall error, online learning; negative = better)?", ""] + cmp_lines + [
          "", "The bootstrap resamples blocks of 5 consecutive frames within each world, both extractors on the "
          "same frames; it covers frame-to-frame variation in these five worlds, not world-to-world variation "
          "(five worlds: see the per-world columns).", ""]

    # Table 1: errors
    cols = " | ".join(f"{b} {SEEDS[b]}" for b in BIOMES) + " | " + " | ".join(f"{bd} m" for bd in BANDS) + " |"
    hdr = "| | seed fig 6.2 | overall | " + cols
    sep = "|---|---:|---:|" + "---:|" * (len(BIOMES) + len(BANDS))
    hdr3 = "| | overall | " + cols
    sep3 = "|---|---:|" + "---:|" * (len(BIOMES) + len(BANDS))

    def err_line(row, thesis=None, bold=False, thesis_col=True):
        e = row.overall()[0]
        cells = [pct(row.world[b][0]) if b in row.world else "-" for b in BIOMES]
        cells += [pct(row.by_band(bd)[0]) for bd in BANDS]
        o = pct(e)
        if bold:
            o = f"**{o}**"
        if row.world and not row.complete():
            o += f" ({len(row.world)} of {len(BIOMES)} worlds)"
        if not thesis_col:
            return f"| {row.title} | {o} | " + " | ".join(cells) + " |"
        t = f"{thesis:.2f}%" if thesis is not None else ""
        return f"| {row.title} | {t} | {o} | " + " | ".join(cells) + " |"

    L += ["## Binarised error (seed figure 6.2)", "",
          "Error: " + defs.get("error", "binarised error against the ground-truth class") + ". Overall and band "
          "columns pool the five worlds pixel-weighted. The stereo labels are scored on their own pixels (the "
          "central tiles of the windows they label, mostly near range), the classifier on every pixel a pyramid "
          "window reaches; the two references are on the classifier's pixels. The frame-eyes and pixels behind "
          "every figure are in the next table.", "", hdr, sep]
    for key in keys:
        L.append(err_line(rows[key], THESIS.get(key), bold=(key == best)))
    L.append(err_line(stereo))
    L.append(err_line(floor))
    L.append(err_line(alltrav))
    L += ["", "Seed fig 6.2 column: the seed's average error of that extractor on its own ground-truth set (section "
          "6.1.1); its no-online-learning bar is the DrLIM hybrid per the figure's caption (the text says the "
          "auto-encoder hybrid)."]

    # Table 2: counts
    L += ["", "Frame-eyes and pixels behind each figure above (frame-eyes with ground truth; for the stereo labels, "
          "supervised frame-eyes; a band's frame-eyes are the overall column's). Coverage: the row's pixels / all "
          "ground-truth pixels of its frames.", "",
          "| | overall | coverage | " + " | ".join(f"{b} {SEEDS[b]}" for b in BIOMES) + " | " +
          " | ".join(f"{bd} m" for bd in BANDS) + " |",
          "|---|---:|---:|" + "---:|" * (len(BIOMES) + len(BANDS))]
    for row in [rows[k] for k in keys] + [stereo, floor, alltrav]:
        e, px, fe = row.overall()
        gt = sum(row.gt.values()) if row.gt else None
        cov = pct(px / gt, 1) if gt and row.gt.keys() == row.world.keys() else ""
        cells = [f"{row.world[b][2]} / {num(row.world[b][1])}" if b in row.world else "-" for b in BIOMES]
        cells += [num(row.by_band(bd)[1]) for bd in BANDS]
        L.append(f"| {row.title} | {fe} / {num(px)} | {cov} | " + " | ".join(cells) + " |")

    # Table 2b: balanced error, lethal recall and precision (pooled from the confusion counts)
    def bal_line(row):
        cells = []
        for scope in [None] + BIOMES + BANDS:
            if scope is None:
                c = row.confusion()
            elif scope in BIOMES:
                c = row.confusion(biome=scope) if scope in row.conf else None
            else:
                c = row.confusion(band=scope)
            be, rec, prec = balanced(c)
            cells.append("-" if be is None else f"{pct(be)} ({pct(rec, 0) if rec is not None else '-'} / "
                         f"{pct(prec, 0) if prec is not None else '-'})")
        return f"| {row.title} | " + " | ".join(cells) + " |"

    bal_rows = [rows[k] for k in keys] + [stereo, floor, alltrav]
    if any(r.conf for r in bal_rows):
        L += ["", "## Balanced error, lethal recall and precision", "",
              "Balanced error: the mean of the lethal and the traversable error rates (GT lethal pixels called "
              "traversable / GT lethal pixels, and the converse), so calling everything traversable scores 50% "
              "however rare lethal is; in brackets lethal recall / lethal precision. Pooled over worlds and bands "
              "from lrv-replay's confusion counts (not averaged), on the same pixels as the error table.", "",
              hdr3, sep3]
        for row in bal_rows:
            L.append(bal_line(row))

    # Table 3: classifier vs stereo labels on the same pixels
    L += ["", "## The classifier against its own training labels (seed figure 6.3)", "",
          "On exactly the stereo labels' pixels (the central tiles of the labelled windows): the classifier after "
          "online learning against the labels it learnt from. Lower than the labels' row: the classifier smooths "
          "the label noise (the seed's finding). Pixels and frame-eyes: the stereo labels' row of the table above.",
          "", hdr3, sep3]
    for key in keys:
        L.append(err_line(there[key], thesis_col=False))
    L.append(err_line(stereo, thesis_col=False))
    es = stereo.overall()[0]
    if es is not None:
        L += ["", "On those pixels: " + "; ".join(
            f"`{k[0]}`{' fixed W0' if k[1] == 'fixed' else ''} {pct(there[k].overall()[0])} "
            f"({'below' if there[k].overall()[0] < es else 'not below'} the labels' {pct(es)}, "
            f"{100 * (there[k].overall()[0] - es):+.2f} points)" for k in keys if there[k].world) + "."]
    if best:
        fr = []
        for b in BIOMES:
            _, err, px, lerr, lpx = frames_arrays(best, b)
            ok = ~np.isnan(err) & ~np.isnan(lerr)
            fr.append((b, int((lerr[ok] > err[ok]).sum()), int(ok.sum())))
        pos = sum(x[1] for x in fr)
        tot = sum(x[2] for x in fr)
        L += ["", f"Per frame (both eyes pooled), `{best[0]}`: the classifier's error over all its pixels was below "
              f"its stereo labels' error over theirs in {pos} of {tot} frames (" +
              ", ".join(f"{b} {p}/{n}" for b, p, n in fr) + "); the two are on different pixels (the labels reach "
              "mostly 4-30 m), see fig-6.3-per-frame.png and fig-6.3-scatter.png. The seed's figure 6.3 found the "
              "classifier better on a majority of its ground-truth frames."]

    # Runs
    L += ["", "## Runs", "", "ms/frame: lrv-replay's median slow-loop time with EVAL_JOBS runs sharing the machine "
          "(not a timing measurement: see lrv-timing); seconds: the run's wall time.", "", "| run | lrv-replay --features | learning | frame-eyes (supervised, trained) | "
          "error | stereo labels | ms/frame (median) | seconds |", "|---|---|---|---|---:|---:|---:|---:|"]
    for m in manifest:
        r = runs.get(m["name"])
        if r is None:
            L.append(f"| {m['name']} | {m['feat']} | {m['mode']} | failed | - | - | - | - |")
            continue
        j = r["j"]
        secs_s = "-" if r["secs"] is None else f"{r['secs']:.1f}"
        L.append(f"| {m['name']} | {j['features']} | {'fixed W0' if j['fixed_w0'] else 'online'} | {j['frames']} "
                 f"({j['frames_supervised']}, {j['frames_trained']}) | {pct(j['error_overall'])} | "
                 f"{pct(j['stereo_label_error'])} | {j.get('ms_per_frame_median', 0):.1f} | "
                 f"{secs_s} |")
    L += ["", "Plots: fig-6.2-error-by-world.png (table 1 as bars), fig-error-by-band.png, fig-6.3-per-frame.png "
          "(per frame, best extractor, each world), fig-6.3-scatter.png.", ""]
    open(os.path.join(out, "eval.md"), "w").write("\n".join(L))

    headline = []
    if best:
        e, px, fe = rows[best].overall()
        headline.append(f"eval: best extractor {best[0]} ({rows[best].title}): {pct(e)} overall online error over "
                        f"5 held-out worlds ({fe} frame-eyes, {num(px)} pixels); the goal (seed fig 6.2, DrLIM "
                        f"fine-tuned) is {GOAL:.2f}%: {'met' if 100 * e <= GOAL else 'not met'}, "
                        f"{100 * e - GOAL:+.2f} points")
    else:
        headline.append("eval: no extractor has all five worlds: no best extractor")
    if failed:
        headline.append(f"eval: {len(failed)} run(s) failed: {' '.join(failed)}")
    open(os.path.join(out, "headline.txt"), "w").write("\n".join(headline) + "\n")

    # ---- plots ----
    colors = {b: c for b, c in zip(BIOMES, ["#a6d96a", "#1b7837", "#e6ab02", "#1f78b4", "#984ea3"])}
    plt.rcParams.update({"font.size": 10})

    # (a) figure 6.2: bars per world + overall, per extractor
    groups = [rows[k] for k in keys] + [stereo]
    fig, ax = plt.subplots(figsize=(max(9, 1.6 * len(groups) + 3), 5.8))
    nbar = len(BIOMES) + 1
    wbar = 0.8 / nbar
    for gi, row in enumerate(groups):
        for bi, b in enumerate(BIOMES + ["overall"]):
            if b == "overall":
                v = row.overall()[0]
                c = "black"
            else:
                v = row.world[b][0] if b in row.world else None
                c = colors[b]
            if v is None:
                continue
            x = gi - 0.4 + wbar * (bi + 0.5)
            ax.bar(x, 100 * v, wbar * 0.92, color=c, label=(b if b == "overall" else f"{b} {SEEDS[b]}") if gi == 0 else None,
                   hatch="//" if row is stereo else None, edgecolor="white" if row is not stereo else "grey")
            if b == "overall":
                ax.text(x, 100 * v + 0.6, f"{100 * v:.1f}", ha="center", va="bottom", fontsize=8, fontweight="bold")
    ax.axhline(GOAL, color="red", ls="--", lw=1, label=f"goal {GOAL}% (seed: DrLIM fine-tuned)")
    ticks = []
    for row in groups:
        if row is stereo:
            ticks.append("stereo labels\n(own pixels)")
        else:
            t = row.key[0] + ("\nfixed W0" if row.key[1] == "fixed" else "\nonline")
            th = THESIS.get(row.key)
            ticks.append(t + (f"\n(seed {th:.1f}%)" if th else ""))
    ax.set_xticks(range(len(groups)))
    ax.set_xticklabels(ticks)
    ax.set_ylabel("binarised error vs ground truth (% of pixels)")
    ax.set_title(f"Error by feature extractor and world (cf. seed fig. 6.2)\n{run_facts}", fontsize=10)
    ax.legend(ncol=4, fontsize=8, loc="upper left")
    ax.set_ylim(0, max(ax.get_ylim()[1], GOAL * 1.5) * 1.18)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig-6.2-error-by-world.png"), dpi=110)
    plt.close(fig)

    # (b) error by distance band
    fig, ax = plt.subplots(figsize=(9, 5.5))
    xs = np.arange(len(BANDS))
    for i, key in enumerate(keys):
        ys = [rows[key].by_band(bd)[0] for bd in BANDS]
        ys = [np.nan if y is None else 100 * y for y in ys]
        ax.plot(xs, ys, marker="o", ls="--" if key[1] == "fixed" else "-", lw=2.2 if key == best else 1.4,
                label=f"{key[0]} {'fixed W0' if key[1] == 'fixed' else 'online'}" + (" (best)" if key == best else ""),
                color=plt.cm.tab10(i % 10))
    for row, color, style, mk, lab in ((stereo, "black", ":", "s", "stereo labels (their own pixels)"),
                                       (floor, "grey", "-.", ".", "reference: GT majority per window (floor)"),
                                       (alltrav, "silver", "-", "x", "reference: all traversable")):
        ys = [row.by_band(bd)[0] for bd in BANDS]
        ax.plot(xs, [np.nan if y is None else 100 * y for y in ys], color=color, ls=style, marker=mk, lw=1.2,
                label=lab)
    ref = rows[best] if best else rows[keys[0]]
    ax.set_xticks(xs)
    ax.set_xticklabels([f"{bd} m\n{ref.by_band(bd)[1] / 1e6:.2f} M px" for bd in BANDS])
    ax.set_xlabel("horizontal range of the ground-truth point (band; classifier pixels, all worlds)")
    ax.set_ylabel("binarised error (% of pixels in the band)")
    ax.set_title(f"Error by distance band, five worlds pooled\n{run_facts}", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig-error-by-band.png"), dpi=110)
    plt.close(fig)

    # (c) figure 6.3: per frame, the best extractor against its stereo labels
    if best:
        fig, axs = plt.subplots(2, 3, figsize=(15, 8.5))
        diffs = []
        ymax = 0
        for ax, b in zip(axs.flat, BIOMES):
            t, err, px, lerr, lpx = frames_arrays(best, b)
            ax.plot(t, 100 * err, color="tab:blue", marker=".", lw=1.5, label=f"classifier ({best[0]}, online)")
            ax.plot(t, 100 * lerr, color="tab:orange", marker=".", lw=1.5, label="stereo labels")
            cthere = frames_there(best, b)
            if cthere is not None:
                ax.plot(t, 100 * cthere, color="tab:blue", ls=":", lw=1.2, label="classifier on the labels' pixels")
            ax.fill_between(t, 100 * err, 100 * lerr, where=lerr > err, color="tab:green", alpha=0.15,
                            interpolate=True, label="classifier better")
            ax.fill_between(t, 100 * err, 100 * lerr, where=lerr <= err, color="tab:red", alpha=0.15,
                            interpolate=True, label="labels better")
            ok = ~np.isnan(err) & ~np.isnan(lerr)
            diffs += list(100 * (lerr[ok] - err[ok]))
            ymax = max(ymax, np.nanmax(np.concatenate([100 * err, 100 * lerr, [0]])))
            e_c = rows[best].world[b][0]
            e_l = stereo.world[b][0] if b in stereo.world else None
            ax.set_title(f"{b} {SEEDS[b]}: classifier {pct(e_c, 1)}, labels {pct(e_l, 1)} "
                         f"(better in {int((lerr[ok] > err[ok]).sum())}/{int(ok.sum())} frames)", fontsize=9)
            ax.set_xlabel("time on the course (s; 2 Hz frames, both eyes pooled)")
            ax.set_ylabel("binarised error (%)")
            ax.grid(alpha=0.3)
        for ax in list(axs.flat)[:len(BIOMES)]:
            ax.set_ylim(0, ymax * 1.08 + 1)
        axs.flat[0].legend(fontsize=7, loc="upper left")
        ax = axs.flat[len(BIOMES)]
        d = np.sort(np.array(diffs))[::-1]
        ax.bar(np.arange(len(d)), d, width=1.0, color=np.where(d > 0, "tab:green", "tab:red"))
        ax.axhline(0, color="black", lw=0.8)
        ax.set_title(f"stereo-label error - classifier error, every frame, sorted\n"
                     f"positive (classifier better): {int((d > 0).sum())} of {len(d)} frames (cf. seed fig. 6.3)",
                     fontsize=9)
        ax.set_xlabel("frames of all five worlds, sorted")
        ax.set_ylabel("difference (percentage points)")
        ax.grid(alpha=0.3)
        fig.suptitle(f"Per-frame error: classifier ({best[0]}, online; all its pixels) vs its stereo labels "
                     f"(their own tiles)\n{run_facts}", fontsize=11)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "fig-6.3-per-frame.png"), dpi=100)
        plt.close(fig)

        fig, ax = plt.subplots(figsize=(7, 6.5))
        top = 0
        n_pos = n_all = 0
        for b in BIOMES:
            _, err, px, lerr, lpx = frames_arrays(best, b)
            ok = ~np.isnan(err) & ~np.isnan(lerr)
            ax.scatter(100 * lerr[ok], 100 * err[ok], s=22, color=colors[b], label=f"{b} {SEEDS[b]}", alpha=0.85,
                       edgecolors="none")
            top = max(top, np.max(100 * lerr[ok], initial=0), np.max(100 * err[ok], initial=0))
            n_pos += int((lerr[ok] > err[ok]).sum())
            n_all += int(ok.sum())
        top = top * 1.05 + 1
        ax.plot([0, top], [0, top], color="black", lw=0.8, ls="--")
        ax.text(top * 0.97, top * 0.03, "below the diagonal:\nclassifier better than its labels", ha="right",
                va="bottom", fontsize=8)
        ax.set_xlim(0, top)
        ax.set_ylim(0, top)
        ax.set_aspect("equal")
        ax.set_xlabel("stereo-label error per frame (% of the labels' pixels)")
        ax.set_ylabel(f"classifier error per frame (% of its pixels; {best[0]}, online)")
        ax.set_title(f"Classifier vs its stereo labels, per frame: below the diagonal in {n_pos} of {n_all}\n"
                     f"{run_facts}", fontsize=9)
        ax.legend(fontsize=8, loc="upper left")
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "fig-6.3-scatter.png"), dpi=110)
        plt.close(fig)
    print("\n".join(L))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

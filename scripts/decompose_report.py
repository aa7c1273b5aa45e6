#!/usr/bin/python3
"""decompose_report.py - the report of scripts/decompose.sh (make decompose):
where the long-range classifier's error comes from, on training-seed
validation worlds.

usage: scripts/decompose_report.py OUT --worlds "w1 w2 ..." [--tag T] [--baseline DIR]

Reads OUT/runs/<world>.<variant>.json (lrv-replay --json; <world>.sup.json
lrv-supervise --json) and OUT/png/<world>/ (the default run's triptychs);
writes OUT/decompose.md, OUT/summary.json (the pooled figures) and the worst
frames' triptychs to OUT/worst/.  With --baseline DIR (an earlier OUT), its
summary.json is shown beside as "before".

Every figure pools the worlds pixel-weighted (error x pixels summed); the
balanced error and the class rates are computed from pooled confusion counts.
The ladder adds one cause at a time, each rung measured:
  floor       every window its pixels' ground-truth majority: the window
              resolution under the painting rule (no classifier can do better
              with one class per window);
  oracle-all  the online classifier trained on ground-truth tile labels of
              every window out to the horizon: what the features and the
              online classifier (rate, buffers, balance, decay to W0) lose
              with perfect, complete labels;
  oracle      ground-truth tile labels on only the windows the supervisor
              labels (near range): the cost of learning near and applying far;
  stereo      the supervisor's labels (the default loop): the labels' noise;
  fixed W0    no online learning at all (the value of learning online).
"""
import glob
import json
import os
import shutil
import sys

BANDS = ["0-12", "12-30", "30-60", "60-100", "100+"]


def pct(x, nd=2):
    return "-" if x is None else f"{100 * x:.{nd}f}%"


def pts(x):
    return "-" if x is None else f"{100 * x:+.2f}"


def pool_err(js, key_err, key_px, band=None):
    s = n = 0
    for j in js:
        if band is None:
            e, p = j[key_err], j[key_px] if isinstance(j[key_px], int) else sum(j[key_px].values())
        else:
            e, p = j[key_err + "_by_band"][band], j[key_px + ("_by_band" if not key_px.endswith("_by_band") else "")][band]
        s += e * p
        n += p
    return (s / n if n else None), n


def pool_conf(js, prefix, band=None):
    t = dict(tp=0, fn=0, fp=0, tn=0)
    for j in js:
        c = j[prefix + "confusion"] if band is None else j[prefix + "confusion_by_band"][band]
        for k in t:
            t[k] += c[k]
    return t


def rates(c):
    pos, neg = c["tp"] + c["fn"], c["fp"] + c["tn"]
    miss = c["fn"] / pos if pos else None
    fa = c["fp"] / neg if neg else None
    rs = [r for r in (miss, fa) if r is not None]
    be = sum(rs) / len(rs) if rs else None
    return be, miss, fa


def main(argv):
    if len(argv) < 2 or argv[1].startswith("-"):
        sys.stderr.write(__doc__)
        return 2
    out = argv[1]
    worlds, tag, baseline = [], "", None
    k = 2
    while k < len(argv):
        if argv[k] == "--worlds":
            worlds, k = argv[k + 1].split(), k + 2
        elif argv[k] == "--tag":
            tag, k = argv[k + 1], k + 2
        elif argv[k] == "--baseline":
            baseline, k = argv[k + 1], k + 2
        else:
            sys.exit(f"decompose_report.py: unknown argument {argv[k]}")
    if not worlds:
        worlds = sorted({os.path.basename(p).split(".")[0] for p in glob.glob(os.path.join(out, "runs", "*.json"))})
    runs = {}
    for w in worlds:
        for p in glob.glob(os.path.join(out, "runs", f"{w}.*.json")):
            v = os.path.basename(p)[len(w) + 1:-5]
            runs.setdefault(v, {})[w] = json.load(open(p))
    need = ["stereo", "fixed", "oracle", "oracle-all"]
    for v in need:
        miss = [w for w in worlds if w not in runs.get(v, {})]
        if miss:
            sys.exit(f"decompose_report.py: no {v} run for {' '.join(miss)}")
    J = {v: [runs[v][w] for w in worlds if w in runs[v]] for v in runs}
    st = J["stereo"]
    feat = st[0].get("features", "?")

    # ---- the ladder: classifier error on its pixels, overall and by band ----
    def cls_fig(js, band=None):
        return pool_err(js, "error_overall" if band is None else "error", "pixels", band) if band is None else \
            pool_err(js, "error", "pixels", band)

    def err_of(js, band=None, which=""):
        """which '' classifier, 'floor_', 'all_traversable_' references (on the classifier's pixels)."""
        s = n = 0
        for j in js:
            if band is None:
                e = j["error_overall"] if which == "" else j["error_floor" if which == "floor_" else "error_all_traversable"]
                p = j["pixels"]
            else:
                key = {"": "error_by_band", "floor_": "error_floor_by_band",
                       "all_traversable_": "error_all_traversable_by_band"}[which]
                e, p = j[key][band], j["pixels_by_band"][band]
            s += e * p
            n += p
        return s / n if n else None

    ladder = [("all traversable (reference)", st, "all_traversable_"),
              ("floor: GT majority per window (resolution)", st, "floor_"),
              ("oracle-all: GT labels on every window", J["oracle-all"], ""),
              ("oracle: GT labels on the supervisor's windows", J["oracle"], ""),
              ("stereo: the supervisor's labels (default loop)", st, ""),
              ("fixed W0: no online learning", J["fixed"], "")]
    summary = {"worlds": worlds, "features": feat, "tag": tag, "ladder": {}, "labels": {}, "settings": {}}
    for title, js, which in ladder:
        c = pool_conf(js, which)
        be, miss, fa = rates(c)
        summary["ladder"][title] = {"error": err_of(js, None, which), "balanced_error": be, "lethal_miss": miss,
                                    "traversable_false_alarm": fa,
                                    "bands": {b: err_of(js, b, which) for b in BANDS},
                                    "balanced_bands": {b: rates(pool_conf(js, which, b))[0] for b in BANDS}}
    # labels on their own tiles
    def pooled(js, err_key, band=None):
        """The pixel-weighted mean of err_key over the runs, on the label pixels."""
        s = n = 0
        for j in js:
            if band is None:
                e, p = j[err_key], j["stereo_label_pixels"]
            else:
                e, p = j[err_key + "_by_band"][band], j["stereo_label_pixels_by_band"][band]
            s += e * p
            n += p
        return (s / n if n else None), n

    def lab_err(js, band=None):
        return pooled(js, "stereo_label_error", band)

    def onlab_err(js, band=None):
        return pooled(js, "classifier_error_on_label_pixels", band)[0]

    summary["labels"] = {
        "supervisor": {"error": lab_err(st)[0], "pixels": lab_err(st)[1],
                       "bands": {b: lab_err(st, b)[0] for b in BANDS},
                       "balanced_error": rates(pool_conf(st, "stereo_label_"))[0]},
        "tile_floor": {"error": lab_err(J["oracle"])[0], "bands": {b: lab_err(J["oracle"], b)[0] for b in BANDS}},
        "classifier_there": {"error": onlab_err(st), "bands": {b: onlab_err(st, b) for b in BANDS}},
    }
    for v in ["lr3", "lr5", "decay12", "decay20"]:
        if v in J and len(J[v]) == len(worlds):
            c = pool_conf(J[v], "")
            summary["settings"][v] = {"error": err_of(J[v]), "balanced_error": rates(c)[0],
                                      "bands": {b: err_of(J[v], b) for b in BANDS}}
    summary["settings"]["default"] = {"error": err_of(st), "balanced_error": rates(pool_conf(st, ""))[0],
                                      "bands": {b: err_of(st, b) for b in BANDS}}
    json.dump(summary, open(os.path.join(out, "summary.json"), "w"), indent=1)
    base = json.load(open(os.path.join(baseline, "summary.json"))) if baseline else None

    L = [f"# Error decomposition of the long-range classifier{(' (' + tag + ')') if tag else ''}", "",
         f"Training-seed validation worlds only: {', '.join(worlds)} (default course, "
         f"{st[0]['frames'] // 2} frames x 2 eyes each; no held-out world). Features `{feat}`, lrv-replay's "
         f"binarised error on every ground-truth pixel a pyramid window reaches (issue 6's definition), pooled "
         f"pixel-weighted over the worlds. `scripts/decompose.sh` regenerates this.", ""]
    hdr = "| | overall | balanced | " + " | ".join(f"{b} m" for b in BANDS) + " |"
    sep = "|---|---:|---:|" + "---:|" * len(BANDS)
    L += ["## The ladder: one cause added per rung", "",
          "Each rung is measured (its own lrv-replay run or reference), on the same pixels. Balanced: the mean "
          "of the lethal and the traversable error rates.", "", hdr, sep]
    for title, _, _ in ladder:
        f = summary["ladder"][title]
        cell = " | ".join(pct(f["bands"][b]) for b in BANDS)
        L.append(f"| {title} | {pct(f['error'])} | {pct(f['balanced_error'])} | {cell} |")
        if base and title in base["ladder"]:
            g = base["ladder"][title]
            L.append(f"| &nbsp;&nbsp;before ({base.get('tag') or 'baseline'}) | {pct(g['error'])} | "
                     f"{pct(g['balanced_error'])} | " + " | ".join(pct(g["bands"][b]) for b in BANDS) + " |")
    lad = summary["ladder"]
    names = [t for t, _, _ in ladder]

    def comp(a, b, band=None):
        x = lad[names[a]]["error"] if band is None else lad[names[a]]["bands"][band]
        y = lad[names[b]]["error"] if band is None else lad[names[b]]["bands"][band]
        return None if x is None or y is None else x - y

    comps = [("window resolution (floor)", lambda band: lad[names[1]]["error"] if band is None
              else lad[names[1]]["bands"][band]),
             ("features + online classifier (oracle-all - floor)", lambda band: comp(2, 1, band)),
             ("labels only near: near-to-far (oracle - oracle-all)", lambda band: comp(3, 2, band)),
             ("stereo label noise (stereo - oracle)", lambda band: comp(4, 3, band)),
             ("total: the default loop's error", lambda band: lad[names[4]]["error"] if band is None
              else lad[names[4]]["bands"][band]),
             ("online learning's gain over W0 (fixed - stereo)", lambda band: comp(5, 4, band))]
    L += ["", "## Components (percentage points of error; they add up to the default loop's error)", "",
          "| | overall | " + " | ".join(f"{b} m" for b in BANDS) + " |", "|---|---:|" + "---:|" * len(BANDS)]
    for title, fn in comps:
        L.append(f"| {title} | {pts(fn(None))} | " + " | ".join(pts(fn(b)) for b in BANDS) + " |")

    # by ground-truth class
    L += ["", "## By ground-truth class", "",
          "Lethal miss rate (GT lethal pixels called traversable) / traversable false-alarm rate (GT traversable "
          "called lethal), overall and by band.", "",
          "| | overall | " + " | ".join(f"{b} m" for b in BANDS) + " |", "|---|---:|" + "---:|" * len(BANDS)]
    for title, js, which in ladder[1:]:
        cells = []
        for band in [None] + BANDS:
            _, miss, fa = rates(pool_conf(js, which, band))
            cells.append(f"{pct(miss, 1)} / {pct(fa, 1)}")
        L.append(f"| {title} | " + " | ".join(cells) + " |")

    # labels
    lb = summary["labels"]
    L += ["", "## The stereo labels on their own tiles", "",
          "Supervisor: the default loop's label error on the central tiles of its labelled windows. Tile floor: "
          "the same tiles labelled with their own GT majority (the oracle run's labels): the share that is the "
          "tiles' resolution. The classifier on those pixels beside.", "",
          "| | overall | " + " | ".join(f"{b} m" for b in BANDS) + " |", "|---|---:|" + "---:|" * len(BANDS),
          f"| supervisor labels | {pct(lb['supervisor']['error'])} | " +
          " | ".join(pct(lb['supervisor']['bands'][b]) for b in BANDS) + " |",
          f"| tile floor (GT majority per tile) | {pct(lb['tile_floor']['error'])} | " +
          " | ".join(pct(lb['tile_floor']['bands'][b]) for b in BANDS) + " |",
          f"| classifier on the label pixels | {pct(lb['classifier_there']['error'])} | " +
          " | ".join(pct(lb['classifier_there']['bands'][b]) for b in BANDS) + " |"]
    if base:
        bl = base["labels"]
        L.append(f"| before: supervisor labels ({base.get('tag') or 'baseline'}) | {pct(bl['supervisor']['error'])} | " +
                 " | ".join(pct(bl['supervisor']['bands'][b]) for b in BANDS) + " |")
    # by label class
    cls_names = list(st[0]["stereo_label_error_by_class"].keys())
    L += ["", "By the label's class (pixels of its tiles, error, and the share of all label-tile error it makes):", "",
          "| label class | pixels | error | share of the labels' wrong pixels |", "|---|---:|---:|---:|"]
    tot_wrong = sum(j["stereo_label_error"] * j["stereo_label_pixels"] for j in st)
    for c in cls_names:
        px = sum(j["stereo_label_pixels_by_class"][c] for j in st)
        wr = sum(j["stereo_label_error_by_class"][c] * j["stereo_label_pixels_by_class"][c] for j in st)
        L.append(f"| {c} | {px:,} | {pct(wr / px if px else None)} | {pct(wr / tot_wrong if tot_wrong else None, 1)} |")
    sups = [runs["sup"][w]["main"] for w in worlds if w in runs.get("sup", {})]
    if sups:
        tr = sum(s["stereo_points_traversable"] for s in sups)
        le = sum(s["stereo_points_lethal"] for s in sups)
        fo = sum(s["false_obstacle_rate"] * s["stereo_points_traversable"] for s in sups)
        mo = sum(s["missed_obstacle_rate"] * s["stereo_points_lethal"] for s in sups)
        L += ["", f"The supervisor's stereo points within 12 m (lrv-supervise): false obstacles "
              f"{pct(fo / tr if tr else None)} of {tr:,} points on traversable ground; missed obstacles (lethal "
              f"points called ground) {pct(mo / le if le else None)} of {le:,} points on lethal ground."]

    # painting rule: footline
    L += ["", "## The painting rule", "",
          "By the classifier's painted class (default loop): pixels, error; and the change of the overall error "
          "if that class's pixels were painted the other binary class (a counterfactual from the counts: the "
          "evaluation's binarisation is issue 6's and stays).", "",
          "| painted class | pixels | error | overall error if flipped |", "|---|---:|---:|---:|"]
    px_all = sum(j["pixels"] for j in st)
    for c in cls_names:
        px = sum(j["pixels_by_class"][c] for j in st)
        wr = sum(j["error_by_class"][c] * j["pixels_by_class"][c] for j in st)
        d = (px - 2 * wr) / px_all if px_all else None
        L.append(f"| {c} | {px:,} | {pct(wr / px if px else None)} | {pts(d)} |")

    # settings
    import math
    k_lr = round(-math.log2(st[0]["sgd_lr"])) if st[0].get("sgd_lr") else "?"
    k_dc = round(-math.log2(st[0]["sgd_decay"])) if st[0].get("sgd_decay") else "?"
    L += ["", "## The online classifier's settings", "",
          f"Learning rate 2^-K per sample and decay toward W0 2^-K (the default loop's: lr 2^-{k_lr}, decay "
          f"2^-{k_dc}), the supervisor's labels.", "",
          "| setting | overall | balanced | " + " | ".join(f"{b} m" for b in BANDS) + " |", sep]
    for v, title in [("default", f"default (lr 2^-{k_lr}, decay 2^-{k_dc})"), ("lr3", "lr 2^-3"), ("lr5", "lr 2^-5"),
                     ("decay12", "decay 2^-12"), ("decay20", "decay 2^-20")]:
        f = summary["settings"].get(v)
        if f:
            L.append(f"| {title} | {pct(f['error'])} | {pct(f['balanced_error'])} | " +
                     " | ".join(pct(f["bands"][b]) for b in BANDS) + " |")

    # per world
    L += ["", "## Per world (default loop)", "", "| world | error | balanced | floor | all traversable | stereo labels | "
          "oracle | oracle-all | fixed W0 |", "|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for w in worlds:
        j = runs["stereo"][w]
        L.append(f"| {w} | {pct(j['error_overall'])} | {pct(j['balanced_error'])} | {pct(j['error_floor'])} | "
                 f"{pct(j['error_all_traversable'])} | {pct(j['stereo_label_error'])} | "
                 f"{pct(runs['oracle'][w]['error_overall'])} | {pct(runs['oracle-all'][w]['error_overall'])} | "
                 f"{pct(runs['fixed'][w]['error_overall'])} |")

    # worst frames
    frames = []
    for w in worlds:
        for e in runs["stereo"][w]["per_frame"]:
            if e.get("error") is not None and e.get("pixels", 0) > 0:
                frames.append((e["error"], e["pixels"], w, e["frame"]))
    frames.sort(reverse=True)
    worst = frames[:6]
    os.makedirs(os.path.join(out, "worst"), exist_ok=True)
    shown = []
    for err, px, w, fr in worst:
        for eye in ["left", "right"]:
            src = os.path.join(out, "png", w, f"{eye}-{fr:05d}.png")
            dst = os.path.join(out, "worst", f"{w}-{eye}-{fr:05d}.png")
            if os.path.exists(src):
                shutil.copyfile(src, dst)
            if os.path.exists(dst):   # copied now, or by an earlier report of the same runs
                shown.append(os.path.basename(dst))
    L += ["", "## The worst frames (default loop)", "",
          "Highest per-frame error (both eyes pooled); triptychs (input | stereo labels | classifier) in "
          "`worst/`.", "", "| world | frame | error | pixels |", "|---|---:|---:|---:|"]
    for err, px, w, fr in worst:
        L.append(f"| {w} | {fr} | {pct(err)} | {px:,} |")
    L += ["", "Pictures: " + ", ".join(f"`worst/{s}`" for s in shown), ""]
    open(os.path.join(out, "decompose.md"), "w").write("\n".join(L))
    print("\n".join(L))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

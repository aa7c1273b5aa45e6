#!/usr/bin/python3
"""report.py OUT [--wall S] - the Markdown table of make drlim from the JSON
files digits.py, faces.py and rendered.py wrote to OUT, beside the seed's
figures where it gives them; printed on stdout."""

import argparse
import json
import os


def pct(v):
    return f"{100 * v:.2f}"


def load(out, name):
    p = os.path.join(out, f"{name}.json")
    if not os.path.exists(p):
        return None
    with open(p) as f:
        return json.load(f)


def digits_md(d):
    s = d["split"]
    lines = ["## Digits (seed 2.3.2, 2.3.3; figures 2.4-2.7)", "",
             f"MNIST test set, fours and nines; seed {s['seed']} split: training {s['train']} "
             f"({s['train_fours']} fours, {s['train_nines']} nines), test {s['test']} "
             f"({s['test_fours']} fours, {s['test_nines']} nines); shifted sets x5.", "",
             "| run | pairs (similar) | 5-NN accuracy 4 vs 9 (test) | shift ratio (test) | time |",
             "|---|---|---|---|---|"]
    px = d["pixels_5nn_accuracy"]
    lines.append(f"| raw pixels, unshifted (784-D) | - | {px['plain']:.3f} | - | - |")
    lines.append(f"| raw pixels, shifted (784-D) | - | {px['shifted']:.3f} | - | - |")
    for name, r in d["runs"].items():
        t = r.get("train_seconds", r.get("seconds"))
        sim = r.get("similar_pairs", "5-NN graph")
        ratio = f"{r['shift_ratio']:.3f}" if "shift_ratio" in r else "-"
        if name == "drlim plain":
            ratio += " (shifts not trained on)"
        lines.append(f"| {name} | {sim} | {r['knn_accuracy']:.3f} | {ratio} | {t:.0f} s |")
    lines += ["", "Shift ratio: mean output distance between two shifted copies of one test digit over that "
              "between copies of two different test digits (1: a shift moves a digit as far as changing it; "
              "near 0: invariant). The seed shows plots only: fig. 2.5 (5-NN pairs: clusters by shift), "
              "fig. 2.6 (LLE: by shift), fig. 2.7 (prior pairs: shifts packed together).", ""]
    return lines


def faces_md(f):
    fa = f["fa_rates"]
    seed = f["seed_table_3_1"]
    head = " | ".join(f"FR at FA {100 * a:g}%" for a in fa)
    lines = ["## Faces (seed chapter 3, table 3.1)", "",
             f"AT&T faces 56x46; trained on subjects 1-30, epoch kept {f['epoch_kept']} of "
             f"{f['config']['epochs']} (by subjects 31-35); training {f['train_seconds']:.0f} s.", "",
             f"| set | {head} | seed |", "|---|---|---|---|---|"]
    tt = f["test_trials"]
    rows = [("validation (seed's: unused pairs of training subjects, 750 + 750)", f["fr_validation"],
             "/".join(f"{v:.2f}" for v in seed["validation"])),
            ("validation, unseen subjects 31-35 (225 + 1000 pairs)", f["fr_unseen_validation"], "-"),
            (f"test, Gaussian model (subjects 36-40, {tt['gaussian_genuine']} genuine + "
             f"{tt['gaussian_impostor']} impostor claims)", f["fr_test_gaussian"],
             "/".join(f"{v:.2f}" for v in seed["test"])),
            (f"test pairs by distance ({tt['pairs_genuine']} + {tt['pairs_impostor']})", f["fr_test_pairs"], "-")]
    for name, v, sd in rows:
        lines.append(f"| {name} | " + " | ".join(pct(q) for q in v) + f" | {sd} |")
    lines += ["", "FR and FA in %.", ""]
    return lines


def rendered_md(r):
    lines = ["## Rendered object under changing light (seed 2.3.4, figures 2.8, 2.10)", "",
             f"lrv-objrender's airplane, 18 azimuths x 9 elevations x 6 lights, 32x32; "
             f"{r['config']['n_train']} training / {972 - r['config']['n_train']} test images; "
             f"{r['similar_pairs']} similar and {r['dissimilar_pairs']} dissimilar training pairs "
             f"(seed: 10989 and 206481); DrLIM training {r['train_seconds']:.0f} s.", "",
             "| embedding | azimuth error (deg) | elevation error (deg) | light / view step | light read back |",
             "|---|---|---|---|---|"]
    names = {"drlim": "DrLIM, 3-D", "lle": "LLE, 3-D, same graph", "pixels": "raw pixels, 1024-D"}
    for k in ("drlim", "lle", "pixels"):
        m = r["runs"][k]
        lines.append(f"| {names[k]} | {m['azimuth_mae_deg']:.1f} | {m['elevation_mae_deg']:.1f} | "
                     f"{m['light_step_ratio']:.3f} | {100 * m['light_5nn_accuracy']:.1f}% |")
    lines += ["", "Errors: 5-NN regression from the training images' outputs, mean absolute, test images "
              "(chance about 90 and 13.3 deg). Light / view step: mean output distance of one view under two "
              "lights over that of one azimuth step under one light. Light read back: 5-NN classification "
              "of the 6 lights from the output (chance 16.7%).", ""]
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("out")
    ap.add_argument("--wall", type=float, help="make drlim's wall time, seconds")
    args = ap.parse_args()
    lines = ["# DrLIM experiments (make drlim)", ""]
    if args.wall is not None:
        lines += [f"Wall time of the whole run: {args.wall:.0f} s.", ""]
    for name, fn in (("digits", digits_md), ("faces", faces_md), ("rendered", rendered_md)):
        d = load(args.out, name)
        lines += fn(d) if d else [f"## {name}: no results ({name}.json missing)", ""]
    print("\n".join(lines))


if __name__ == "__main__":
    main()

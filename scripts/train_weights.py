#!/usr/bin/python3
"""train_weights.py - the RBF extractor's centres and the default regression
weights W0, from datasets written by lrv-dataset, as weights/*.c|h.

usage: scripts/train_weights.py DATASET_DIR... [--out weights] [--bin build/bin]
                                [--work build/train_work] [--check] [options]

Runs with Debian's /usr/bin/python3 and numpy only.  Deterministic: the same
datasets and options give byte-identical files (BLAS is pinned to one thread
before numpy loads; every random choice comes from numpy's PCG64 with a
fixed seed; no clock, path or host name reaches the output).  --check
regenerates into the work directory and fails if weights/ differs.

Input of the RBF extractor (the slow loop must use exactly this).  A pyramid
window is 3 x 12 x 25 int16 Q5.10 (pyr_row_yuv: plane 0 contrast-normalised
Y', planes 1, 2 = (u - 128) * 4 and (v - 128) * 4).  Its RBF patch is the
central 10 x 10: window rows 1..10, columns 7..16 (pyramid row columns
4j + 7 .. 4j + 16 for window j), each value q converted to u8 as
    Y:    clamp(round(Y' * 128), 0, 255) = clamp(round(q / 8), 0, 255),
          round to nearest, ties away from zero: q <= 0 -> 0, else
          min(255, (q + 4) >> 3)
    U, V: clamp(q / 4 + 128, 0, 255)  (q is a multiple of 4, the division is
          exact: this gives back the pyramid's u8 U and V)
and laid out plane-major, X[c * 100 + r * 10 + k] (k_rbf_u8.h's window
order).  lrv-dataset writes these patches (rbf_u8.npy); this script checks
its own conversion of yuv_q10.npy against them, exactly, on every window.

K-means.  On the patches (as 300-vectors of u8) of all windows, labelled or
not, subsampled to at most --kmeans-max (chosen by the seed): k-means++
initialisation (D^2 sampling by inverse CDF of one uniform draw per centre),
then --kmeans-iters Lloyd iterations (squared Euclidean distance, ties to
the lower centre index; an empty cluster is re-seeded with the point
farthest from its centre).  Centres are rounded to u8 (floor(m + 0.5),
means are non-negative).

Width of each centre (beta rule).  With the u8 centres, every window (not
only the subsample) is assigned to its nearest centre; s_j = the mean
squared distance d2 of centre j's windows to it, floored at
--beta-floor-d2 (default 300: 1 DN rms per dimension; also used for a
centre with no window).  beta_j = 1 / s_j, so a window at its cluster's
typical distance gets the feature exp(-1) = 0.37.  Stored Q0.32:
beta_q32 = clamp(round(beta * 2^32), 1, 2^32 - 1).

Features.  The features W0 is trained on are computed by the robot's own
kernel: `lrv-dataset --features-rbf` runs k_rbf_u8 (Q1.14 output, table
exp) on every patch.  A float exp(-beta d2) of a few thousand patches is
compared with them as a check (the kernel's bound is 0.63 LSB of Q1.14).

W0 (k_logreg_s16.h: five logistic regressions, classes 0 super-ground,
1 ground, 2 footline, 3 obstacle, 4 super-obstacle: lrv_class.h's numbering).
Labelled windows only.  Modified one-against-the-rest (seed 4.6): a window
labelled L is a positive of regression L and a negative of every other one,
except that super-ground and ground are not each other's negatives, nor
super-obstacle and obstacle (k_logreg_target's mask).  Targets: 1.0 for L
(--target hard, default) or the supervisor's probability p_q15[L] / 32768
(--target soft); 0 for the negatives.  Each window is weighted
n / (5 n_L) so the five labels weigh the same (--no-balance: 1).  Loss per
regression: the weighted mean binary cross-entropy over the windows it sees
plus --l2 / 2 * |w|^2 (bias not decayed).  Full-batch Adam (beta1 0.9,
beta2 0.999, eps 1e-8), --lr, --epochs passes over the whole set, float64,
from zero weights.  Stored Q8.23: round(w * 2^23), ties away from zero,
clamped to +-2^30 (+-128.0).  Training accuracy is measured with the stored
(quantised) weights: per label, the share of its windows whose arg-max over
the five regressions is the label.

Output: weights/rbf_centres.c|h (lrv_rbf_centres[100][300] uint8,
lrv_rbf_beta_uq0_32[100] uint32: k_rbf_model_init's arguments) and
weights/w0_rbf.c|h (lrv_w0_rbf, a k_logreg_weights_t), `alignas(16) const`,
each with a size symbol and a banner naming this script, the datasets (log
names, counts) and the SHA-256 of the training configuration and data.
"""
import os

for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "BLIS_NUM_THREADS"):
    os.environ[_v] = "1"   # one summation order, so one result

import argparse
import hashlib
import json
import subprocess
import sys
import textwrap
import time

import numpy as np

K = 100           # K_RBF_CENTRES
DIM = 300         # K_RBF_DIM
CLASSES = 5
CLASS_NAMES = ["super-ground", "ground", "footline", "obstacle", "super-obstacle"]
RBF_ROWS = (1, 11)
RBF_COLS = (7, 17)
GENERATOR = "scripts/train_weights.py"


def log(msg):
    print("train_weights: " + msg, file=sys.stderr, flush=True)


def die(msg):
    log("error: " + msg)
    sys.exit(1)


def yuv_to_rbf_u8(yuv):
    """(N, 3, 12, 25) int16 Q5.10 windows -> (N, 3, 10, 10) uint8 patches (see the docstring)."""
    p = yuv[:, :, RBF_ROWS[0]:RBF_ROWS[1], RBF_COLS[0]:RBF_COLS[1]].astype(np.int32)
    out = np.empty(p.shape, np.uint8)
    y = p[:, 0]
    out[:, 0] = np.where(y <= 0, 0, np.minimum(255, (y + 4) >> 3))
    uv = p[:, 1:]
    q = np.where(uv >= 0, uv // 4, -((-uv) // 4))          # truncation toward zero (exact here)
    out[:, 1:] = np.clip(q + 128, 0, 255)
    return out


def read_meta(d):
    """meta.json of dataset directory d (lrv-dataset's), or die naming what is wrong."""
    try:
        with open(os.path.join(d, "meta.json")) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        die("%s: not a dataset (meta.json: %s)" % (d, e))


def load_dataset(d):
    meta = read_meta(d)
    ds = {"dir": d, "name": os.path.basename(os.path.normpath(d)), "meta": meta}
    for k in ("yuv_q10", "rbf_u8", "label", "p_q15"):
        path = os.path.join(d, k + ".npy")
        try:
            ds[k] = np.load(path, mmap_mode="r" if k == "yuv_q10" else None)
        except (OSError, ValueError) as e:
            die("%s: %s" % (path, e))
    n = ds["label"].shape[0]
    if ds["rbf_u8"].shape != (n, 3, 10, 10) or ds["yuv_q10"].shape != (n, 3, 12, 25) or ds["p_q15"].shape != (n, 5):
        die("%s: array shapes disagree" % d)
    if n and ds["label"].max() > CLASSES:
        die("%s: label out of range" % d)
    return ds


def kmeanspp(X, k, rng):
    n = X.shape[0]
    xx = np.einsum("ij,ij->i", X, X)
    C = np.empty((k, X.shape[1]))
    C[0] = X[rng.integers(n)]
    d2 = np.maximum(xx - 2.0 * X @ C[0] + C[0] @ C[0], 0.0)
    for j in range(1, k):
        cdf = np.cumsum(d2)
        if cdf[-1] <= 0:
            i = int(rng.integers(n))
        else:
            i = int(np.searchsorted(cdf, rng.random() * cdf[-1], side="right"))
            i = min(i, n - 1)
        C[j] = X[i]
        d2 = np.minimum(d2, np.maximum(xx - 2.0 * X @ C[j] + C[j] @ C[j], 0.0))
    return C


def assign(X, xx, C):
    D = xx[:, None] - 2.0 * X @ C.T + np.einsum("ij,ij->i", C, C)[None, :]
    a = np.argmin(D, axis=1)
    return a, np.maximum(D[np.arange(X.shape[0]), a], 0.0)


def kmeans(X, k, iters, rng):
    xx = np.einsum("ij,ij->i", X, X)
    C = kmeanspp(X, k, rng)
    for it in range(iters):
        a, d = assign(X, xx, C)
        counts = np.bincount(a, minlength=k)
        sums = np.zeros_like(C)
        np.add.at(sums, a, X)
        moved = 0.0
        for j in range(k):
            if counts[j] == 0:
                far = int(np.argmax(d))
                newc = X[far]
                d[far] = 0.0
            else:
                newc = sums[j] / counts[j]
            moved = max(moved, float(np.abs(newc - C[j]).max()))
            C[j] = newc
        log("  k-means iteration %2d/%d: mean d2 %.1f, empty %d, largest centre move %.2f DN"
            % (it + 1, iters, float(d.mean()), int((counts == 0).sum()), moved))
    return C


def exact_d2(X_u8, C_u8, chunk=8192):
    """Nearest u8 centre and its squared distance, in exact integer arithmetic."""
    Ci = C_u8.astype(np.int64)
    cc = (Ci * Ci).sum(1)
    a = np.empty(X_u8.shape[0], np.int64)
    d = np.empty(X_u8.shape[0], np.int64)
    for s in range(0, X_u8.shape[0], chunk):
        Xi = X_u8[s:s + chunk].astype(np.int64)
        D = (Xi * Xi).sum(1)[:, None] - 2 * (Xi @ Ci.T) + cc[None, :]
        a[s:s + chunk] = np.argmin(D, axis=1)
        d[s:s + chunk] = D[np.arange(Xi.shape[0]), a[s:s + chunk]]
    return a, d


def sigmoid(z):
    return 0.5 * (1.0 + np.tanh(0.5 * z))


def round_away(x):
    return np.sign(x) * np.floor(np.abs(x) + 0.5)


def train_w0(F, y, p, cfg):
    """Returns (w[5][100], b[5]) float64: see the docstring."""
    n, m = F.shape
    T = np.zeros((n, CLASSES))
    M = np.ones((n, CLASSES))
    if cfg["target"] == "soft":
        T[np.arange(n), y] = p[np.arange(n), y] / 32768.0
    else:
        T[np.arange(n), y] = 1.0
    for a, b in ((0, 1), (3, 4)):
        M[y == a, b] = 0.0
        M[y == b, a] = 0.0
    counts = np.bincount(y, minlength=CLASSES)
    if cfg["balance"]:
        sw = n / (CLASSES * np.maximum(counts[y], 1))
    else:
        sw = np.ones(n)
    Wt = M * sw[:, None]                      # (n, 5) per-sample, per-regression weight
    norm = Wt.sum(0)
    norm[norm == 0] = 1.0
    W = np.zeros((m, CLASSES))
    b = np.zeros(CLASSES)
    mW, vW = np.zeros_like(W), np.zeros_like(W)
    mb, vb = np.zeros_like(b), np.zeros_like(b)
    lr, l2, b1, b2, eps = cfg["lr"], cfg["l2"], 0.9, 0.999, 1e-8
    for ep in range(1, cfg["epochs"] + 1):
        P = sigmoid(F @ W + b)
        E = (P - T) * Wt / norm                # d loss / d logit
        gW = F.T @ E + l2 * W
        gb = E.sum(0)
        mW = b1 * mW + (1 - b1) * gW
        vW = b2 * vW + (1 - b2) * gW * gW
        mb = b1 * mb + (1 - b1) * gb
        vb = b2 * vb + (1 - b2) * gb * gb
        c1, c2 = 1 - b1 ** ep, 1 - b2 ** ep
        W -= lr * (mW / c1) / (np.sqrt(vW / c2) + eps)
        b -= lr * (mb / c1) / (np.sqrt(vb / c2) + eps)
        if ep == 1 or ep % max(1, cfg["epochs"] // 8) == 0 or ep == cfg["epochs"]:
            Pc = np.clip(P, 1e-12, 1 - 1e-12)
            loss = -(Wt * (T * np.log(Pc) + (1 - T) * np.log(1 - Pc))).sum(0) / norm
            acc = (np.argmax(P, 1) == y).mean()
            log("  W0 epoch %4d/%d: loss per regression %s, arg-max accuracy %.2f%%"
                % (ep, cfg["epochs"], " ".join("%.4f" % v for v in loss), 100 * acc))
    return W.T.copy(), b


def c_array(vals, per_line, indent="    ", fmt="%d"):
    vals = list(vals)
    lines = []
    for i in range(0, len(vals), per_line):
        lines.append(indent + ", ".join(fmt % v for v in vals[i:i + per_line]) + ",")
    return "\n".join(lines)


def banner(fname, what, run, generator=None):
    """The generated files' header comment; generator defaults to this script."""
    def wrapped(text, first, rest):
        return [" * " + ln for ln in textwrap.wrap(text, 96, initial_indent=first, subsequent_indent=rest,
                                                   break_long_words=False, break_on_hyphens=False)]
    lines = ["/* %s - GENERATED by %s; do not edit (regenerate it)." % (fname, generator or GENERATOR), " *"]
    lines += [" * " + w for w in what]
    lines += [" *", " * Training run:"]
    for ds in run["datasets"]:
        lines += wrapped("dataset %s: %d windows, %d labelled (%s), %d unlabelled; logs %s"
                         % (ds["name"], ds["windows"], ds["labelled"],
                            ", ".join("%s %d" % (CLASS_NAMES[c], ds["class"][c + 1]) for c in range(CLASSES)),
                            ds["class"][0], ", ".join(ds["logs"])), "  ", "      ")
    lines += wrapped("configuration: " + json.dumps(run["config"], sort_keys=True), "  ", "      ")
    lines.append(" *   sha256(configuration + data): " + run["sha256"])
    for extra in run.get("extra", []):
        lines += wrapped(extra, "  ", "      ")
    lines.append(" */")
    return "\n".join(lines) + "\n"


def write_outputs(outdir, C_u8, beta_q32, w_q23, b_q23, run):
    files = {}
    sha = run["sha256"]
    rb = "rbf_centres"
    what = ["RBF centres (k-means) and widths beta (Q0.32) for kernels/k_rbf_u8.h: pass",
            "them to k_rbf_model_init(lrv_rbf_centres, lrv_rbf_beta_uq0_32, &model).  Patch",
            "layout and the Q5.10 -> u8 mapping: the docstring of %s." % GENERATOR]
    files[rb + ".h"] = (
        banner(rb + ".h", what, run)
        + "#ifndef LRV_WEIGHTS_RBF_CENTRES_H\n#define LRV_WEIGHTS_RBF_CENTRES_H\n\n"
        + "#include <stddef.h>\n#include <stdint.h>\n\n#include \"k_rbf_u8.h\"\n\n"
        + "#define LRV_RBF_CENTRES_SHA256 \"%s\"\n\n" % sha
        + "extern const uint8_t lrv_rbf_centres[K_RBF_CENTRES][K_RBF_DIM];   /* window order, u8 */\n"
        + "extern const uint32_t lrv_rbf_beta_uq0_32[K_RBF_CENTRES];           /* Q0.32 */\n"
        + "extern const size_t lrv_rbf_centres_size;                        /* bytes of lrv_rbf_centres */\n"
        + "extern const size_t lrv_rbf_beta_uq0_32_size;                       /* bytes of lrv_rbf_beta_uq0_32 */\n\n"
        + "#endif\n")
    body = [banner(rb + ".c", what, run),
            "#include \"rbf_centres.h\"\n\n#include <stdalign.h>\n\n",
            "alignas(16) const uint8_t lrv_rbf_centres[K_RBF_CENTRES][K_RBF_DIM] = {\n"]
    for j in range(K):
        body.append("    { /* centre %d */\n" % j + c_array(C_u8[j], 20, "        ") + "\n    },\n")
    body.append("};\n\nalignas(16) const uint32_t lrv_rbf_beta_uq0_32[K_RBF_CENTRES] = {\n")
    body.append(c_array(beta_q32, 8, fmt="%du") + "\n};\n\n")
    body.append("const size_t lrv_rbf_centres_size = sizeof lrv_rbf_centres;\n")
    body.append("const size_t lrv_rbf_beta_uq0_32_size = sizeof lrv_rbf_beta_uq0_32;\n")
    files[rb + ".c"] = "".join(body)

    wn = "w0_rbf"
    what = ["Default regression weights W0 (Q8.23) of the five logistic regressions",
            "(kernels/k_logreg_s16.h, classes super-ground, ground, footline, obstacle,",
            "super-obstacle) over the RBF features of rbf_centres.c (same training run).",
            "Rule: the docstring of %s." % GENERATOR]
    files[wn + ".h"] = (
        banner(wn + ".h", what, run)
        + "#ifndef LRV_WEIGHTS_W0_RBF_H\n#define LRV_WEIGHTS_W0_RBF_H\n\n"
        + "#include <stddef.h>\n\n#include \"k_logreg_s16.h\"\n\n"
        + "#define LRV_W0_RBF_SHA256 \"%s\"   /* equals LRV_RBF_CENTRES_SHA256 of its centres */\n\n" % sha
        + "extern const k_logreg_weights_t lrv_w0_rbf;   /* Q8.23 */\n"
        + "extern const size_t lrv_w0_rbf_size;          /* bytes of lrv_w0_rbf */\n\n"
        + "#endif\n")
    body = [banner(wn + ".c", what, run), "#include \"w0_rbf.h\"\n\n#include <stdalign.h>\n\n",
            "alignas(16) const k_logreg_weights_t lrv_w0_rbf = {\n    .w = {\n"]
    for c in range(CLASSES):
        body.append("        { /* %s */\n" % CLASS_NAMES[c] + c_array(w_q23[c], 8, "            ") + "\n        },\n")
    body.append("    },\n    .b = { " + ", ".join("%d" % v for v in b_q23) + " },\n};\n\n")
    body.append("const size_t lrv_w0_rbf_size = sizeof lrv_w0_rbf;\n")
    files[wn + ".c"] = "".join(body)

    os.makedirs(outdir, exist_ok=True)
    for name, text in sorted(files.items()):
        with open(os.path.join(outdir, name), "w") as f:
            f.write(text)
    return sorted(files)


def save_npy(path, arr):
    with open(path, "wb") as f:
        np.save(f, arr, allow_pickle=False)


def main():
    ap = argparse.ArgumentParser(
        description="RBF centres (k-means) and default regression weights W0 from lrv-dataset "
                    "directories, written as weights/*.c|h (see the module docstring for every rule).")
    ap.add_argument("datasets", nargs="+", metavar="DATASET_DIR")
    ap.add_argument("--out", default="weights", help="output directory (default weights)")
    ap.add_argument("--bin", default="build/bin", help="where lrv-dataset is (default build/bin)")
    ap.add_argument("--work", default="build/train_work", help="scratch directory (default build/train_work)")
    ap.add_argument("--check", action="store_true",
                    help="write into WORK/check and compare with --out: exit 1 if they differ")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--kmeans-max", type=int, default=20000, help="windows k-means sees (default 20000)")
    ap.add_argument("--kmeans-iters", type=int, default=30)
    ap.add_argument("--beta-floor-d2", type=float, default=300.0)
    ap.add_argument("--epochs", type=int, default=1500)
    ap.add_argument("--lr", type=float, default=0.05)
    ap.add_argument("--l2", type=float, default=1e-4)
    ap.add_argument("--target", choices=("hard", "soft"), default="hard")
    ap.add_argument("--no-balance", action="store_true")
    a = ap.parse_args()
    t_all = time.time()

    dsets = [load_dataset(d) for d in a.datasets]
    names = [d["name"] for d in dsets]
    if len(set(names)) != len(names):
        die("dataset directory names must differ (they name the data in the banner): %s" % names)
    for ds in dsets:
        for lg in ds["meta"].get("logs", []):
            desc = lg.get("description", "")
            toks = desc.split()
            if "seed" in toks and toks.index("seed") + 1 < len(toks):
                s = toks[toks.index("seed") + 1]
                if s.isdigit() and int(s) >= 9000:
                    die("%s: log %s is a held-out world (seed %s): never train on it" % (ds["dir"], lg["name"], s))
    cfg = {"seed": a.seed, "kmeans_max": a.kmeans_max, "kmeans_iters": a.kmeans_iters,
           "beta_floor_d2": a.beta_floor_d2, "epochs": a.epochs, "lr": a.lr, "l2": a.l2, "target": a.target,
           "balance": not a.no_balance, "k": K, "rbf_rows": list(RBF_ROWS), "rbf_cols": list(RBF_COLS),
           "optimizer": "full-batch adam(0.9,0.999,1e-8)", "datasets": names}
    h = hashlib.sha256(json.dumps(cfg, sort_keys=True).encode())
    X_parts, lab_parts, p_parts = [], [], []
    summary = []
    for ds in dsets:
        n = ds["label"].shape[0]
        mine = np.empty((n, 3, 10, 10), np.uint8)
        for s in range(0, n, 16384):
            mine[s:s + 16384] = yuv_to_rbf_u8(np.asarray(ds["yuv_q10"][s:s + 16384]))
        bad = int((mine != ds["rbf_u8"]).any(axis=(1, 2, 3)).sum())
        if bad:
            die("%s: %d patches differ between lrv-dataset's rbf_u8 and this script's mapping" % (ds["dir"], bad))
        for k in ("rbf_u8", "label", "p_q15"):
            h.update(ds["name"].encode() + b"\0" + k.encode() + b"\0")
            h.update(np.ascontiguousarray(ds[k]).tobytes())
        X_parts.append(ds["rbf_u8"].reshape(n, DIM))
        lab_parts.append(ds["label"].astype(np.int64))
        p_parts.append(ds["p_q15"].astype(np.int64))
        cls = np.bincount(ds["label"], minlength=CLASSES + 1)
        summary.append({"name": ds["name"], "windows": int(n), "labelled": int(n - cls[0]),
                        "class": [int(v) for v in cls], "logs": [lg["name"] for lg in ds["meta"].get("logs", [])]})
        log("dataset %s: %d windows, %s; logs %s; u8 mapping matches lrv-dataset on every patch"
            % (ds["name"], n, " ".join("%s %d" % (nm, v) for nm, v in zip(["none"] + CLASS_NAMES, cls)),
               ", ".join(summary[-1]["logs"])))
    sha = h.hexdigest()
    X_u8 = np.concatenate(X_parts)
    labels = np.concatenate(lab_parts)
    P = np.concatenate(p_parts)
    N = X_u8.shape[0]
    if N < K:
        die("only %d windows: k-means needs at least %d" % (N, K))
    log("%d windows in all, %d labelled; training hash %s" % (N, int((labels > 0).sum()), sha))

    # ---- k-means ----------------------------------------------------------
    rng = np.random.default_rng(a.seed)
    t0 = time.time()
    if N > a.kmeans_max:
        idx = np.sort(rng.choice(N, a.kmeans_max, replace=False))
    else:
        idx = np.arange(N)
    log("k-means: %d centres on %d of %d patches, %d iterations, seed %d" % (K, len(idx), N, a.kmeans_iters, a.seed))
    C = kmeans(X_u8[idx].astype(np.float64), K, a.kmeans_iters, rng)
    C_u8 = np.clip(np.floor(C + 0.5), 0, 255).astype(np.uint8)
    assign_all, d2_all = exact_d2(X_u8, C_u8)
    cnt = np.bincount(assign_all, minlength=K)
    sums = np.bincount(assign_all, weights=d2_all.astype(np.float64), minlength=K)
    s_j = np.where(cnt > 0, sums / np.maximum(cnt, 1), a.beta_floor_d2)
    s_j = np.maximum(s_j, a.beta_floor_d2)
    beta = 1.0 / s_j
    beta_q32 = np.clip(np.floor(beta * 2.0 ** 32 + 0.5), 1, 2 ** 32 - 1).astype(np.uint32)
    t_km = time.time() - t0
    log("k-means: %.1f s; windows per centre %d..%d (median %d), rms distance per dimension %.1f..%.1f DN, "
        "beta %.3g..%.3g" % (t_km, cnt.min(), cnt.max(), int(np.median(cnt)), np.sqrt(s_j.min() / DIM),
                             np.sqrt(s_j.max() / DIM), beta.min(), beta.max()))

    # ---- features by the C kernel -------------------------------------------
    os.makedirs(a.work, exist_ok=True)
    cpath, bpath = os.path.join(a.work, "rbf_centres_u8.npy"), os.path.join(a.work, "rbf_beta_q32.npy")
    save_npy(cpath, C_u8)
    save_npy(bpath, beta_q32.astype("<u4"))
    exe = os.path.join(a.bin, "lrv-dataset")
    if not os.access(exe, os.X_OK):
        die("%s not found (build it first)" % exe)
    t0 = time.time()
    feats = []
    for ds in dsets:
        fpath = os.path.join(a.work, ds["name"] + ".feat_rbf.npy")
        r = subprocess.run([exe, "--features-rbf", cpath, bpath, os.path.join(ds["dir"], "rbf_u8.npy"), "-o", fpath],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
        if r.returncode:
            die("lrv-dataset --features-rbf failed on %s: %s" % (ds["dir"], r.stderr.strip()))
        f = np.load(fpath)
        if f.shape != (ds["label"].shape[0], K) or f.dtype != np.int16:
            die("%s: unexpected feature array %s %s" % (fpath, f.dtype, f.shape))
        feats.append(f)
    F_q14 = np.concatenate(feats)
    t_feat = time.time() - t0
    chk = np.arange(0, N, max(1, N // 2000))
    Xc = X_u8[chk].astype(np.int64)
    Ci = C_u8.astype(np.int64)
    d2 = (Xc * Xc).sum(1)[:, None] - 2 * Xc @ Ci.T + (Ci * Ci).sum(1)[None, :]
    ref = np.exp(-(beta_q32.astype(np.float64) / 2.0 ** 32)[None, :] * d2) * 16384.0
    err = np.abs(F_q14[chk].astype(np.float64) - ref)
    log("features: k_rbf_u8 on %d patches in %.1f s; against float exp on %d: max %.3f LSB, mean %.3f LSB of Q1.14; "
        "mean feature %.3f, windows' largest feature median %.3f"
        % (N, t_feat, len(chk), err.max(), err.mean(), F_q14.mean() / 16384, np.median(F_q14.max(1)) / 16384))
    if err.max() > 0.64:
        die("k_rbf_u8 features are %.3f LSB from the float model (bound 0.63)" % err.max())

    # ---- W0 -----------------------------------------------------------------
    sel = labels > 0
    y = labels[sel] - 1
    F = F_q14[sel].astype(np.float64) / 16384.0
    counts = np.bincount(y, minlength=CLASSES)
    if (counts == 0).any():
        log("warning: no labelled window of class(es) %s" % [CLASS_NAMES[c] for c in range(CLASSES) if not counts[c]])
    log("W0: %d labelled windows (%s), %d epochs full-batch Adam lr %g, L2 %g, %s targets, %s"
        % (len(y), " ".join("%s %d" % (CLASS_NAMES[c], counts[c]) for c in range(CLASSES)), a.epochs, a.lr, a.l2,
           a.target, "class-balanced" if not a.no_balance else "unweighted"))
    t0 = time.time()
    w, b = train_w0(F, y, P[sel], {"epochs": a.epochs, "lr": a.lr, "l2": a.l2, "target": a.target,
                                   "balance": not a.no_balance})
    t_w0 = time.time() - t0
    lim = float(1 << 30)
    w_q23 = np.clip(round_away(w * 2.0 ** 23), -lim, lim).astype(np.int64)
    b_q23 = np.clip(round_away(b * 2.0 ** 23), -lim, lim).astype(np.int64)
    nclamp = int((np.abs(w_q23) >= lim).sum() + (np.abs(b_q23) >= lim).sum())
    Pq = sigmoid(F @ (w_q23.T / 2.0 ** 23) + b_q23 / 2.0 ** 23)
    pred = np.argmax(Pq, 1)
    per = [float((pred[y == c] == c).mean()) if counts[c] else float("nan") for c in range(CLASSES)]
    overall = float((pred == y).mean())
    balanced = float(np.nanmean(per))
    lethal = np.isin(pred, (2, 3, 4)) == np.isin(y, (2, 3, 4))
    log("W0: %.1f s; |w| max %.3f, |b| max %.3f, %d clamped at +-128" % (t_w0, np.abs(w).max(), np.abs(b).max(), nclamp))
    log("W0 training accuracy (arg-max of the 5 regressions, quantised weights): overall %.2f%%, class-balanced "
        "%.2f%%, binarised lethal/traversable %.2f%%" % (100 * overall, 100 * balanced, 100 * lethal.mean()))
    for c in range(CLASSES):
        log("  %-15s %6d windows  %.2f%% correct" % (CLASS_NAMES[c], counts[c], 100 * per[c]))
    conf = np.zeros((CLASSES, CLASSES), np.int64)
    np.add.at(conf, (y, pred), 1)
    log("  confusion (rows label, cols predicted): " + " | ".join(" ".join("%d" % v for v in r) for r in conf))

    run = {"datasets": summary, "config": cfg, "sha256": sha,
           "extra": ["k-means: %d of %d windows; W0 training accuracy per class: %s"
                     % (len(idx), N, ", ".join("%s %.1f%%" % (CLASS_NAMES[c], 100 * per[c]) for c in range(CLASSES)))]}
    out = os.path.join(a.work, "check") if a.check else a.out
    names_out = write_outputs(out, C_u8, beta_q32, w_q23, b_q23, run)
    log("wrote %s in %.1f s total" % (", ".join(os.path.join(out, n) for n in names_out), time.time() - t_all))
    if a.check:
        diff = []
        for n in names_out:
            try:
                with open(os.path.join(a.out, n)) as f1, open(os.path.join(out, n)) as f2:
                    if f1.read() != f2.read():
                        diff.append(n)
            except OSError:
                diff.append(n)
        if diff:
            log("check: %s differ from %s" % (", ".join(diff), a.out))
            return 1
        log("check: %s is what this data and configuration give" % a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""train_conv.py - the convolutional feature extractor's weights (a first,
supervised training run) and the default regression weights W0 over its
features, from datasets written by lrv-dataset, as weights/*.c|h.

usage: scripts/train_conv.py DATASET_DIR... [--method sup|ae|ae-ft|drlim|drlim-ft]
                             [--out weights] [--tests tests]
                             [--bin build/bin] [--work build/train_work/conv]
                             [--check] [options]

--method (issue 6: one architecture, several ways to learn it):
  sup    (default) supervised, as described below; writes conv_sup.c|h
         (lrv_conv_sup), w0_conv.c|h (lrv_w0_conv), golden_conv_sup.h.
  ae     a layer-wise convolutional auto-encoder, no labels in the
         extractor: layer 1 (the three per-channel Conv2d(1, n, (7, 6)) +
         hardtanh) with a decoder of three ConvTranspose2d(n, 1, (7, 6))
         back to the 3x12x25 window, mean squared error against the window
         standardised per channel (mean and rms of 8192 training windows, so
         U and V weigh like Y), --ae-epochs1 passes; then layer 2 (the masked
         369-kernel Conv2d(20, 100, (6, 5)) + hardtanh) on the pooled
         layer-1 maps of the frozen layer 1, decoder ConvTranspose2d(100, 20,
         (6, 5)), mean squared error against those maps, --ae-epochs2
         passes.  Data: every window (labelled or not) of the training logs;
         the validation logs' windows give the reported reconstruction
         errors.  AdamW (--ae-lr, --ae-wd), lr cosine per layer, mirroring
         as below, weights kept in the int8 box of the fixed scales after
         every step; exported by rounding (no quantisation-aware stage, which
         would need labels) at the finest scales that hold the trained
         weights (never coarser than --w1-frac, --w2-frac: layer 2's weights
         come out small).  The temporary 5-way layer (for the progress
         lines and the decision-change figures only) is trained alone on the
         frozen features for --probe-epochs.  Writes conv_ae.c|h (lrv_conv_ae),
         w0_conv_ae.c|h (lrv_w0_conv_ae), golden_conv_ae.h.
  ae-ft  the ae pre-training (same options, same result), then stages 1
         and 2 exactly as sup from those weights (a fresh temporary 5-way
         layer; --epochs defaults to 8 here).  Writes conv_ae_ft.c|h
         (lrv_conv_ae_ft), w0_conv_ae_ft.c|h, golden_conv_ae_ft.h.
  drlim  DrLIM (Hadsell et al., seed chapter 2), no labels in the extractor:
         the 100 features G(x) of the same network trained as a siamese
         network (both branches one set of weights) on pairs of windows,
         contrastive loss of seed eq. 2.4 with the seed's convention
             L = (1 - Y) 1/2 D^2 + Y 1/2 max(0, m - D)^2,
             D = ||G(x1) - G(x2)||_2,
         Y = 0 for a similar pair (co-located: pairs_similar.npy 1), Y = 1
         for a dissimilar one (pairs_similar 0), averaged over mini-batches
         of --batch pairs (each pair's two windows go through one batched
         forward pass).  Margin --margin 5: the features lie in [-1, 1]^100,
         so D <= 20; m = 5 = sqrt(100) / 2 lets a dissimilar pair stop
         pushing once its features differ by 0.5 rms per feature (a quarter
         of their range), which the network can reach without saturating
         its hardtanh (a saturated feature carries no gradient, and
         tests/lrv_conv_weights_suite.h wants fewer than 3/4 saturated); m = 10
         would ask for 1.0 rms, features at opposite ends on average.
         Measured (validation, seed 3): m = 10 left 57% of the features
         saturated and a weaker temporary layer (39.0% class-balanced
         against 41.5% at m = 5); m = 2.5 about the same (42.5%, 41%
         saturated).  (Those three with --drlim-wd 1e-4.)  The
         weight decay is strong (--drlim-wd 0.1, decoupled: each step
         shrinks the weights by lr * 0.1) because many "dissimilar" pairs
         (> 5 m apart) look alike, so the contrastive term never stops
         pushing and, with the 1e-4 of the other stages, the weights grow
         until the hardtanh saturates: 32% of the DrLIM features and 61% of
         the drlim-ft ones ended at +-1 (the tests want fewer than half of
         the golden features).  Measured, --drlim-wd 1e-4, 0.1, 0.2, 0.5, 2:
         DrLIM features saturated 32%, 26%, 19%, 16%, 6%; its temporary
         layer 41.5%, 42.6%, 41.9%, 41.8% class-balanced; W0 over its
         features 43.1%, 44.9%, 44.9%, 44.3%; W0's decision on the float
         model's features against the kernel's changed on 4.4%, 5.9%,
         10.5%, 8.7% of the validation windows (no quantisation-aware
         stage: the stored weights' rounding, mostly layer 1's on Y's
         ~1.0 mean, moves the features by 0.005-0.008 on average);
         drlim-ft saturated 61%, 46%, -, 33%, 54% and scored 53.9%,
         56.0%, -, 54.5%, 54.8% class-balanced.  drlim-ft's saturation is
         inherited from the DrLIM start, not from its DrLIM saturation
         (--drlim-lr 3e-4: DrLIM 11%, drlim-ft 58%) nor from the length of
         the fine-tuning (--epochs 2, 4, 8: 40%, 42%, 46%; 51.4%, 53.7%,
         56.0% class-balanced): about 10 of the 100 DrLIM features are
         dead (saturated on >= 95% of the windows, so no gradient), and
         drlim-ft stays at 40-60% (the tests first allowed half, now 3/4).
         Pairs: pairs.npy / pairs_similar.npy of every dataset
         (lrv-dataset --pairs N: co-located windows, world points within
         --pair-radius of each other by the measured pose, frames >= 1 s
         apart, and as many pairs > 5 m apart; both windows always of one
         log, so of one world); a pair is validation when its log is of
         world seed --val-seed, else training; a pair with a window of a
         held-out world (seed >= 9000) is refused as windows are; DrLIM
         without pairs is refused.  --drlim-epochs passes over the training
         pairs in an order drawn from the seed, AdamW (--drlim-lr 1e-3,
         --drlim-wd 0.1; weights and biases), lr cosine, a pair mirrored
         left-right as a whole with probability 1/2 (both views of the
         mirrored world; --no-flip: never), weights kept in the int8 box of
         the fixed scales after every step, then exported as ae (no
         quantisation-aware stage; the finest scales holding the weights,
         never coarser than --w1-frac, --w2-frac); the temporary 5-way layer
         alone over the frozen features for --probe-epochs, as ae.
         Progress per epoch: the contrastive loss on the training pairs
         (running, and on a fixed 8192 of them) and on the validation
         pairs, the mean D of similar and of dissimilar pairs, the share of
         (similar, dissimilar) couples ordered correctly (D similar < D
         dissimilar, ties half: the ROC area) and the class-balanced
         accuracy of the rule "D < m/2 -> similar"; at the end the same on
         the C kernel's features.  Writes conv_drlim.c|h (lrv_conv_drlim),
         w0_conv_drlim.c|h (lrv_w0_conv_drlim), golden_conv_drlim.h.
  drlim-ft  the drlim pre-training (same options, same result), then stages
         1 and 2 exactly as sup from those weights (--epochs 8 by default, as
         ae-ft).  Writes conv_drlim_ft.c|h (lrv_conv_drlim_ft),
         w0_conv_drlim_ft.c|h, golden_conv_drlim_ft.h.
The golden headers of every method use the same identifiers (GOLDEN_CONV_N,
golden_conv_windows, ...; only the include guard differs), so one test source
can be built against any of them.  --work defaults to build/train_work/conv
(sup) and build/train_work/conv_<ae|ae_ft|drlim|drlim_ft>.  The configuration
hashed for sup is unchanged (no "method" key), so sup's outputs are those of
the script before --method existed; pairs.npy enters the hash of drlim and
drlim-ft only, so adding pairs to a dataset changes neither sup's nor ae's
outputs.

Pairs data (`make weights`): the datasets carry their pairs themselves,
lrv-dataset's other files being unchanged by --pairs (checked with cmp).
The 16-frame logs (build/datasets, build/datasets_conv: DATASET_ARGS
"--pairs 2000 --pair-radius 1", 1 m giving ~7 times the co-located
candidates of 0.5 m) see a spot twice mostly 1-2 s apart at nearly the same
range (range ratio median 1.005; 0.9% of the pairs in different pyramid
rows): an 8 s log at <= 1.2 m/s seldom sees a spot from 20 m and again from
10 m.  So `make weights` adds 48-frame logs of seeds 13 and 14
(build/datasets_long, "--pairs 8000 --pair-radius 1 --pair-min-dt 3"):
there 94-97% of the co-located pairs are in different pyramid rows, range
ratio median 1.65-2.05 (90th percentile 2.2-3.4), the near-to-far change
DrLIM is meant to learn invariance to.  Every method trains on the same
dataset list (the long logs' labelled windows too).  Earlier, on the 8000
short-log pairs a dataset: all pairs (no cap: ~290k training pairs instead
of ~127k, 2 epochs, --drlim-wd 1e-4) gave the temporary layer 42.1% against
41.5% and more saturation (44%), at twice the time.

Runs with Debian's /usr/bin/python3, numpy and python3-torch (CPU).
Deterministic: the same datasets and options give byte-identical files on
the same machine and library versions (torch.manual_seed and a torch
Generator for every random choice, one thread, use_deterministic_algorithms,
BLAS pinned to one thread, a fixed order of mini-batches; no clock, path or
host name reaches the output; dataset names are the last two components of
their directories).  --check regenerates into WORK/check and fails if the
outputs differ.  A different CPU (another oneDNN/BLAS code path) may round
differently and so train different weights: --check says so.

Network (kernels/k_convfeat_s16.h, whose header is the specification): input
x[N, 3, 12, 25], the windows of yuv_q10.npy as real values (q / 1024, exact);
layer 1 three Conv2d(1, n, (7, 6)), n = 8, 6, 6 on Y, U, V, concatenated;
Hardtanh(-1, 1); MaxPool2d((1, 4)); layer 2 Conv2d(20, 100, (6, 5)) whose
weight is multiplied by the 0/1 mask of k_convfeat_table (parsed from
kernels/k_convfeat_s16.c); Hardtanh(-1, 1) -> the 100 features.  For this
supervised run only, a temporary output layer Linear(100, 5) and softmax
cross-entropy over the five classes (super-ground, ground, footline,
obstacle, super-obstacle = label - 1), class-balanced (class c weighs
n / (5 n_c)).  The output layer is not exported; the features are.

Data.  Labelled windows only.  A window's world seed is that of its log
(meta.json "logs"[frame_id[frame_index][0]].description "... seed S ...");
windows of seed --val-seed (default 3) are the validation split, the rest
train.  Logs of held-out worlds (seed >= 9000) are refused.  `make weights`
passes the datasets of training seeds 1..3 (build/datasets, which
train_weights.py uses too) and 4..12 (build/datasets_conv, made by
SEEDS="4 ... 12" scripts/make_datasets.sh): going from 20k to 74k to 118k
training windows raised the validation figures each time.

Training.  The power-of-two scales are fixed first (--w1-frac 9, --w2-frac
7: w1 in [-128, 127] / 512, w2 in [-128, 127] / 128) and every weight is
projected into its scale's int8 range after every step, so the float network
is trained inside what the kernel can store (int8 with one scale per layer
is coarse: U and V are ~0.03 rms, Y ~1 +- 0.12, and a layer-1 sum of 42 taps
amplified by up to ~100 layer-2 taps makes layer-1 rounding the main error;
measured, see the banner).  w1_frac 9 was chosen on the validation split of
the first run: 8 gave 0.7 points less class-balanced accuracy and 3.5
times the error of quantising the stage-1 network, 10 (|w1| <= 1/8) 2.7
points less.  --w1-frac auto --w2-frac auto instead trains
unconstrained and takes the largest f in 4..15 (0..15) with round(max|w|
2^f) <= 127 from the stage-1 weights.  Stage 1 (float): --epochs passes of
AdamW (--lr, --wd; weights, biases and the output layer alike) over
mini-batches of --batch in an order drawn from the seed, learning rate
cosine from --lr to 0 by epoch; each window is mirrored left-right with
probability 1/2 (--no-flip: never; the terrain classes do not depend on left
and right).  Stage 2 (quantisation-aware): --qat-epochs passes (lr cosine
from --qat-lr) in which the forward pass uses fake-quantised weights (clamp
to [-128, 127] / 2^frac, round ties away from zero, straight-through
gradient) and biases (2^-(10 + w1_frac), 2^-(14 + w2_frac)), and rounds
every layer-1 and layer-2 value to Q1.14 (straight-through) before the
hardtanh clamp, which is the kernel's saturation.  The float weights at the
end (the latent weights of stage 2) are "the trained float weights" below;
the network the robot runs is their rounding.

Export (k_convfeat_weights_t): w1[m][i][j] = round(w1 2^w1_frac),
b1[m] = round(b1 2^(10 + w1_frac)), w2[t][i][j] = round(w2[o, m] 2^w2_frac)
for table entry t = {m, o}, b2[o] = round(b2 2^(14 + w2_frac)), round ties
away from zero; biases are checked against K_CONVFEAT_BIAS_MAX.

Features.  Three computations of the 100 features, compared:
  float model    the trained float weights, float64, no quantisation (what
                 k_convfeat_s16_ref computes: the ref weights in
                 tests/golden_conv_sup.h)
  integer model  this script's exact model of k_convfeat_s16: int32
                 accumulators (exact in float64), max pooling on the
                 layer-1 accumulators, then round(acc / 2^shift) ties away
                 from zero and clamp to +-16384
  C kernel       `lrv-dataset --features-conv` runs k_convfeat_s16 itself on
                 every window of each yuv_q10.npy (the weights go to it as
                 WORK/conv_sup.bin; layout in lrv-dataset --help).
The integer model must equal the C kernel exactly on every labelled window
(else this script fails).  Reported on the validation windows, against the C
kernel's features: max and mean absolute error (1.0 = 16384 LSB) and the
share of windows whose 5-way arg-max of the temporary output layer changes,
for three float models: the trained float weights; the stored weights as
reals (int / 2^frac: only the kernel's own rounding differs); and the
stage-1 float network quantised without stage 2 (post-training
quantisation, what stage 2 is for).

W0 (k_logreg_s16.h) is trained exactly as scripts/train_weights.py trains
it (its train_w0: modified one-against-the-rest, class-balanced, full-batch
Adam, float64, --w0-epochs, --w0-lr, --w0-l2, hard targets) on the C
kernel's features (Q1.14 / 16384) of the training split, stored Q8.23 with
ties away from zero, clamped to +-128.0.  Its accuracy (arg-max of the five
regressions, stored weights) is reported on both splits.

Scratch files in WORK: conv_sup.bin (the weights for lrv-dataset), the C
kernel's features of each dataset (*.feat_conv.npy) and conv_float.npz (the
trained float weights, the integers, the stage-1 weights).

Outputs: weights/conv_sup.c|h (lrv_conv_sup, a k_convfeat_weights_t),
weights/w0_conv.c|h (lrv_w0_conv, a k_logreg_weights_t), `alignas(16)
const`, each with a size symbol and a banner (this script, datasets,
configuration, SHA-256 of configuration + data, validation accuracies,
scales, float-vs-fixed error), and tests/golden_conv_sup.h for
tests/test_conv_weights.c: a few validation windows (one per class, then
random ones, chosen by the seed), their C-kernel features, their float-model
features, the float weights as a k_convfeat_weights_ref_t, the bound on the
float-vs-fixed error and the W0 logits and arg-max of those windows.
"""
import os

for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "BLIS_NUM_THREADS"):
    os.environ[_v] = "1"   # one summation order, so one result

import argparse
import hashlib
import json
import re
import struct
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import train_weights as tw   # noqa: E402  (W0 training, rounding, C and banner helpers)

try:
    import torch               # noqa: E402
    import torch.nn.functional as Fn   # noqa: E402
except ImportError:
    print("train_conv: error: PyTorch is missing (Debian python3-torch: make deps-train)", file=sys.stderr)
    sys.exit(1)

GENERATOR = "scripts/train_conv.py"
CLASSES = 5
CLASS_NAMES = tw.CLASS_NAMES
NF = 100          # K_CONVFEAT_FEATURES
MAPS1 = 20
K1 = (7, 6)
K2 = (6, 5)
NK2 = 369         # K_CONVFEAT_KERNELS2
GROUPS = (8, 6, 6)
ONE = 16384       # K_CONVFEAT_ONE
BIAS_MAX = 1 << 30
CONV_MAGIC = b"LRVCONV1"
KERNEL_SRC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "kernels", "k_convfeat_s16.c")
DRLIM_EPOCHS = 3
DRLIM_MARGIN = 5.0
DRLIM_WD = 0.1
PAIRS_ARGS = "--pairs 8000 --pair-radius 1"     # the lrv-dataset options of the default run's pairs (docstring)


def log(msg):
    print("train_conv: " + msg, file=sys.stderr, flush=True)


def die(msg):
    log("error: " + msg)
    sys.exit(1)


def read_table(path):
    """k_convfeat_table from the kernel's source: (369, 2) {input map, output}."""
    try:
        with open(path) as f:
            src = f.read()
    except OSError as e:
        die("cannot read %s: %s" % (path, e))
    m = re.search(r"k_convfeat_table\s*\[K_CONVFEAT_KERNELS2\]\s*\[2\]\s*=\s*\{(.*?)\n\};", src, re.S)
    if not m:
        die("%s: no k_convfeat_table" % path)
    tab = np.array([[int(a), int(b)] for a, b in re.findall(r"\{\s*(\d+)\s*,\s*(\d+)\s*\}", m.group(1))], np.int64)
    if tab.shape != (NK2, 2) or (np.diff(tab[:, 1] * 64 + tab[:, 0]) <= 0).any():
        die("%s: k_convfeat_table is not %d sorted entries" % (path, NK2))
    return tab


def log_seed(desc):
    toks = desc.split()
    if "seed" in toks and toks.index("seed") + 1 < len(toks) and toks[toks.index("seed") + 1].isdigit():
        return int(toks[toks.index("seed") + 1])
    return -1


def load_dataset(d):
    meta = tw.read_meta(d)
    parts = os.path.normpath(os.path.abspath(d)).split(os.sep)
    ds = {"dir": d, "name": "/".join(parts[-2:]), "meta": meta}
    for k in ("yuv_q10", "label", "p_q15", "frame_index", "frame_id"):
        path = os.path.join(d, k + ".npy")
        try:
            ds[k] = np.load(path)
        except (OSError, ValueError) as e:
            die("%s: %s" % (path, e))
    n = ds["label"].shape[0]
    if (ds["yuv_q10"].shape != (n, 3, 12, 25) or ds["yuv_q10"].dtype != np.int16 or ds["p_q15"].shape != (n, 5)
            or ds["frame_index"].shape != (n,) or ds["frame_id"].ndim != 2 or ds["frame_id"].shape[1] != 5):
        die("%s: array shapes disagree" % d)
    if n and ds["label"].max() > CLASSES:
        die("%s: label out of range" % d)
    logs = meta.get("logs", [])
    seeds = np.array([log_seed(lg.get("description", "")) for lg in logs], np.int64)
    for lg, s in zip(logs, seeds):
        if s >= 9000:
            die("%s: log %s is a held-out world (seed %d): never train on it" % (d, lg["name"], s))
    li = ds["frame_id"][ds["frame_index"], 0]
    if n and (li.min() < 0 or li.max() >= len(logs)):
        die("%s: frame_id names a log meta.json does not list" % d)
    ds["seed"] = seeds[li] if n else np.zeros(0, np.int64)
    ds["log_index"] = li
    pp, ps = os.path.join(d, "pairs.npy"), os.path.join(d, "pairs_similar.npy")
    if os.path.exists(pp) or os.path.exists(ps):
        try:
            P, Sim = np.load(pp), np.load(ps)
        except (OSError, ValueError) as e:
            die("%s: pairs: %s" % (d, e))
        if (P.ndim != 2 or P.shape[1] != 2 or P.dtype != np.int32 or Sim.shape != (P.shape[0],)
                or Sim.dtype != np.uint8):
            die("%s: pairs.npy must be int32 (M, 2) and pairs_similar.npy uint8 (M,)" % d)
        if len(P) and (P.min() < 0 or P.max() >= n or (P[:, 0] >= P[:, 1]).any() or Sim.max() > 1):
            die("%s: pairs.npy names rows outside the window arrays (or i >= j), or pairs_similar is not 0/1" % d)
        if len(P):
            s1, s2 = ds["seed"][P[:, 0]], ds["seed"][P[:, 1]]
            if (s1 >= 9000).any() or (s2 >= 9000).any():
                die("%s: a pair has a window of a held-out world (seed >= 9000): never train on it" % d)
            if (li[P[:, 0]] != li[P[:, 1]]).any():
                die("%s: a pair joins windows of two logs (two worlds' coordinates are unrelated)" % d)
        ds["pairs"], ds["pairs_similar"] = P, Sim
    return ds


# ---- the network -------------------------------------------------------------

def round_away_t(x):
    return torch.sign(x) * torch.floor(torch.abs(x) + 0.5)


def ste(x, q):
    """q in the forward pass, the gradient of x in the backward one."""
    return x + (q - x).detach()


class ConvNet(torch.nn.Module):
    def __init__(self, mask):
        super().__init__()
        self.c1 = torch.nn.ModuleList([torch.nn.Conv2d(1, n, K1) for n in GROUPS])
        self.c2 = torch.nn.Conv2d(MAPS1, NF, K2)
        self.head = torch.nn.Linear(NF, CLASSES)
        self.register_buffer("mask", mask)
        self.fracs = None          # (w1_frac, w2_frac): the box project() keeps the weights in
        self.qat = False           # fake-quantised forward pass

    def w1(self):
        return torch.cat([c.weight for c in self.c1], 0)

    def b1(self):
        return torch.cat([c.bias for c in self.c1], 0)

    def qparams(self):
        w1, b1, w2, b2 = self.w1(), self.b1(), self.c2.weight * self.mask, self.c2.bias
        if not self.qat:
            return w1, b1, w2, b2
        f1, f2 = self.fracs
        s1, s2 = 2.0 ** f1, 2.0 ** f2
        w1c = torch.clamp(w1, -128 / s1, 127 / s1)
        w2c = torch.clamp(w2, -128 / s2, 127 / s2)
        return (ste(w1c, round_away_t(w1c * s1) / s1), ste(b1, round_away_t(b1 * 2.0 ** (10 + f1)) / 2.0 ** (10 + f1)),
                ste(w2c, round_away_t(w2c * s2) / s2), ste(b2, round_away_t(b2 * 2.0 ** (14 + f2)) / 2.0 ** (14 + f2)))

    def features1(self, x):
        """Layer 1 before its hardtanh, float weights (the auto-encoder's encoder)."""
        w1, b1 = self.w1(), self.b1()
        return torch.cat([Fn.conv2d(x[:, c:c + 1], w1[o:o + n], b1[o:o + n])
                          for c, (o, n) in enumerate(zip((0, 8, 14), GROUPS))], 1)

    def features(self, x):
        w1, b1, w2, b2 = self.qparams()
        a = torch.cat([Fn.conv2d(x[:, c:c + 1], w1[o:o + n], b1[o:o + n])
                       for c, (o, n) in enumerate(zip((0, 8, 14), GROUPS))], 1)
        if self.qat:
            a = ste(a, round_away_t(a * ONE) / ONE)
        a = Fn.max_pool2d(Fn.hardtanh(a), (1, 4))
        a = Fn.conv2d(a, w2, b2)
        if self.qat:
            a = ste(a, round_away_t(a * ONE) / ONE)
        return Fn.hardtanh(a).flatten(1)

    def forward(self, x):
        return self.head(self.features(x))

    @torch.no_grad()
    def project(self):
        """Keeps the float weights inside the range their scale can store."""
        f1, f2 = self.fracs
        for c in self.c1:
            c.weight.clamp_(-128 / 2.0 ** f1, 127 / 2.0 ** f1)
        self.c2.weight.clamp_(-128 / 2.0 ** f2, 127 / 2.0 ** f2)


def pick_frac(wmax, lo, hi):
    """Largest f in lo..hi with round(wmax 2^f) <= 127 (lo if none)."""
    for f in range(hi, lo - 1, -1):
        if np.floor(wmax * 2.0 ** f + 0.5) <= 127:
            return f
    return lo


def scores(pred, y):
    per = [float((pred[y == c] == c).mean()) if (y == c).any() else float("nan") for c in range(CLASSES)]
    return {"acc": float((pred == y).mean()), "balanced": float(np.nanmean(per)),
            "lethal": float((np.isin(pred, (2, 3, 4)) == np.isin(y, (2, 3, 4))).mean()), "per": per}


def fmt_scores(s):
    return "5-way %.2f%% (class-balanced %.2f%%), binarised lethal/traversable %.2f%%" % (
        100 * s["acc"], 100 * s["balanced"], 100 * s["lethal"])


@torch.no_grad()
def predict(net, X, idx, chunk=4096):
    net.eval()
    out = [net(X[idx[i:i + chunk]]).argmax(1) for i in range(0, len(idx), chunk)]
    net.train()
    return torch.cat(out).numpy() if out else np.zeros(0, np.int64)


class Trainer:
    def __init__(self, net, X, Y, tr, va, cfg):
        self.net, self.X, self.Y, self.tr, self.va, self.cfg = net, X, Y, tr, va, cfg
        self.g = torch.Generator()
        self.g.manual_seed(cfg["seed"])
        counts = torch.bincount(Y[tr], minlength=CLASSES).double()
        self.cw = (len(tr) / (CLASSES * torch.clamp(counts, min=1))).float()
        self.sub = tr[::max(1, len(tr) // 8192)]      # a fixed share of the training windows, for the progress lines

    def run(self, stage, epochs, lr, wd, params=None):
        net, X, Y, tr, cfg = self.net, self.X, self.Y, self.tr, self.cfg
        opt = torch.optim.AdamW(net.parameters() if params is None else params, lr=lr, weight_decay=wd)
        for ep in range(epochs):
            t0 = time.time()
            for pg in opt.param_groups:
                pg["lr"] = lr * 0.5 * (1.0 + np.cos(np.pi * ep / epochs))
            perm = tr[torch.randperm(len(tr), generator=self.g)]
            flip = torch.rand(len(perm), generator=self.g) < 0.5
            tot = 0.0
            for i in range(0, len(perm), cfg["batch"]):
                b = perm[i:i + cfg["batch"]]
                x = X[b]
                if cfg["flip"]:
                    x = torch.where(flip[i:i + cfg["batch"], None, None, None], x.flip(3), x)
                loss = Fn.cross_entropy(net(x), Y[b], weight=self.cw)
                opt.zero_grad()
                loss.backward()
                opt.step()
                if net.fracs is not None:
                    net.project()
                tot += float(loss) * len(b)
            st = scores(predict(net, X, self.sub), Y[self.sub].numpy())
            sv = scores(predict(net, X, self.va), Y[self.va].numpy())
            log("  %s epoch %2d/%d: loss %.4f; train (%d windows) %s; val %s; %.1f s"
                % (stage, ep + 1, epochs, tot / len(tr), len(self.sub), fmt_scores(st), fmt_scores(sv),
                   time.time() - t0))
        return scores(predict(net, X, self.va), Y[self.va].numpy())


# ---- the convolutional auto-encoder (--method ae, ae-ft) -------------------------

class AE1(torch.nn.Module):
    """Layer-1 decoder: per channel, ConvTranspose2d(n, 1, (7, 6)) from that
    channel's maps of hardtanh(layer 1) back to the 12x25 window, whose
    target is the channel standardised over the training windows."""
    def __init__(self):
        super().__init__()
        self.d = torch.nn.ModuleList([torch.nn.ConvTranspose2d(n, 1, K1) for n in GROUPS])

    def forward(self, a):
        return torch.cat([d(a[:, o:o + n]) for d, (o, n) in zip(self.d, zip((0, 8, 14), GROUPS))], 1)


def ae_pretrain(net, Xa, tr, va, mask, cfg):
    """Layer-wise auto-encoder: layer 1 (encoder net.c1 + hardtanh, decoder
    AE1) on the standardised window, then layer 2 (encoder net.c2 masked +
    hardtanh, decoder ConvTranspose2d(100, 20, (6, 5))) on the pooled
    layer-1 maps of the frozen layer 1.  Xa: (N, 3, 12, 25) int16 tensor of
    every window (labelled or not); tr, va: index tensors.  Returns the
    reconstruction figures."""
    g = torch.Generator()
    g.manual_seed(cfg["seed"] + 1000)
    sub = tr[torch.randperm(len(tr), generator=g)[:8192]]
    x0 = Xa[sub].double() / 1024.0
    mu = x0.mean((0, 2, 3))
    sd = x0.std((0, 2, 3))
    mu32, sd32 = mu.float()[None, :, None, None], sd.float()[None, :, None, None]
    log("auto-encoder: %d training windows (labelled and unlabelled), %d validation; channel mean %s, rms %s"
        % (len(tr), len(va), " ".join("%.4f" % v for v in mu), " ".join("%.4f" % v for v in sd)))
    vsub = va[::max(1, len(va) // 8192)]
    dec1 = AE1()
    dec2 = torch.nn.ConvTranspose2d(NF, MAPS1, K2)
    res = {}

    def batches(ep):
        perm = tr[torch.randperm(len(tr), generator=g)]
        flip = torch.rand(len(perm), generator=g) < 0.5
        for i in range(0, len(perm), cfg["batch"]):
            x = Xa[perm[i:i + cfg["batch"]]].float() / 1024.0
            if cfg["flip"]:
                x = torch.where(flip[i:i + cfg["batch"], None, None, None], x.flip(3), x)
            yield x

    def l1_loss(x):
        return Fn.mse_loss(dec1(Fn.hardtanh(net.features1(x))), (x - mu32) / sd32)

    def pooled(x):
        with torch.no_grad():
            return Fn.max_pool2d(Fn.hardtanh(net.features1(x)), (1, 4))

    def l2_loss(p):
        return Fn.mse_loss(dec2(Fn.hardtanh(Fn.conv2d(p, net.c2.weight * mask, net.c2.bias))), p)

    @torch.no_grad()
    def evaluate(fn, idx, prep=None):
        tot = 0.0
        for i in range(0, len(idx), 4096):
            x = Xa[idx[i:i + 4096]].float() / 1024.0
            tot += float(fn(prep(x) if prep else x)) * len(x)
        return tot / len(idx)

    for layer, epochs, lr in ((1, cfg["ae_epochs1"], cfg["ae_lr"]), (2, cfg["ae_epochs2"], cfg["ae_lr"])):
        if layer == 1:
            params = [p for c in net.c1 for p in c.parameters()] + list(dec1.parameters())
            loss_fn, prep = l1_loss, None
        else:
            params = list(net.c2.parameters()) + list(dec2.parameters())
            loss_fn, prep = l2_loss, pooled
            with torch.no_grad():
                p0 = torch.cat([pooled(Xa[vsub[i:i + 4096]].float() / 1024.0) for i in range(0, len(vsub), 4096)])
            res["var2"] = float(((p0 - p0.mean(0)) ** 2).mean())
        opt = torch.optim.AdamW(params, lr=lr, weight_decay=cfg["ae_wd"])
        for ep in range(epochs):
            t0 = time.time()
            for pg in opt.param_groups:
                pg["lr"] = lr * 0.5 * (1.0 + np.cos(np.pi * ep / epochs))
            tot, n = 0.0, 0
            for x in batches(ep):
                loss = loss_fn(prep(x) if prep else x)
                opt.zero_grad()
                loss.backward()
                opt.step()
                if net.fracs is not None:
                    net.project()
                tot += float(loss) * len(x)
                n += len(x)
            vl = evaluate(loss_fn, vsub, prep)
            log("  ae layer %d epoch %2d/%d: reconstruction MSE train %.5f, validation %.5f%s; %.1f s"
                % (layer, ep + 1, epochs, tot / n, vl,
                   "" if layer == 1 else " (%.3f of the target variance %.5f)" % (vl / res["var2"], res["var2"]),
                   time.time() - t0))
            res["train%d" % layer], res["val%d" % layer] = tot / n, vl
        if epochs == 0:
            res["train%d" % layer] = res["val%d" % layer] = evaluate(loss_fn, vsub, prep)
    res["rel2"] = res["val2"] / res["var2"]
    return res


# ---- DrLIM: a siamese network on co-located pairs (--method drlim, drlim-ft) ------

def contrastive(f1, f2, y, margin):
    """Hadsell et al. (seed eq. 2.4), per pair: (1 - Y) 1/2 D^2 + Y 1/2 max(0, m - D)^2,
    D = ||f1 - f2||_2, Y = 0 similar (co-located), 1 dissimilar.  Returns (loss, D)."""
    d2 = ((f1 - f2) ** 2).sum(1)
    d = torch.sqrt(d2 + 1e-12)          # the similar term uses D^2 itself (no sqrt at D = 0)
    return (1.0 - y) * 0.5 * d2 + y * 0.5 * torch.clamp(margin - d, min=0.0) ** 2, d


def pair_figures(d, y, margin):
    """d: distances, y: 0 similar / 1 dissimilar (numpy).  The share of (similar, dissimilar)
    couples ordered correctly (D similar < D dissimilar, ties half: the area under the ROC
    curve), the balanced accuracy of the rule D < m/2 -> similar, mean D of each kind."""
    ds, dd = np.sort(d[y == 0]), d[y == 1]
    lo = np.searchsorted(ds, dd, "left")
    hi = np.searchsorted(ds, dd, "right")
    auc = float((lo + 0.5 * (hi - lo)).sum() / max(1, len(ds) * len(dd)))
    acc = 0.5 * (float((ds < margin / 2).mean()) + float((dd >= margin / 2).mean())) if len(ds) and len(dd) else 0.0
    return {"auc": auc, "thr_acc": acc, "d_sim": float(ds.mean()) if len(ds) else 0.0,
            "d_dis": float(dd.mean()) if len(dd) else 0.0}


def fmt_pairs(r):
    return ("D similar %.3f, dissimilar %.3f; ordered %.2f%% (similar < dissimilar), D < m/2 rule %.2f%% balanced%s"
            % (r["d_sim"], r["d_dis"], 100 * r["auc"], 100 * r["thr_acc"],
               "; %.1f%% of features saturated" % (100 * r["sat"]) if "sat" in r else ""))


def drlim_pretrain(net, Xa, P, Yp, tr, va, cfg):
    """DrLIM: net.features (the 100 features G) trained as a siamese network, both
    branches the same weights, contrastive loss contrastive() with margin
    cfg["margin"] over the pairs P (M, 2) (rows of Xa, int16 (N, 3, 12, 25)),
    Yp (M,) float 0 co-located / 1 not; tr, va: index tensors into P.  Returns
    the figures of the last epoch."""
    g = torch.Generator()
    g.manual_seed(cfg["seed"] + 2000)
    m, B = cfg["margin"], cfg["batch"]
    sub = tr[torch.randperm(len(tr), generator=g)[:8192]]

    @torch.no_grad()
    def evaluate(idx):
        net.eval()
        ls, ds, sat = [], [], 0
        for i in range(0, len(idx), 2048):
            pi = P[idx[i:i + 2048]]
            f = net.features(torch.cat([Xa[pi[:, 0]], Xa[pi[:, 1]]]).float() / 1024.0)
            loss, d = contrastive(f[:len(pi)], f[len(pi):], Yp[idx[i:i + 2048]], m)
            ls.append(loss)
            ds.append(d)
            sat += int((f.abs() >= 1.0).sum())
        net.train()
        r = pair_figures(torch.cat(ds).double().numpy(), Yp[idx].numpy(), m)
        r["loss"] = float(torch.cat(ls).double().mean())
        r["sat"] = sat / (2.0 * NF * max(1, len(idx)))
        return r

    r0 = evaluate(va)
    log("  drlim epoch  0/%d: validation loss %.4f; %s" % (cfg["epochs"], r0["loss"], fmt_pairs(r0)))
    opt = torch.optim.AdamW(net.parameters(), lr=cfg["lr"], weight_decay=cfg["wd"])
    res = {"start": r0}
    for ep in range(cfg["epochs"]):
        t0 = time.time()
        for pg in opt.param_groups:
            pg["lr"] = cfg["lr"] * 0.5 * (1.0 + np.cos(np.pi * ep / cfg["epochs"]))
        perm = tr[torch.randperm(len(tr), generator=g)]
        flip = torch.rand(len(perm), generator=g) < 0.5
        tot = 0.0
        for i in range(0, len(perm), B):
            b = perm[i:i + B]
            pi = P[b]
            x = torch.cat([Xa[pi[:, 0]], Xa[pi[:, 1]]]).float() / 1024.0
            if cfg["flip"]:
                fl = flip[i:i + B].repeat(2)       # a pair is mirrored as a whole (both views of the mirrored world)
                x = torch.where(fl[:, None, None, None], x.flip(3), x)
            f = net.features(x)
            loss = contrastive(f[:len(b)], f[len(b):], Yp[b], m)[0].mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
            if net.fracs is not None:
                net.project()
            tot += float(loss) * len(b)
        rt, rv = evaluate(sub), evaluate(va)
        log("  drlim epoch %2d/%d: loss %.4f; train (%d pairs) %.4f, %s; validation %.4f, %s; %.1f s"
            % (ep + 1, cfg["epochs"], tot / len(tr), len(sub), rt["loss"], fmt_pairs(rt), rv["loss"], fmt_pairs(rv),
               time.time() - t0))
        res["train"], res["val"], res["train_loss"] = rt, rv, tot / len(tr)
    if cfg["epochs"] == 0:
        res["train"], res["val"], res["train_loss"] = evaluate(sub), r0, float("nan")
    return res


# ---- export and the three feature computations ---------------------------------

def export(net, tab):
    f1, f2 = net.fracs
    with torch.no_grad():
        w1 = net.w1().double().numpy()[:, 0]                       # (20, 7, 6)
        b1 = net.b1().double().numpy()
        W2 = net.c2.weight.double().numpy()                         # (100, 20, 6, 5)
        b2 = net.c2.bias.double().numpy()
    w2 = W2[tab[:, 1], tab[:, 0]]                                   # (369, 6, 5) table order
    q = {"w1_frac": f1, "w2_frac": f2,
         "w1": tw.round_away(w1 * 2.0 ** f1).astype(np.int64),
         "b1": tw.round_away(b1 * 2.0 ** (10 + f1)).astype(np.int64),
         "w2": tw.round_away(w2 * 2.0 ** f2).astype(np.int64),
         "b2": tw.round_away(b2 * 2.0 ** (14 + f2)).astype(np.int64)}
    if q["w1"].min() < -128 or q["w1"].max() > 127 or q["w2"].min() < -128 or q["w2"].max() > 127:
        die("internal: a quantised weight is outside int8")
    if np.abs(q["b1"]).max() > BIAS_MAX or np.abs(q["b2"]).max() > BIAS_MAX:
        die("a bias exceeds K_CONVFEAT_BIAS_MAX at these scales")
    ref = {"w1": net.w1().detach().numpy()[:, 0].astype(np.float32), "b1": net.b1().detach().numpy().astype(np.float32),
           "w2": net.c2.weight.detach().numpy()[tab[:, 1], tab[:, 0]].astype(np.float32),
           "b2": net.c2.bias.detach().numpy().astype(np.float32)}
    return q, ref


def weights_bin(q):
    b = bytearray(CONV_MAGIC)
    b += struct.pack("<ii", q["w1_frac"], q["w2_frac"])
    b += q["w1"].astype(np.int8).tobytes()
    b += q["b1"].astype("<i4").tobytes()
    b += q["w2"].astype(np.int8).tobytes()
    b += q["b2"].astype("<i4").tobytes()
    return bytes(b)


def dense_w2(w2_tab, tab):
    W = np.zeros((NF, MAPS1) + K2, np.float64)
    W[tab[:, 1], tab[:, 0]] = w2_tab
    return torch.from_numpy(W)


def layer1_groups(x, w1, b1):
    return torch.cat([Fn.conv2d(x[:, c:c + 1], w1[o:o + n], b1[o:o + n])
                      for c, (o, n) in enumerate(zip((0, 8, 14), GROUPS))], 1)


@torch.no_grad()
def int_model(yuv_q10, q, tab, chunk=4096):
    """Exact k_convfeat_s16 on windows (N, 3, 12, 25) int16 -> (N, 100) int16."""
    w1 = torch.from_numpy(q["w1"].astype(np.float64))[:, None]
    b1 = torch.from_numpy(q["b1"].astype(np.float64))
    w2 = dense_w2(q["w2"].astype(np.float64), tab)
    b2 = torch.from_numpy(q["b2"].astype(np.float64))
    s1, s2 = 2.0 ** (q["w1_frac"] - 4), 2.0 ** q["w2_frac"]
    out = []
    for i in range(0, yuv_q10.shape[0], chunk):
        x = torch.from_numpy(yuv_q10[i:i + chunk].astype(np.float64))
        a = Fn.max_pool2d(layer1_groups(x, w1, b1), (1, 4))           # int32 sums, exact in float64
        p = torch.clamp(round_away_t(a / s1), -ONE, ONE)
        a = Fn.conv2d(p, w2, b2)
        out.append(torch.clamp(round_away_t(a / s2), -ONE, ONE).flatten(1))
    return torch.cat(out).numpy().astype(np.int16) if out else np.zeros((0, NF), np.int16)


@torch.no_grad()
def float_model(yuv_q10, ref, tab, chunk=4096):
    """k_convfeat_s16_ref with the float weights, in float64 -> (N, 100) float64."""
    w1 = torch.from_numpy(ref["w1"].astype(np.float64))[:, None]
    b1 = torch.from_numpy(ref["b1"].astype(np.float64))
    w2 = dense_w2(ref["w2"].astype(np.float64), tab)
    b2 = torch.from_numpy(ref["b2"].astype(np.float64))
    out = []
    for i in range(0, yuv_q10.shape[0], chunk):
        x = torch.from_numpy(yuv_q10[i:i + chunk].astype(np.float64) / 1024.0)
        a = Fn.max_pool2d(Fn.hardtanh(layer1_groups(x, w1, b1)), (1, 4))
        out.append(Fn.hardtanh(Fn.conv2d(a, w2, b2)).flatten(1))
    return torch.cat(out).numpy() if out else np.zeros((0, NF))


# ---- output files -----------------------------------------------------------------

def fmt_f(v):
    s = "%.9g" % float(v)
    if "e" not in s and "." not in s and "n" not in s:
        s += ".0"
    return s + "f"


def write_file(path, text):
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


def method_names(method):
    """File and symbol names of a method's outputs (sup keeps the first run's)."""
    m = method.replace("-", "_")
    conv = "conv_" + m
    w0 = "w0_conv" if method == "sup" else "w0_conv_" + m
    return {"conv": conv, "w0": w0, "golden": "golden_" + conv, "m": m}


TRAINED_AS = {
    "sup": ["Trained supervised (a",
            "temporary 5-way output layer, not stored), quantisation-aware at the",
            "scales below; network, data split and rules: the docstring of"],
    "ae": ["Trained without labels",
           "as a layer-wise convolutional auto-encoder (reconstruction criterion;",
           "decoders not stored), inside the int8 range of the scales below and",
           "rounded to them after training; network, data split and rules: the",
           "docstring of"],
    "drlim": ["Trained without labels",
              "as a siamese network on co-located pairs (DrLIM, contrastive loss of",
              "Hadsell et al.; no decoder), inside the int8 range of the scales below",
              "and rounded to them after training; network, data split and rules: the",
              "docstring of"],
    "drlim-ft": ["Pre-trained as a",
                 "siamese network on co-located pairs (DrLIM, contrastive loss), then",
                 "fine-tuned supervised (a temporary 5-way output layer, not stored),",
                 "quantisation-aware at the scales below; network, data split and rules:",
                 "the docstring of"],
    "ae-ft": ["Pre-trained as a",
              "layer-wise convolutional auto-encoder (reconstruction criterion),",
              "then fine-tuned supervised (a temporary 5-way output layer, not",
              "stored), quantisation-aware at the scales below; network, data split",
              "and rules: the docstring of"],
}


def outputs(q, ref, w_q23, b_q23, run, golden, method="sup"):
    files = {}
    sha = run["sha256"]
    nm = method_names(method)
    cv, w0n, gn = nm["conv"], nm["w0"], nm["golden"]
    sym, w0sym = "lrv_" + cv, "lrv_" + w0n
    ban = lambda fn, what: tw.banner(fn, what, run, GENERATOR)   # noqa: E731
    what = ["Convolutional feature extractor weights (kernels/k_convfeat_s16.h): the",
            "weights argument of k_convfeat_s16(ctx, &%s, ...).  %s" % (sym, TRAINED_AS[method][0])] + TRAINED_AS[method][1:] + [
            "%s." % GENERATOR]
    files["weights/%s.h" % cv] = (
        ban("%s.h" % cv, what)
        + "#ifndef LRV_WEIGHTS_%s_H\n#define LRV_WEIGHTS_%s_H\n\n" % (cv.upper(), cv.upper())
        + "#include <stddef.h>\n\n#include \"k_convfeat_s16.h\"\n\n"
        + "#define LRV_%s_SHA256 \"%s\"\n\n" % (cv.upper(), sha)
        + "extern const k_convfeat_weights_t %s;   /* w1_frac %d, w2_frac %d */\n" % (sym, q["w1_frac"], q["w2_frac"])
        + "extern const size_t %s_size;            /* bytes of %s */\n\n" % (sym, sym)
        + "#endif\n")
    body = [ban("%s.c" % cv, what), "#include \"%s.h\"\n\n#include <stdalign.h>\n\n" % cv,
            "alignas(16) const k_convfeat_weights_t %s = {\n    .w1 = {\n" % sym]
    for m in range(MAPS1):
        body.append("        { /* map %d (%s) */\n" % (m, "YUV"[0 if m < 8 else 1 if m < 14 else 2]))
        for i in range(K1[0]):
            body.append("            { " + ", ".join("%d" % v for v in q["w1"][m, i]) + " },\n")
        body.append("        },\n")
    body.append("    },\n    .b1 = {\n" + tw.c_array(q["b1"], 10, "        ") + "\n    },\n")
    body.append("    .w1_frac = %d,\n    .w2 = {\n" % q["w1_frac"])
    for t in range(NK2):
        body.append("        { /* %d: map %d -> feature %d */ " % (t, run["table"][t][0], run["table"][t][1])
                    + " ".join("{ " + ", ".join("%d" % v for v in q["w2"][t, i]) + " }," for i in range(K2[0]))
                    + " },\n")
    body.append("    },\n    .b2 = {\n" + tw.c_array(q["b2"], 10, "        ") + "\n    },\n")
    body.append("    .w2_frac = %d,\n};\n\n" % q["w2_frac"])
    body.append("const size_t %s_size = sizeof %s;\n" % (sym, sym))
    files["weights/%s.c" % cv] = "".join(body)

    what = ["Default regression weights W0 (Q8.23) of the five logistic regressions",
            "(kernels/k_logreg_s16.h, classes super-ground, ground, footline, obstacle,",
            "super-obstacle) over the conv features of %s.c (same training run," % cv,
            "features by k_convfeat_s16 itself).  Rule: the docstring of %s." % GENERATOR]
    files["weights/%s.h" % w0n] = (
        ban("%s.h" % w0n, what)
        + "#ifndef LRV_WEIGHTS_%s_H\n#define LRV_WEIGHTS_%s_H\n\n" % (w0n.upper(), w0n.upper())
        + "#include <stddef.h>\n\n#include \"k_logreg_s16.h\"\n\n"
        + "#define LRV_%s_SHA256 \"%s\"   /* equals LRV_%s_SHA256 of its extractor */\n\n"
        % (w0n.upper(), sha, cv.upper())
        + "extern const k_logreg_weights_t %s;   /* Q8.23 */\n" % w0sym
        + "extern const size_t %s_size;          /* bytes of %s */\n\n" % (w0sym, w0sym)
        + "#endif\n")
    body = [ban("%s.c" % w0n, what), "#include \"%s.h\"\n\n#include <stdalign.h>\n\n" % w0n,
            "alignas(16) const k_logreg_weights_t %s = {\n    .w = {\n" % w0sym]
    for c in range(CLASSES):
        body.append("        { /* %s */\n" % CLASS_NAMES[c] + tw.c_array(w_q23[c], 8, "            ")
                    + "\n        },\n")
    body.append("    },\n    .b = { " + ", ".join("%d" % v for v in b_q23) + " },\n};\n\n")
    body.append("const size_t %s_size = sizeof %s;\n" % (w0sym, w0sym))
    files["weights/%s.c" % w0n] = "".join(body)

    g = golden
    n = len(g["index"])
    L = ["/* %s.h - GENERATED by %s; do not edit (regenerate it)." % (gn, GENERATOR),
         " *",
         " * Golden vectors for tests/test_conv_weights.c, from the training run of",
         " * weights/%s.c and weights/%s.c (GOLDEN_CONV_SHA256): %d validation" % (cv, w0n, n),
         " * windows (one per class, then random ones, chosen by the seed; a window whose",
         " * two best W0 logits are within %g is passed over), as int16 Q5.10" % g["margin"],
         " * [3][12][25]; their features by k_convfeat_s16 with %s (this" % sym,
         " * script's integer model, equal to lrv-dataset --features-conv), Q1.14; their",
         " * features by the float model (k_convfeat_s16_ref with golden_conv_ref_weights, in",
         " * float64, rounded to float); the float weights themselves; the W0 logits",
         " * (sum w x + b with %s's Q8.23 values, float64) and their arg-max." % w0sym,
         " *",
         " * GOLDEN_CONV_REF_MAX_ERR bounds |fixed / 16384 - float| per feature: the",
         " * largest error over all %d validation windows was %.6f (mean %.6f),"
         % (g["n_val"], g["max_err"], g["mean_err"]),
         " * rounded up to the next 1/1024.",
         " */",
         "#ifndef LRV_TESTS_%s_H\n#define LRV_TESTS_%s_H\n" % (gn.upper(), gn.upper()),
         "#include <stdint.h>\n\n#include \"k_convfeat_s16.h\"\n#include \"k_logreg_s16.h\"\n",
         "#define GOLDEN_CONV_SHA256 \"%s\"" % sha,
         "#define GOLDEN_CONV_N %d" % n,
         "#define GOLDEN_CONV_REF_MAX_ERR %.10f   /* %d / 1024 */" % (g["bound"] / 1024.0, g["bound"]),
         "",
         "/* Validation-split labels of the windows, the datasets' numbering (lrv_class_t + 1: 1..5). */",
         "static const int golden_conv_label[GOLDEN_CONV_N] = { %s };" % ", ".join("%d" % v for v in g["label"]),
         "",
         "static const int16_t golden_conv_windows[GOLDEN_CONV_N][K_CONVFEAT_IN_C * K_CONVFEAT_IN_H * "
         "K_CONVFEAT_WIN_W] = {"]
    for k in range(n):
        L.append("    { /* window %d: %s/yuv_q10.npy[%d], label %d */"
                 % (k, g["where"][k], g["index"][k], g["label"][k]))
        L.append(tw.c_array(g["windows"][k].reshape(-1), 25, "        "))
        L.append("    },")
    L.append("};\n")
    L.append("static const int16_t golden_conv_features[GOLDEN_CONV_N][K_CONVFEAT_FEATURES] = {")
    for k in range(n):
        L.append("    {\n" + tw.c_array(g["features"][k], 20, "        ") + "\n    },")
    L.append("};\n")
    L.append("static const float golden_conv_ref_features[GOLDEN_CONV_N][K_CONVFEAT_FEATURES] = {")
    for k in range(n):
        L.append("    {\n" + tw.c_array(g["ref_features"][k], 10, "        ", "%s") + "\n    },")
    L.append("};\n")
    L.append("static const double golden_w0_logits[GOLDEN_CONV_N][K_LOGREG_CLASSES] = {")
    for k in range(n):
        L.append("    { " + ", ".join("%.17g" % v for v in g["logits"][k]) + " },")
    L.append("};\n")
    L.append("static const int golden_w0_argmax[GOLDEN_CONV_N] = { %s };\n" % ", ".join("%d" % v for v in g["argmax"]))
    L.append("/* The float weights of the training run (latent values of %s). */" % sym)
    L.append("static const k_convfeat_weights_ref_t golden_conv_ref_weights = {\n    .w1 = {")
    for m in range(MAPS1):
        L.append("        {")
        for i in range(K1[0]):
            L.append("            { " + ", ".join(fmt_f(v) for v in ref["w1"][m, i]) + " },")
        L.append("        },")
    L.append("    },\n    .b1 = {\n" + tw.c_array([fmt_f(v) for v in ref["b1"]], 5, "        ", "%s") + "\n    },")
    L.append("    .w2 = {")
    for t in range(NK2):
        L.append("        { "
                 + " ".join("{ " + ", ".join(fmt_f(v) for v in ref["w2"][t, i]) + " }," for i in range(K2[0]))
                 + " },")
    L.append("    },\n    .b2 = {\n" + tw.c_array([fmt_f(v) for v in ref["b2"]], 5, "        ", "%s")
             + "\n    },\n};\n")
    L.append("#endif")
    files["tests/%s.h" % gn] = "\n".join(L) + "\n"
    return files


def dequantised(q):
    """The stored integers as the real weights they stand for (exact in float)."""
    for k in ("b1", "b2"):
        if np.abs(q[k]).max() >= 1 << 24:
            die("a bias needs more than float's 24 bits: the float twin of the stored weights would not be exact")
    return {"w1": (q["w1"] / 2.0 ** q["w1_frac"]).astype(np.float32),
            "b1": (q["b1"] / 2.0 ** (10 + q["w1_frac"])).astype(np.float32),
            "w2": (q["w2"] / 2.0 ** q["w2_frac"]).astype(np.float32),
            "b2": (q["b2"] / 2.0 ** (14 + q["w2_frac"])).astype(np.float32)}


def compare(Fi_q14, ref, Xv, yv, net, tab):
    """Float model with weights ref vs fixed-point features Fi_q14 (int16) on
    windows Xv, and the temporary output layer's 5-way decisions on both."""
    Fi = Fi_q14.astype(np.float64) / ONE
    Ff = float_model(Xv, ref, tab)
    err = np.abs(Fi - Ff)
    with torch.no_grad():
        hw, hb = net.head.weight.double().numpy(), net.head.bias.double().numpy()
    df, di = np.argmax(Ff @ hw.T + hb, 1), np.argmax(Fi @ hw.T + hb, 1)
    return {"max": float(err.max()), "mean": float(err.mean()), "changed": float((df != di).mean()),
            "nchanged": int((df != di).sum()), "float": scores(df, yv), "fixed": scores(di, yv), "err": err, "Ff": Ff,
            "sat": float((np.abs(Fi) == 1.0).mean())}


def pick_golden(y_val, logits, n, margin, rng):
    """Validation rows: one per class, then random; skipping near-tied W0 logits."""
    top2 = np.sort(logits, 1)[:, -2:]
    ok = (top2[:, 1] - top2[:, 0]) > margin
    chosen = []
    for c in range(CLASSES):
        cand = np.nonzero((y_val == c) & ok)[0]
        if len(cand):
            chosen.append(int(cand[rng.integers(len(cand))]))
    rest = np.setdiff1d(np.nonzero(ok)[0], chosen)
    k = max(0, n - len(chosen))
    if k and len(rest):
        chosen += [int(v) for v in rng.choice(rest, min(k, len(rest)), replace=False)]
    return np.array(sorted(chosen), np.int64)


def main():
    ap = argparse.ArgumentParser(
        description="Convolutional extractor weights (supervised, quantisation-aware) and W0 over its features, "
                    "from lrv-dataset directories, as weights/*.c|h (see the module docstring for every rule).")
    ap.add_argument("datasets", nargs="+", metavar="DATASET_DIR")
    ap.add_argument("--out", default="weights", help="weights directory (default weights)")
    ap.add_argument("--method", default="sup", choices=("sup", "ae", "ae-ft", "drlim", "drlim-ft"),
                    help="sup: supervised (default); ae: layer-wise convolutional auto-encoder; ae-ft: ae, then "
                         "fine-tuned with labels like sup; drlim: siamese, contrastive loss on co-located pairs "
                         "(pairs.npy); drlim-ft: drlim, then fine-tuned like sup")
    ap.add_argument("--tests", default="tests", help="where golden_conv_<method>.h goes (default tests)")
    ap.add_argument("--bin", default="build/bin", help="where lrv-dataset is (default build/bin)")
    ap.add_argument("--work", default=None,
                    help="scratch directory (default build/train_work/conv, build/train_work/conv_<method> for the "
                         "others)")
    ap.add_argument("--check", action="store_true",
                    help="write into WORK/check and compare with --out and --tests: exit 1 if they differ")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--val-seed", type=int, default=3, help="world seed of the validation split (default 3)")
    ap.add_argument("--epochs", type=int, default=None,
                    help="supervised epochs of stage 1 (default 16; ae-ft and drlim-ft, which fine-tune: 8)")
    ap.add_argument("--lr", type=float, default=3e-3)
    ap.add_argument("--wd", type=float, default=1e-4)
    ap.add_argument("--batch", type=int, default=128)
    ap.add_argument("--no-flip", action="store_true")
    ap.add_argument("--w1-frac", default="9", metavar="4..15|auto",
                    help="w1_frac, fixed before training: |w1| stays within its int8 range throughout (default 9); "
                         "auto: the largest that fits the stage-1 weights")
    ap.add_argument("--w2-frac", default="7", metavar="0..15|auto", help="the same for w2_frac (default 7)")
    ap.add_argument("--qat-epochs", type=int, default=5)
    ap.add_argument("--qat-lr", type=float, default=2e-4)
    ap.add_argument("--w0-epochs", type=int, default=1500)
    ap.add_argument("--w0-lr", type=float, default=0.05)
    ap.add_argument("--w0-l2", type=float, default=1e-4)
    ap.add_argument("--golden", type=int, default=8, help="validation windows in the test header (default 8)")
    ap.add_argument("--ae-epochs1", type=int, default=2, help="auto-encoder epochs of layer 1 (default 2)")
    ap.add_argument("--ae-epochs2", type=int, default=2, help="auto-encoder epochs of layer 2 (default 2)")
    ap.add_argument("--ae-lr", type=float, default=2e-3, help="auto-encoder AdamW lr, cosine (default 2e-3)")
    ap.add_argument("--ae-wd", type=float, default=1e-4, help="auto-encoder AdamW weight decay (default 1e-4)")
    ap.add_argument("--probe-epochs", type=int, default=3,
                    help="ae, drlim: epochs of the temporary 5-way layer alone over the frozen features (default 3)")
    ap.add_argument("--drlim-epochs", type=int, default=DRLIM_EPOCHS,
                    help="DrLIM passes over the training pairs (default %d)" % DRLIM_EPOCHS)
    ap.add_argument("--drlim-lr", type=float, default=1e-3, help="DrLIM AdamW lr, cosine (default 1e-3)")
    ap.add_argument("--drlim-wd", type=float, default=DRLIM_WD,
                    help="DrLIM AdamW (decoupled) weight decay (default %g: see the docstring)" % DRLIM_WD)
    ap.add_argument("--margin", type=float, default=DRLIM_MARGIN,
                    help="DrLIM margin m (default %g: see the docstring)" % DRLIM_MARGIN)
    a = ap.parse_args()
    if a.epochs is None:
        a.epochs = 8 if a.method in ("ae-ft", "drlim-ft") else 16
    if a.work is None:
        a.work = "build/train_work/conv" if a.method == "sup" else "build/train_work/conv_" + method_names(a.method)["m"]
    for k, lo in (("w1_frac", 4), ("w2_frac", 0)):
        v = getattr(a, k)
        if v == "auto":
            setattr(a, k, None)
        elif v.isdigit() and lo <= int(v) <= 15:
            setattr(a, k, int(v))
        else:
            ap.error("--%s must be auto or %d..15, not %r" % (k.replace("_", "-"), lo, v))
    if (a.w1_frac is None) != (a.w2_frac is None):
        ap.error("--w1-frac and --w2-frac are both auto or both numbers")
    if not a.margin > 0:
        ap.error("--margin must be > 0")
    drlim = a.method in ("drlim", "drlim-ft")
    frozen = a.method in ("ae", "drlim")      # no labels reach the extractor: probe only, no stage 2
    t_all = time.time()
    torch.set_num_threads(1)
    torch.use_deterministic_algorithms(True)
    torch.manual_seed(a.seed)

    tab = read_table(KERNEL_SRC)
    mask = torch.zeros(NF, MAPS1, 1, 1)
    mask[tab[:, 1], tab[:, 0]] = 1.0
    dsets = [load_dataset(d) for d in a.datasets]
    names = [d["name"] for d in dsets]
    if len(set(names)) != len(names):
        die("dataset names (last two directory components) must differ: %s" % names)
    if drlim:
        nop = [d["dir"] for d in dsets if "pairs" not in d]
        if len(nop) == len(dsets):
            die("--method %s needs co-located pairs, and no dataset has pairs.npy: make them with lrv-dataset "
                "--pairs N (scripts/make_datasets.sh with DATASET_ARGS=\"%s\", see the docstring)"
                % (a.method, PAIRS_ARGS))
        if nop:
            die("--method %s: no pairs.npy in %s (every dataset needs its pairs: remake it with lrv-dataset --pairs N)"
                % (a.method, ", ".join(nop)))
    cfg = {"seed": a.seed, "val_seed": a.val_seed, "epochs": a.epochs, "lr": a.lr, "wd": a.wd, "batch": a.batch,
           "flip": not a.no_flip, "w1_frac": "auto" if a.w1_frac is None else a.w1_frac,
           "w2_frac": "auto" if a.w2_frac is None else a.w2_frac, "qat_epochs": a.qat_epochs, "qat_lr": a.qat_lr,
           "optimizer": "adamw, cosine lr",
           "loss": "class-balanced softmax cross-entropy, temporary Linear(100, 5)",
           "w0": {"epochs": a.w0_epochs, "lr": a.w0_lr, "l2": a.w0_l2, "target": "hard", "balance": True,
                  "optimizer": "full-batch adam(0.9,0.999,1e-8)"},
           "torch": torch.__version__, "threads": 1, "datasets": names}
    if a.method in ("ae", "ae-ft"):
        cfg["method"] = a.method
        cfg["ae"] = {"epochs1": a.ae_epochs1, "epochs2": a.ae_epochs2, "lr": a.ae_lr, "wd": a.ae_wd,
                     "data": "every window (labelled or not) of the training logs",
                     "loss": "layer-wise MSE: layer 1 -> per-channel standardised window, layer 2 -> pooled "
                             "layer-1 maps; decoders ConvTranspose2d"}
    if drlim:
        cfg["method"] = a.method
        cfg["drlim"] = {"epochs": a.drlim_epochs, "lr": a.drlim_lr, "wd": a.drlim_wd, "margin": a.margin,
                        "data": "pairs.npy of the training logs (pairs_similar 1 -> Y = 0, 0 -> Y = 1), both windows "
                                "mirrored together",
                        "loss": "contrastive (seed eq. 2.4): (1 - Y) D^2 / 2 + Y max(0, m - D)^2 / 2, D = ||G(x1) - "
                                "G(x2)||_2 of the 100 features, mean over the pair mini-batch"}
    if a.method in ("ae", "drlim"):   # no labels reach the extractor: no stage 1 or 2
        cfg["loss"] = "none for the extractor; temporary Linear(100, 5) alone (class-balanced cross-entropy)"
        cfg["probe_epochs"] = a.probe_epochs
        for k in ("epochs", "qat_epochs", "qat_lr"):
            del cfg[k]
    h = hashlib.sha256(json.dumps(cfg, sort_keys=True).encode())
    h.update(tab.astype("<i4").tobytes())
    summary, Xs, Ys, Ss, Ps, where, XAs, SAs, PAs, YAs = [], [], [], [], [], [], [], [], [], []
    off = 0
    for ds in dsets:
        keys = ("yuv_q10", "label", "p_q15", "frame_index", "frame_id")
        for k in keys + (("pairs", "pairs_similar") if drlim else ()):
            h.update(ds["name"].encode() + b"\0" + k.encode() + b"\0")
            h.update(np.ascontiguousarray(ds[k]).tobytes())
        sel = np.nonzero(ds["label"] > 0)[0]
        if a.method != "sup":
            XAs.append(ds["yuv_q10"])
            SAs.append(ds["seed"])
        if drlim:
            PAs.append(ds["pairs"].astype(np.int64) + off)
            YAs.append(ds["pairs_similar"])
        off += ds["label"].shape[0]
        Xs.append(ds["yuv_q10"][sel])
        Ys.append(ds["label"][sel].astype(np.int64) - 1)
        Ss.append(ds["seed"][sel])
        Ps.append(ds["p_q15"][sel].astype(np.int64))
        where += [(len(summary), int(i)) for i in sel]
        cls = np.bincount(ds["label"], minlength=CLASSES + 1)
        if "pairs" in ds:
            pv = ds["seed"][ds["pairs"][:, 0]] == a.val_seed
            psim = ds["pairs_similar"] == 1
            pcount = [int((psim & ~pv).sum()), int((~psim & ~pv).sum()),
                      int((psim & pv).sum()), int((~psim & pv).sum())]
        else:
            pcount = None
        summary.append({"name": ds["name"], "windows": int(ds["label"].shape[0]), "labelled": int(len(sel)),
                        "pairs": pcount,
                        "class": [int(v) for v in cls], "logs": [lg["name"] for lg in ds["meta"].get("logs", [])],
                        "val_logs": [lg["name"] for lg, s in zip(ds["meta"].get("logs", []),
                                                                  [log_seed(lg.get("description", "")) for lg in
                                                                   ds["meta"].get("logs", [])]) if s == a.val_seed]})
        log("dataset %s: %d windows, %d labelled (%s); logs %s%s"
            % (ds["name"], ds["label"].shape[0], len(sel),
               " ".join("%s %d" % (nm, v) for nm, v in zip(CLASS_NAMES, cls[1:])), ", ".join(summary[-1]["logs"]),
               "" if pcount is None else "; pairs (similar/dissimilar) train %d/%d, validation %d/%d" % tuple(pcount)))
    sha = h.hexdigest()
    Xq = np.concatenate(Xs)
    Y = np.concatenate(Ys)
    S = np.concatenate(Ss)
    Pp = np.concatenate(Ps)
    is_val = S == a.val_seed
    tr_np, va_np = np.nonzero(~is_val)[0], np.nonzero(is_val)[0]
    if len(tr_np) == 0 or len(va_np) == 0:
        die("need labelled windows on both sides of the split (train %d, validation %d)" % (len(tr_np), len(va_np)))
    cnt_tr, cnt_va = np.bincount(Y[tr_np], minlength=CLASSES), np.bincount(Y[va_np], minlength=CLASSES)
    log("%d labelled windows: train %d (%s), validation (seed %d) %d (%s); training hash %s"
        % (len(Y), len(tr_np), " ".join("%d" % v for v in cnt_tr), a.val_seed, len(va_np),
           " ".join("%d" % v for v in cnt_va), sha))

    # ---- the network ------------------------------------------------------------
    X = torch.from_numpy(Xq.astype(np.float32) / 1024.0)
    Yt = torch.from_numpy(Y)
    tr, va = torch.from_numpy(tr_np), torch.from_numpy(va_np)
    net = ConvNet(mask)
    if a.w1_frac is not None or a.w2_frac is not None:
        net.fracs = (a.w1_frac, a.w2_frac)
        net.project()
        log("scales fixed before training: w1_frac %d, w2_frac %d (w1 in [%.4f, %.4f], w2 in [%.4f, %.4f] throughout)"
            % (a.w1_frac, a.w2_frac, -128 / 2.0 ** a.w1_frac, 127 / 2.0 ** a.w1_frac, -128 / 2.0 ** a.w2_frac,
               127 / 2.0 ** a.w2_frac))
    trainer = Trainer(net, X, Yt, tr, va, {"seed": a.seed, "batch": a.batch, "flip": not a.no_flip})
    t0 = time.time()
    aer = dlr = None
    if drlim:
        Xa_t = torch.from_numpy(np.concatenate(XAs))
        Sa = np.concatenate(SAs)
        del XAs
        Pa = np.concatenate(PAs)
        Ya = 1.0 - np.concatenate(YAs).astype(np.float32)        # Y = 0 co-located (similar), 1 not
        pv, pv2 = Sa[Pa[:, 0]] == a.val_seed, Sa[Pa[:, 1]] == a.val_seed
        if (pv != pv2).any():
            die("internal: a pair straddles the split")       # pairs join windows of one log, so of one world
        ptr, pva = np.nonzero(~pv)[0], np.nonzero(pv)[0]
        if len(ptr) == 0 or len(pva) == 0 or (Ya[ptr] == 0).all() or (Ya[ptr] == 1).all():
            die("need similar and dissimilar training pairs and validation pairs (seed %d)" % a.val_seed)
        drlim_counts = {"windows": int(len(Sa)), "train_windows": int((Sa != a.val_seed).sum()),
                        "val_windows": int((Sa == a.val_seed).sum()),
                        "train_sim": int((Ya[ptr] == 0).sum()), "train_dis": int((Ya[ptr] == 1).sum()),
                        "val_sim": int((Ya[pva] == 0).sum()), "val_dis": int((Ya[pva] == 1).sum())}
        log("DrLIM pre-training (%s): %d windows (labelled or not; labels unused), pairs: train %d similar + %d "
            "dissimilar, validation (seed %d) %d + %d; %d epochs, AdamW lr %g cosine, wd %g, %d pairs a batch, "
            "margin %g, %s"
            % (a.method, drlim_counts["windows"], drlim_counts["train_sim"], drlim_counts["train_dis"], a.val_seed,
               drlim_counts["val_sim"], drlim_counts["val_dis"], a.drlim_epochs, a.drlim_lr, a.drlim_wd, a.batch,
               a.margin, "pairs mirrored as a whole" if not a.no_flip else "no mirroring"))
        dlr = drlim_pretrain(net, Xa_t, torch.from_numpy(Pa), torch.from_numpy(Ya), torch.from_numpy(ptr),
                             torch.from_numpy(pva), {"seed": a.seed, "batch": a.batch, "flip": not a.no_flip,
                                                     "epochs": a.drlim_epochs, "lr": a.drlim_lr, "wd": a.drlim_wd,
                                                     "margin": a.margin})
        del Xa_t
        dlr["time"] = time.time() - t0
        dlr.update(drlim_counts)
        val_pairs = Pa[pva]
        log("DrLIM: %.1f s; validation contrastive loss %.4f (start %.4f); %s"
            % (dlr["time"], dlr["val"]["loss"], dlr["start"]["loss"], fmt_pairs(dlr["val"])))
    elif a.method != "sup":
        Xa_np = np.concatenate(XAs)
        Sa = np.concatenate(SAs)
        del XAs
        log("auto-encoder pre-training (%s): layer 1 %d epochs, layer 2 %d epochs, AdamW lr %g cosine, wd %g, batch %d"
            % (a.method, a.ae_epochs1, a.ae_epochs2, a.ae_lr, a.ae_wd, a.batch))
        aer = ae_pretrain(net, torch.from_numpy(Xa_np), torch.from_numpy(np.nonzero(Sa != a.val_seed)[0]),
                          torch.from_numpy(np.nonzero(Sa == a.val_seed)[0]), mask,
                          {"seed": a.seed, "batch": a.batch, "flip": not a.no_flip, "ae_epochs1": a.ae_epochs1,
                           "ae_epochs2": a.ae_epochs2, "ae_lr": a.ae_lr, "ae_wd": a.ae_wd})
        del Xa_np
        aer["time"] = time.time() - t0
        log("auto-encoder: %.1f s; validation reconstruction MSE layer 1 %.5f (standardised window), layer 2 %.5f "
            "(%.3f of its target's variance)" % (aer["time"], aer["val1"], aer["val2"], aer["rel2"]))
    if frozen and net.fracs is not None:
        # No quantisation-aware stage follows: store the weights at the finest scales that hold them (never
        # coarser than the given ones), so the int8 range is used (tests/test_conv_weights.c asks for it).
        with torch.no_grad():
            m1, m2 = float(net.w1().abs().max()), float((net.c2.weight * mask).abs().max())
        f1, f2 = max(net.fracs[0], pick_frac(m1, 4, 15)), max(net.fracs[1], pick_frac(m2, 0, 15))
        log("%s: max|w1| %.4f, max|w2| %.4f: stored at w1_frac %d, w2_frac %d (given %d, %d)"
            % (a.method, m1, m2, f1, f2, net.fracs[0], net.fracs[1]))
        net.fracs = (f1, f2)
    if frozen:
        log("temporary 5-way layer alone over the frozen %s features: %d epochs, AdamW lr %g cosine"
            % ("auto-encoder" if a.method == "ae" else "DrLIM", a.probe_epochs, a.lr))
        enc = [p for p in net.parameters() if not any(p is h for h in net.head.parameters())]
        for p in enc:
            p.requires_grad_(False)      # frozen: no labels reach the extractor
        float_val = trainer.run("probe", a.probe_epochs, a.lr, a.wd, params=list(net.head.parameters()))
        for p in enc:
            p.requires_grad_(True)
    else:
        log("stage 1 (float%s): %d epochs, AdamW lr %g cosine, wd %g, batch %d, %s"
            % ("" if a.method == "sup" else ", fine-tuning the %s" % ("DrLIM network" if drlim else "auto-encoder"),
               a.epochs, a.lr, a.wd, a.batch,
               "left-right mirroring" if not a.no_flip else "no mirroring"))
        float_val = trainer.run("float", a.epochs, a.lr, a.wd)
    if net.fracs is None:
        with torch.no_grad():
            m1, m2 = float(net.w1().abs().max()), float((net.c2.weight * mask).abs().max())
        net.fracs = (pick_frac(m1, 4, 15), pick_frac(m2, 0, 15))
        log("scales from the stage-1 weights: max|w1| %.4f -> w1_frac %d, max|w2| %.4f -> w2_frac %d"
            % (m1, net.fracs[0], m2, net.fracs[1]))
        net.project()
    q1, ref1 = export(net, tab)
    ptq = compare(int_model(Xq[va_np], q1, tab), ref1, Xq[va_np], Y[va_np], net, tab)
    log("post-training quantisation of the stage-1 network, validation: float vs k_convfeat_s16 integer model max "
        "|error| %.5f, mean %.5f; 5-way decision changed on %.2f%%; float %s; fixed %s"
        % (ptq["max"], ptq["mean"], 100 * ptq["changed"], fmt_scores(ptq["float"]), fmt_scores(ptq["fixed"])))
    if frozen:
        qat_val = float_val
        log("no quantisation-aware stage (the %s is not trained with labels): post-training quantisation"
            % ("auto-encoder" if a.method == "ae" else "DrLIM network"))
    else:
        net.qat = True
        log("stage 2 (quantisation-aware): %d epochs, lr %g cosine" % (a.qat_epochs, a.qat_lr))
        qat_val = trainer.run("qat", a.qat_epochs, a.qat_lr, a.wd)
    t_train = time.time() - t0
    log("training: %.1f s; validation after stage 1 (float): %s; after stage 2 (fake-quantised): %s"
        % (t_train, fmt_scores(float_val), fmt_scores(qat_val)))
    q, ref = export(net, tab)
    del X

    # ---- features: integer model, C kernel, float model --------------------------
    os.makedirs(a.work, exist_ok=True)
    wbin = os.path.join(a.work, method_names(a.method)["conv"] + ".bin")
    with open(wbin, "wb") as f:
        f.write(weights_bin(q))
    exe = os.path.join(a.bin, "lrv-dataset")
    if not os.access(exe, os.X_OK):
        die("%s not found (build it first)" % exe)
    t0 = time.time()
    parts, fulls = [], []
    for k, ds in enumerate(dsets):
        fpath = os.path.join(a.work, ds["name"].replace("/", "_") + ".feat_conv.npy")
        r = subprocess.run([exe, "--features-conv", wbin, os.path.join(ds["dir"], "yuv_q10.npy"), "-o", fpath],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
        if r.returncode:
            die("lrv-dataset --features-conv failed on %s: %s" % (ds["dir"], r.stderr.strip()))
        f = np.load(fpath)
        if f.shape != (ds["label"].shape[0], NF) or f.dtype != np.int16:
            die("%s: unexpected feature array %s %s" % (fpath, f.dtype, f.shape))
        parts.append(f[ds["label"] > 0])
        if drlim:
            fulls.append(f)
    F_c = np.concatenate(parts)
    t_c = time.time() - t0
    t0 = time.time()
    F_i = int_model(Xq, q, tab)
    t_i = time.time() - t0
    ndiff = int((F_i != F_c).any(1).sum())
    if ndiff:
        die("the integer model and k_convfeat_s16 differ on %d of %d windows" % (ndiff, len(F_c)))
    log("features: k_convfeat_s16 (lrv-dataset --features-conv) on every window in %.1f s; the integer model "
        "equals it exactly on all %d labelled windows (%.1f s)" % (t_c, len(F_c), t_i))
    if drlim:
        Fa = np.concatenate(fulls).astype(np.float64) / ONE
        del fulls
        dv = np.sqrt(((Fa[val_pairs[:, 0]] - Fa[val_pairs[:, 1]]) ** 2).sum(1))
        yv = Ya[pva].astype(np.float64)
        dlr["fixed"] = pair_figures(dv, yv, a.margin)
        dlr["fixed"]["loss"] = float(((1 - yv) * 0.5 * dv ** 2 + yv * 0.5 * np.maximum(0.0, a.margin - dv) ** 2).mean())
        del Fa
        log("DrLIM validation pairs on the k_convfeat_s16 features%s: contrastive loss %.4f; %s"
            % (" of the fine-tuned network" if a.method == "drlim-ft" else "", dlr["fixed"]["loss"],
               fmt_pairs(dlr["fixed"])))
    lat = compare(F_c[va_np], ref, Xq[va_np], Y[va_np], net, tab)
    deq = compare(F_c[va_np], dequantised(q), Xq[va_np], Y[va_np], net, tab)
    fixed_val = lat["fixed"]
    for what, c in (("the trained float weights", lat), ("the stored weights in float (int / 2^frac)", deq),
                    ("post-training quantisation of the stage-1 network", ptq)):
        log("validation, float model (%s) vs fixed point: max |error| %.6f, mean %.6f (of 1.0; %.1f and %.2f LSB); "
            "5-way decision of the temporary output layer changed on %.3f%% (%d of %d windows); float %s; fixed %s"
            % (what, c["max"], c["mean"], c["max"] * ONE, c["mean"] * ONE, 100 * c["changed"], c["nchanged"],
               len(va_np), fmt_scores(c["float"]), fmt_scores(c["fixed"])))
    log("%.1f%% of the validation features are saturated (+-1)" % (100 * lat["sat"]))
    F_f_val, err = lat["Ff"], lat["err"]
    with open(os.path.join(a.work, "conv_float.npz"), "wb") as f:
        np.savez(f, **{"ref_" + k: v for k, v in ref.items()}, **{"q_" + k: np.asarray(v) for k, v in q.items()},
                 **{"stage1_" + k: v for k, v in ref1.items()})

    # ---- W0 -----------------------------------------------------------------------
    Ftr = F_c[tr_np].astype(np.float64) / ONE
    log("W0: %d training windows, %d epochs full-batch Adam lr %g, L2 %g (train_weights.train_w0)"
        % (len(tr_np), a.w0_epochs, a.w0_lr, a.w0_l2))
    t0 = time.time()
    w, b = tw.train_w0(Ftr, Y[tr_np], Pp[tr_np], {"epochs": a.w0_epochs, "lr": a.w0_lr, "l2": a.w0_l2,
                                                  "target": "hard", "balance": True})
    t_w0 = time.time() - t0
    lim = float(1 << 30)
    w_q23 = np.clip(tw.round_away(w * 2.0 ** 23), -lim, lim).astype(np.int64)
    b_q23 = np.clip(tw.round_away(b * 2.0 ** 23), -lim, lim).astype(np.int64)
    nclamp = int((np.abs(w_q23) >= lim).sum() + (np.abs(b_q23) >= lim).sum())
    Wq, bq = w_q23 / 2.0 ** 23, b_q23 / 2.0 ** 23
    w0_tr = scores(np.argmax(Ftr @ Wq.T + bq, 1), Y[tr_np])
    logits_val = F_c[va_np].astype(np.float64) / ONE @ Wq.T + bq
    w0_va = scores(np.argmax(logits_val, 1), Y[va_np])
    log("W0: %.1f s; |w| max %.3f, |b| max %.3f, %d clamped at +-128"
        % (t_w0, np.abs(w).max(), np.abs(b).max(), nclamp))
    log("W0 (stored weights, arg-max of the 5 regressions): train %s; validation %s" % (fmt_scores(w0_tr),
                                                                                        fmt_scores(w0_va)))
    for c in range(CLASSES):
        log("  %-15s validation %5d windows  %.2f%% correct" % (CLASS_NAMES[c], cnt_va[c], 100 * w0_va["per"][c]))

    # ---- golden vectors -------------------------------------------------------------
    rng = np.random.default_rng(a.seed)
    margin = 1e-3
    gi = pick_golden(Y[va_np], logits_val, a.golden, margin, rng)
    rows = va_np[gi]
    bound = int(np.ceil(err.max() * 1024.0 + 1e-9))
    golden = {"index": [where[r][1] for r in rows], "where": [summary[where[r][0]]["name"] for r in rows],
              "label": [int(Y[r]) + 1 for r in rows], "windows": Xq[rows], "features": F_c[rows],
              "ref_features": [[fmt_f(np.float32(v)) for v in row] for row in F_f_val[gi]],
              "logits": logits_val[gi], "argmax": np.argmax(logits_val[gi], 1), "margin": margin,
              "n_val": len(va_np), "max_err": float(err.max()), "mean_err": float(err.mean()), "bound": max(bound, 1)}
    gerr = np.abs(F_c[rows].astype(np.float64) / ONE - F_f_val[gi]).max()
    log("golden: %d validation windows (labels %s), their float-vs-fixed max error %.6f; bound %d/1024"
        % (len(rows), golden["label"], gerr, golden["bound"]))

    def pct(v):
        return "%.1f%%" % (100 * v)

    extra = ["split: validation = the logs of world seed %d (%s): %d labelled windows (%s); training: the other logs, "
             "%d labelled windows (%s)" % (a.val_seed, ", ".join(sum((s["val_logs"] for s in summary), [])), len(va_np),
                                           ", ".join("%s %d" % (CLASS_NAMES[c], cnt_va[c]) for c in range(CLASSES)),
                                           len(tr_np),
                                           ", ".join("%s %d" % (CLASS_NAMES[c], cnt_tr[c]) for c in range(CLASSES))),
             "quantisation: w1_frac %d, w2_frac %d (%s; largest int8 taps |w1| %d, |w2| %d); biases "
             "|b1| <= %d, |b2| <= %d LSB" % (q["w1_frac"], q["w2_frac"],
                                            "the finest holding the auto-encoder's weights, not coarser than "
                                            "--w1-frac/--w2-frac" if a.method == "ae" and a.w1_frac is not None else
                                            "the finest holding the DrLIM weights, not coarser than "
                                            "--w1-frac/--w2-frac" if a.method == "drlim" and a.w1_frac is not None else
                                            "fixed before training" if a.w1_frac is not None else
                                            "from the stage-1 weights", int(np.abs(q["w1"]).max()),
                                            int(np.abs(q["w2"]).max()), int(np.abs(q["b1"]).max()),
                                            int(np.abs(q["b2"]).max())),
             "validation, temporary 5-way layer%s: float model after stage 1 %s, %s class-balanced, %s binarised "
             "(classes 3-5 vs 1-2); k_convfeat_s16 features %s, %s class-balanced, %s binarised"
             % (" (trained alone over the frozen auto-encoder features; stage 1 is that)" if a.method == "ae" else
                " (trained alone over the frozen DrLIM features; stage 1 is that)" if a.method == "drlim" else "",
                pct(float_val["acc"]), pct(float_val["balanced"]), pct(float_val["lethal"]), pct(fixed_val["acc"]),
                pct(fixed_val["balanced"]), pct(fixed_val["lethal"])),
             "float model vs k_convfeat_s16 on the validation windows (max, mean |error| of 1.0; share of "
             "5-way decisions changed): the trained float weights %.5f, %.5f, %.2f%%; the stored weights as reals "
             "(int / 2^frac: the "
             "kernel's own rounding only) %.6f, %.6f, %.2f%%; post-training quantisation of the stage-1 float network "
             "(before stage 2) %.5f, %.5f, %.2f%%"
             % (lat["max"], lat["mean"], 100 * lat["changed"], deq["max"], deq["mean"], 100 * deq["changed"],
                ptq["max"], ptq["mean"], 100 * ptq["changed"]),
             "W0 over k_convfeat_s16 features (stored weights, arg-max of the 5 regressions): train %s, %s "
             "class-balanced, %s binarised; validation %s, %s class-balanced, %s binarised; validation per class: %s"
             % (pct(w0_tr["acc"]), pct(w0_tr["balanced"]), pct(w0_tr["lethal"]), pct(w0_va["acc"]),
                pct(w0_va["balanced"]), pct(w0_va["lethal"]),
                ", ".join("%s %s" % (CLASS_NAMES[c], pct(w0_va["per"][c])) for c in range(CLASSES)))]
    if aer is not None:
        extra.insert(2, "auto-encoder (layer-wise, every window of the training logs, %d + %d epochs): "
                        "validation reconstruction MSE layer 1 %.5f (window standardised per channel), layer 2 "
                        "%.5f (%.3f of the pooled layer-1 maps' variance)"
                     % (a.ae_epochs1, a.ae_epochs2, aer["val1"], aer["val2"], aer["rel2"]))
    if dlr is not None:
        extra.insert(2, "DrLIM pairs (lrv-dataset --pairs; both windows of a pair from one log): training %d similar "
                        "(co-located), %d dissimilar; validation (seed %d) %d similar, %d dissimilar; windows %d "
                        "(training logs %d, validation %d); per dataset (train similar/dissimilar, validation "
                        "similar/dissimilar): %s"
                     % (dlr["train_sim"], dlr["train_dis"], a.val_seed, dlr["val_sim"], dlr["val_dis"], dlr["windows"],
                        dlr["train_windows"], dlr["val_windows"],
                        ", ".join("%s %d/%d %d/%d" % ((s_["name"],) + tuple(s_["pairs"])) for s_ in summary)))
        extra.insert(3, "DrLIM (siamese, contrastive loss of seed eq. 2.4, margin %g, %d epochs): validation "
                        "pairs, float model: contrastive loss %.4f (untrained %.4f), %s; k_convfeat_s16 features%s: "
                        "loss %.4f, %s"
                     % (a.margin, a.drlim_epochs, dlr["val"]["loss"], dlr["start"]["loss"],
                        fmt_pairs(dlr["val"]), " of the fine-tuned network" if a.method == "drlim-ft" else "",
                        dlr["fixed"]["loss"], fmt_pairs(dlr["fixed"])))
    run = {"datasets": summary, "config": cfg, "sha256": sha, "extra": extra, "table": tab.tolist()}
    files = outputs(q, ref, w_q23, b_q23, run, golden, a.method)
    dest = {"weights": a.out, "tests": a.tests}
    if a.check:
        dest = {"weights": os.path.join(a.work, "check", "weights"), "tests": os.path.join(a.work, "check", "tests")}
    written = []
    for name, text in sorted(files.items()):
        top, base = name.split("/")
        path = os.path.join(dest[top], base)
        write_file(path, text)
        written.append(path)
    log("wrote %s in %.1f s total" % (", ".join(written), time.time() - t_all))
    if a.check:
        diff = []
        for name in sorted(files):
            top, base = name.split("/")
            try:
                with open(os.path.join({"weights": a.out, "tests": a.tests}[top], base)) as f1:
                    if f1.read() != files[name]:
                        diff.append(name)
            except OSError:
                diff.append(name)
        if diff:
            log("check: %s differ from this data and configuration" % ", ".join(diff))
            return 1
        log("check: %s and %s are what this data and configuration give" % (a.out, a.tests))
    return 0


if __name__ == "__main__":
    sys.exit(main())

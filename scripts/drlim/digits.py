#!/usr/bin/python3
"""digits.py - DrLIM on MNIST fours and nines (seed 2.3.2 and 2.3.3).

Three DrLIM runs of the convolutional G_W of seed figure 2.3 (C1 15 maps 6x6,
S2 2x2 subsampling, C3 30 maps 9x9, F 2 units) with the contrastive loss of
equation 2.4:
  plain        the digits, pairs = 5 Euclidean nearest neighbours (fig. 2.4)
  shift-nn     the digits and their -6, -3, +3, +6 px horizontal shifts,
               pairs = 5 nearest neighbours in that set (fig. 2.5)
  shift-prior  the same set, pairs = the prior knowledge of 2.3.3 (fig. 2.7)
and LLE (scikit-learn, 5 neighbours, 2-D) on the plain and the shifted sets
(fig. 2.6).  Measured on the test digits: the 5-NN accuracy of 4 against 9 in
the 2-D output (the training digits' outputs the references), and the shift
ratio: the mean distance between the outputs of one digit's five copies over
the mean distance between copies of two different digits (1 = shifts move a
digit as far as changing it; near 0 = invariant).

Data: the MNIST test set (the only MNIST here), its 982 fours and 1009 nines;
each class is split by a permutation drawn from --seed, the first 3/4 for
training and the rest for test (the seed's 3000 + 3000 against 1000 + 1000).
Writes digits.json, digits_<run>.png and digits_loss.png to --out."""

import argparse
import json
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import drlim_common as C  # noqa: E402

SHIFTS = (0, -6, -3, 3, 6)
TAG = "digits"


def split(x, y, seed, train_share=0.75, per_class=None):
    """Fours and nines, each class permuted by seed, the first train_share
    of it training; per_class (quick checks) keeps only that many of each."""
    rng = np.random.default_rng(seed)
    tr, te = [], []
    for c in (4, 9):
        idx = rng.permutation(np.flatnonzero(y == c))
        if per_class:
            idx = idx[:per_class]
        n = int(round(train_share * len(idx)))
        tr.append(idx[:n])
        te.append(idx[n:])
    tr, te = np.concatenate(tr), np.concatenate(te)
    return tr, te


def shift_images(img, s):
    """Horizontal shift by s pixels (positive: right), zeros shifted in."""
    out = np.zeros_like(img)
    if s > 0:
        out[..., s:] = img[..., :-s]
    elif s < 0:
        out[..., :s] = img[..., -s:]
    else:
        out[...] = img
    return out


def shifted_set(img):
    """The five copies of each digit: index s * n + i is digit i shifted by
    SHIFTS[s]."""
    return np.concatenate([shift_images(img, s) for s in SHIFTS])


def prior_pairs(nn, n):
    """Seed 2.3.3's prior-knowledge pairs on the shifted set of n digits whose
    5 nearest neighbours (among the unshifted digits) are nn [n, 5]: each
    digit is paired with (a) its neighbours, (b) its 4 shifts, (c) its
    neighbours' shifts, and each of its shifts with (d) all of those; i.e.
    every copy of digit i with every copy of i and of its neighbours."""
    ns = len(SHIFTS)
    pairs = []
    for i in range(n):
        group = np.array([s * n + j for s in range(ns) for j in [i, *nn[i]]])
        for s in range(ns):
            a = s * n + i
            pairs.extend((min(a, b), max(a, b)) for b in group if b != a)
    return np.unique(np.array(pairs, dtype=np.int64), axis=0)


def make_net():
    import torch.nn as nn
    return nn.Sequential(
        nn.Conv2d(1, 15, 6), nn.Tanh(),          # C1: 15 x 23 x 23
        nn.AvgPool2d(2), nn.Tanh(),              # S2: 15 x 11 x 11
        nn.Conv2d(15, 30, 9), nn.Tanh(),         # C3: 30 x 3 x 3
        nn.Flatten(), nn.Linear(270, 2))         # F3: 2


def epoch_sampler(similar, n, per_epoch, seed):
    """Per epoch: per_epoch similar pairs (all if fewer, else a fresh random
    subset) and as many random dissimilar ones."""
    keys = np.sort(C.pair_keys(similar, n))

    def sample(ep):
        rng = np.random.default_rng([seed, ep])
        sim = similar if len(similar) <= per_epoch else \
            similar[rng.choice(len(similar), per_epoch, replace=False)]
        dis = C.sample_dissimilar(rng, n, len(sim), keys)
        return np.concatenate([sim, dis]), np.concatenate([np.zeros(len(sim)), np.ones(len(dis))])
    return sample


def shift_ratio(z, n, rng, n_random=20000):
    """z: outputs of the shifted set of n digits (index s * n + i).  Mean
    distance between two copies of one digit over that between copies of two
    different digits."""
    zc = z.reshape(len(SHIFTS), n, -1)
    same = []
    for s in range(len(SHIFTS)):
        for t in range(s + 1, len(SHIFTS)):
            same.append(np.linalg.norm(zc[s] - zc[t], axis=1))
    a = rng.integers(0, len(z), n_random)
    b = rng.integers(0, len(z), n_random)
    keep = (a % n) != (b % n)
    diff = np.linalg.norm(z[a[keep]] - z[b[keep]], axis=1)
    return float(np.mean(same) / np.mean(diff))


def plot(path, title, z, digit, shift=None):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    panels = 1 if shift is None else 2
    fig, axes = plt.subplots(1, panels, figsize=(5.5 * panels, 5), squeeze=False)
    ax = axes[0, 0]
    for c, col in ((4, "tab:red"), (9, "tab:blue")):
        m = digit == c
        ax.scatter(z[m, 0], z[m, 1], s=4, c=col, label=f"{c}", alpha=0.6)
    ax.legend(markerscale=3)
    ax.set_title(f"{title}: by digit")
    if shift is not None:
        ax = axes[0, 1]
        cmap = matplotlib.colormaps["viridis"]
        for k, s in enumerate(SHIFTS):
            m = shift == s
            ax.scatter(z[m, 0], z[m, 1], s=4, color=cmap(k / (len(SHIFTS) - 1)),
                       label=f"{s:+d} px", alpha=0.6)
        ax.legend(markerscale=3)
        ax.set_title(f"{title}: by shift")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def run_drlim(name, x_train, similar, args, seed):
    import torch
    torch.manual_seed(seed)
    net = make_net()
    sampler = epoch_sampler(similar, len(x_train), args.pairs_per_epoch, seed)
    C.log(TAG, f"{name}: {len(x_train)} training images, {len(similar)} similar pairs, "
               f"{min(len(similar), args.pairs_per_epoch)} of them and as many dissimilar an epoch")
    losses, secs = C.train_siamese(net, x_train, sampler, args.margin, args.epochs, args.lr,
                                   seed, f"{TAG} {name}", batch=args.batch)
    return net, losses, secs


def experiment(args):
    import torch
    torch.set_num_threads(args.threads)
    x, y = C.load_mnist(C.data_root(args.data))
    tr, te = split(x, y, args.seed, per_class=args.per_class)
    img = (x.astype(np.float32) / 255.0)[:, None]
    x_tr, x_te, y_tr, y_te = img[tr], img[te], y[tr], y[te]
    n_tr, n_te = len(tr), len(te)
    C.log(TAG, f"split (seed {args.seed}): train {n_tr} ({(y_tr == 4).sum()} fours, "
               f"{(y_tr == 9).sum()} nines), test {n_te} ({(y_te == 4).sum()} fours, {(y_te == 9).sum()} nines)")
    xs_tr, xs_te = shifted_set(x_tr), shifted_set(x_te)
    ys_tr, ys_te = np.tile(y_tr, len(SHIFTS)), np.tile(y_te, len(SHIFTS))
    sh_te = np.repeat(SHIFTS, n_te)
    flat = lambda a: a.reshape(len(a), -1)  # noqa: E731
    res = {"split": {"seed": args.seed, "train": int(n_tr), "test": int(n_te),
                     "train_fours": int((y_tr == 4).sum()), "train_nines": int((y_tr == 9).sum()),
                     "test_fours": int((y_te == 4).sum()), "test_nines": int((y_te == 9).sum())},
           "config": {k: getattr(args, k) for k in ("epochs", "pairs_per_epoch", "margin", "lr",
                                                    "batch", "threads")},
           "runs": {}}
    res["pixels_5nn_accuracy"] = {
        "plain": C.knn_accuracy(flat(x_tr), y_tr, flat(x_te), y_te),
        "shifted": C.knn_accuracy(flat(xs_tr), ys_tr, flat(xs_te), ys_te)}
    C.log(TAG, f"5-NN accuracy on raw pixels: plain {res['pixels_5nn_accuracy']['plain']:.3f}, "
               f"shifted {res['pixels_5nn_accuracy']['shifted']:.3f}")
    rng = np.random.default_rng(args.seed + 1000)
    pairs_plain = C.knn_pairs(flat(x_tr), 5)
    pairs_shift = C.knn_pairs(flat(xs_tr), 5)
    pairs_prior = prior_pairs(C.knn_lists(flat(x_tr), 5), n_tr)
    runs = [("plain", x_tr, pairs_plain, x_te, y_te, None),
            ("shift-nn", xs_tr, pairs_shift, xs_te, ys_te, sh_te),
            ("shift-prior", xs_tr, pairs_prior, xs_te, ys_te, sh_te)]
    losses_all = {}
    for k, (name, xtrain, pairs, xtest, ytest, shtest) in enumerate(runs):
        net, losses, secs = run_drlim(name, xtrain, pairs, args, args.seed + 10 * (k + 1))
        z_tr, z_te = C.embed(net, xtrain), C.embed(net, xtest)
        ytrain = y_tr if shtest is None else ys_tr
        r = {"method": "DrLIM", "similar_pairs": int(len(pairs)), "train_seconds": round(secs, 1),
             "loss_first": losses[0], "loss_last": losses[-1],
             "knn_accuracy": C.knn_accuracy(z_tr, ytrain, z_te, ytest)}
        if shtest is not None:
            r["shift_ratio"] = shift_ratio(z_te, n_te, rng)
        # Every run also sees the shifted test digits: the plain net's ratio
        # says how far shifts it never trained on move its output.
        else:
            r["shift_ratio"] = shift_ratio(C.embed(net, xs_te), n_te, rng)
        res["runs"][f"drlim {name}"] = r
        losses_all[name] = losses
        C.log(TAG, f"DrLIM {name}: 5-NN accuracy {r['knn_accuracy']:.3f}, shift ratio "
                   f"{r['shift_ratio']:.3f}, {secs:.0f} s")
        if args.out:
            plot(os.path.join(args.out, f"digits_drlim_{name}.png"), f"DrLIM {name} (test)",
                 z_te, ytest, shtest)
    if not args.no_lle:
        for name, xtrain, xtest, ytrain, ytest, shtest in (
                ("plain", x_tr, x_te, y_tr, y_te, None),
                ("shift-nn", xs_tr, xs_te, ys_tr, ys_te, sh_te)):
            # LLE is transductive: it embeds training and test digits together
            # on the 5-NN graph of all of them; measured on the test digits.
            t0 = time.time()
            z = C.lle_sklearn(np.concatenate([flat(xtrain), flat(xtest)]).astype(np.float64), 5, 2,
                              seed=args.seed)
            z_tr, z_te = z[:len(xtrain)], z[len(xtrain):]
            r = {"method": "LLE", "seconds": round(time.time() - t0, 1),
                 "knn_accuracy": C.knn_accuracy(z_tr, ytrain, z_te, ytest)}
            if shtest is not None:
                r["shift_ratio"] = shift_ratio(z_te, n_te, rng)
            res["runs"][f"lle {name}"] = r
            C.log(TAG, f"LLE {name}: 5-NN accuracy {r['knn_accuracy']:.3f}"
                       + (f", shift ratio {r['shift_ratio']:.3f}" if shtest is not None else "")
                       + f", {r['seconds']:.0f} s")
            if args.out:
                plot(os.path.join(args.out, f"digits_lle_{name}.png"), f"LLE {name} (test)",
                     z_te, ytest, shtest)
    if args.out:
        plot_losses(os.path.join(args.out, "digits_loss.png"), losses_all)
        with open(os.path.join(args.out, "digits.json"), "w") as f:
            json.dump(res, f, indent=1)
    return res


def plot_losses(path, losses):
    C.plot_curves(path, [(name, np.arange(1, len(l) + 1), l) for name, l in losses.items()])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", help="shared data folder (default $LRV_DATA, else ../shared/data)")
    ap.add_argument("--out", default="build/drlim", help="output folder (default build/drlim)")
    ap.add_argument("--seed", type=int, default=1, help="the split, pairs and initial weights (default 1)")
    C.add_training_args(ap, epochs=12, batch=128)
    ap.add_argument("--pairs-per-epoch", type=int, default=10000,
                    help="similar pairs an epoch, as many dissimilar (default 10000)")
    ap.add_argument("--per-class", type=int, help="keep only this many digits of each class")
    ap.add_argument("--no-lle", action="store_true", help="skip the LLE baselines")
    C.run_experiment(ap.parse_args(), experiment, TAG)


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""faces.py - face verification with a DrLIM siamese network (seed chapter 3,
table 3.1) on the AT&T (ORL) faces.

G_W is the C1-S2-C3-S4-C5-F6 network of seed 3.3.2 on 56x46 images (the
92x112 originals averaged over 2x2 blocks): C1 15 maps 7x7 (50x40), S2 2x2
subsampling, C3 45 maps 6x6 (20x15) partially connected to S2 (each map sees
4 or 5 of the 15, 197 connections: 7137 parameters, the seed's 7128), S4 4x3
subsampling (5x5), C5 250 maps 5x5 (1x1), F6 50 outputs.  Subsampling layers
average, then scale and shift each map by trainable coefficients (LeNet-5).

Split (seed 3.3.1): SET1 = subjects 1-35, SET2 = subjects 36-40.  Training
uses subjects 1-30 of SET1: of their pairs, 750 genuine and 750 impostor ones
drawn by --seed are the seed's validation set (unused pairs of seen
subjects), the other 600 genuine pairs and, every epoch, as many fresh random
impostor pairs from the rest train the net.  Subjects 31-35 are a second
validation set of unseen people (all 1225 pairs of their 50 images, 225
genuine): the epoch kept is the one with the lowest FR at 5% FA on it (ties:
lower loss on it).  The seed's validation cannot do that job: its images are
training images, and its error keeps falling while the test error rises.
Measured: FR at FA 10, 7.5 and 5% on
  validation  the seed's 1500 validation pairs, scored by -||G(x1) - G(x2)||;
  unseen val  the pairs of subjects 31-35, the same way;
  test        the Gaussian-model verification of seed 3.4: each SET2 subject
              modelled by the mean and covariance of the outputs of its
              images 1-5 (covariance + trace/50 on the diagonal: five
              samples in 50-D are singular), the probes its images 6-10
              (25 genuine claims) and the other subjects' images 6-10
              (100 impostor claims); Prob(genuine) = rho_g / (rho_g + rho_i)
              with rho_i the mean rho_g of the subject's impostor probes;
  test pairs  all 1225 pairs of SET2 images (225 genuine), by distance.
Writes faces.json, faces_roc.png and faces_loss.png to --out."""

import argparse
import json
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import drlim_common as C  # noqa: E402

TAG = "faces"
FA_RATES = (0.10, 0.075, 0.05)
SEED_TABLE = {"test": (0.00, 1.00, 1.00), "validation": (0.00, 0.00, 0.25)}


def load_faces(root, subjects=range(1, 41)):
    """(images float32 [n, 1, 56, 46] in [0, 1], subject [n], image number [n])."""
    d = os.path.join(root, "orl_faces")
    xs, subj, num = [], [], []
    for s in subjects:
        for k in range(1, 11):
            im = C.read_pgm(os.path.join(d, f"s{s}", f"{k}.pgm")).astype(np.float32) / 255.0
            h, w = im.shape
            xs.append(im.reshape(h // 2, 2, w // 2, 2).mean((1, 3)))
            subj.append(s)
            num.append(k)
    return np.stack(xs)[:, None], np.array(subj), np.array(num)


def c3_mask():
    """C3's connection table (45 maps x 15 inputs): map j sees the 4 or 5
    inputs following j mod 15 (5 for j < 17): 197 connections, a pattern that
    breaks the symmetry as LeNet-5's table does."""
    m = np.zeros((45, 15), dtype=np.float32)
    for j in range(45):
        for t in range(5 if j < 17 else 4):
            m[j, (j + t * (1 + j // 15)) % 15] = 1
    return m


def make_net():
    import torch
    import torch.nn as nn

    class Subsample(nn.Module):
        def __init__(self, c, k):
            super().__init__()
            self.pool = nn.AvgPool2d(k)
            self.w = nn.Parameter(torch.ones(1, c, 1, 1))
            self.b = nn.Parameter(torch.zeros(1, c, 1, 1))

        def forward(self, x):
            return torch.tanh(self.pool(x) * self.w + self.b)

    class MaskedConv(nn.Conv2d):
        def __init__(self, mask, k):
            super().__init__(mask.shape[1], mask.shape[0], k)
            self.register_buffer("mask", torch.as_tensor(mask)[:, :, None, None])

        def forward(self, x):
            return self._conv_forward(x, self.weight * self.mask, self.bias)

    return nn.Sequential(
        nn.Conv2d(1, 15, 7), nn.Tanh(),          # C1 15 x 50 x 40
        Subsample(15, 2),                        # S2 15 x 25 x 20
        MaskedConv(c3_mask(), 6), nn.Tanh(),     # C3 45 x 20 x 15
        Subsample(45, (4, 3)),                   # S4 45 x 5 x 5
        nn.Conv2d(45, 250, 5), nn.Tanh(),        # C5 250 x 1 x 1
        nn.Flatten(), nn.Linear(250, 50))        # F6 50


def augment(x, gen, max_shift=2):
    """Each image mirrored left-right with probability 1/2 and shifted by up
    to max_shift pixels each way (edges replicated): faces of one person
    differ by such changes, and 300 images are few for 330k weights."""
    import torch
    n, _, h, w = x.shape
    flip = torch.rand(n, generator=gen) < 0.5
    x = torch.where(flip[:, None, None, None], x.flip(3), x)
    pad = torch.nn.functional.pad(x, (max_shift,) * 4, mode="replicate")
    dy = torch.randint(0, 2 * max_shift + 1, (n,), generator=gen)
    dx = torch.randint(0, 2 * max_shift + 1, (n,), generator=gen)
    rows = (dy[:, None] + torch.arange(h)[None])[:, :, None].expand(n, h, w)
    cols = (dx[:, None] + torch.arange(w)[None])[:, None, :].expand(n, h, w)
    return pad[torch.arange(n)[:, None, None], 0, rows, cols][:, None]


def set1_pairs(subj, rng, n_val=750):
    """SET1's pairs split as the docstring says: (train genuine, the
    impostor pool, validation pairs [1500, 2], validation labels)."""
    n = len(subj)
    a, b = np.triu_indices(n, 1)
    gen = np.flatnonzero(subj[a] == subj[b])
    imp = np.flatnonzero(subj[a] != subj[b])
    gen, imp = rng.permutation(gen), rng.permutation(imp)
    pairs = np.stack([a, b], 1)
    val = np.concatenate([pairs[gen[:n_val]], pairs[imp[:n_val]]])
    val_y = np.concatenate([np.zeros(n_val), np.ones(n_val)])
    return pairs[gen[n_val:]], pairs[imp[n_val:]], val, val_y


def pair_scores(z, pairs):
    return -np.linalg.norm(z[pairs[:, 0]] - z[pairs[:, 1]], axis=1)


def val_measure(net, x, val, val_y, margin):
    import torch
    z = C.embed(net, x)
    s = pair_scores(z, val)
    loss = C.contrastive_loss(torch.as_tensor(-s), torch.as_tensor(val_y), margin).item()
    fr = C.fr_at_fa(s[val_y == 0], s[val_y == 1], FA_RATES)
    return fr, loss, s


def gaussian_verification(z, subj, num, reg_share=1.0):
    """Seed 3.4 on the outputs z of SET2; returns (genuine probabilities,
    impostor probabilities)."""
    from scipy.special import logsumexp
    d = z.shape[1]
    gen, imp = [], []
    probes = num > 5
    for c in np.unique(subj):
        m = z[(subj == c) & ~probes]
        mu = m.mean(0)
        cov = np.cov(m, rowvar=False) if len(m) > 1 else np.zeros((d, d))
        cov += np.eye(d) * (reg_share * np.trace(cov) / d + 1e-6)
        inv = np.linalg.inv(cov)
        _, logdet = np.linalg.slogdet(cov)
        diff = z[probes] - mu
        logp = -0.5 * (np.einsum("ij,jk,ik->i", diff, inv, diff) + logdet + d * np.log(2 * np.pi))
        is_gen = subj[probes] == c
        log_rho_imp = logsumexp(logp[~is_gen]) - np.log((~is_gen).sum())
        prob = 1.0 / (1.0 + np.exp(np.clip(log_rho_imp - logp, -700, 700)))
        gen.extend(prob[is_gen])
        imp.extend(prob[~is_gen])
    return np.array(gen), np.array(imp)


def experiment(args):
    import copy
    import torch
    torch.set_num_threads(args.threads)
    x, subj, num = load_faces(C.data_root(args.data))
    s1, sv, s2 = subj <= 30, (subj > 30) & (subj <= 35), subj > 35
    x1, subj1 = x[s1], subj[s1]
    xv, subjv = x[sv], subj[sv]
    x2, subj2, num2 = x[s2], subj[s2], num[s2]
    rng = np.random.default_rng(args.seed)
    tr_gen, imp_pool, val, val_y = set1_pairs(subj1, rng)
    a, b = np.triu_indices(len(xv), 1)
    uval = np.stack([a, b], 1)
    uval_y = (subjv[a] != subjv[b]).astype(np.float64)
    C.log(TAG, f"subjects 1-30, {len(x1)} images: {len(tr_gen)} training genuine pairs, impostor pool "
               f"{len(imp_pool)}, validation {int((val_y == 0).sum())} genuine + {int((val_y == 1).sum())} impostor; "
               f"subjects 31-35: {int((uval_y == 0).sum())} + {int((uval_y == 1).sum())} unseen validation pairs; "
               f"SET2 {len(x2)} images")

    def sampler(ep):
        r = np.random.default_rng([args.seed, ep])
        im = imp_pool[r.choice(len(imp_pool), len(tr_gen), replace=False)]
        return np.concatenate([tr_gen, im]), np.concatenate([np.zeros(len(tr_gen)), np.ones(len(im))])

    torch.manual_seed(args.seed)
    net = make_net()
    best, history = [None], []

    def on_epoch(ep, train_loss):
        fr, vloss, _ = val_measure(net, x1, val, val_y, args.margin)
        ufr, uloss, _ = val_measure(net, xv, uval, uval_y, args.margin)
        history.append({"epoch": ep + 1, "train_loss": train_loss, "val_loss": vloss, "val_fr": fr,
                        "unseen_val_loss": uloss, "unseen_val_fr": ufr})
        C.log(TAG, f"epoch {ep + 1}: FR at FA 10/7.5/5%: validation "
                   + "/".join(f"{100 * v:.2f}" for v in fr) + " %, unseen validation "
                   + "/".join(f"{100 * v:.2f}" for v in ufr) + f" % (loss {uloss:.4f})")
        key = (ufr[2], uloss)
        if best[0] is None or key < best[0][0]:
            best[0] = (key, ep + 1, copy.deepcopy(net.state_dict()))

    _, t_train = C.train_siamese(net, x1, sampler, args.margin, args.epochs, args.lr, args.seed,
                                 TAG, batch=args.batch, on_epoch=on_epoch,
                                 augment=None if args.no_augment else augment)
    best = best[0]
    net.load_state_dict(best[2])
    fr_val, _, s_val = val_measure(net, x1, val, val_y, args.margin)
    fr_uval, _, s_uval = val_measure(net, xv, uval, uval_y, args.margin)
    z2 = C.embed(net, x2)
    g, i = gaussian_verification(z2, subj2, num2)
    fr_test = C.fr_at_fa(g, i, FA_RATES)
    a, b = np.triu_indices(len(x2), 1)
    tp = np.stack([a, b], 1)
    st = pair_scores(z2, tp)
    same = subj2[a] == subj2[b]
    fr_pairs = C.fr_at_fa(st[same], st[~same], FA_RATES)
    res = {"config": {k: getattr(args, k) for k in ("seed", "epochs", "margin", "lr", "batch", "threads",
                                                    "no_augment")},
           "epoch_kept": best[1], "train_seconds": round(t_train, 1), "history": history,
           "fa_rates": FA_RATES,
           "fr_validation": fr_val, "fr_unseen_validation": fr_uval, "fr_test_gaussian": fr_test, "fr_test_pairs": fr_pairs,
           "test_trials": {"gaussian_genuine": int(len(g)), "gaussian_impostor": int(len(i)),
                           "pairs_genuine": int(same.sum()), "pairs_impostor": int((~same).sum())},
           "seed_table_3_1": SEED_TABLE}
    C.log(TAG, f"kept epoch {best[1]} of {args.epochs}")
    for name, v in (("validation", fr_val), ("unseen validation", fr_uval), ("test (Gaussian model)", fr_test), ("test pairs", fr_pairs)):
        C.log(TAG, f"{name}: FR at FA 10/7.5/5% = " + "/".join(f"{100 * q:.2f}" for q in v) + " %")
    if args.out:
        plot_roc(os.path.join(args.out, "faces_roc.png"),
                 [("validation pairs", s_val[val_y == 0], s_val[val_y == 1]),
                  ("unseen validation pairs", s_uval[uval_y == 0], s_uval[uval_y == 1]),
                  ("test, Gaussian model", g, i), ("test pairs", st[same], st[~same])])
        plot_history(os.path.join(args.out, "faces_loss.png"), history)
        with open(os.path.join(args.out, "faces.json"), "w") as f:
            json.dump(res, f, indent=1)
    return res


def plot_roc(path, curves):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5, 4))
    for name, g, i in curves:
        fa, fr = C.roc(np.asarray(g), np.asarray(i))
        ax.plot(100 * fa, 100 * fr, label=name, drawstyle="steps-post")
    for fa in FA_RATES:
        ax.axvline(100 * fa, color="grey", lw=0.5, ls=":")
    ax.set_xlim(0, 30)
    ax.set_xlabel("false accept %")
    ax.set_ylabel("false reject %")
    ax.set_title("AT&T faces: ROC")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def plot_history(path, history):
    ep = [h["epoch"] for h in history]
    C.plot_curves(path, [("training", ep, [h["train_loss"] for h in history]),
                         ("validation (seen subjects)", ep, [h["val_loss"] for h in history]),
                         ("validation (subjects 31-35)", ep, [h["unseen_val_loss"] for h in history])])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", help="shared data folder (default $LRV_DATA, else ../shared/data)")
    ap.add_argument("--out", default="build/drlim", help="output folder (default build/drlim)")
    ap.add_argument("--seed", type=int, default=1, help="pairs, split of SET1's pairs, initial weights (default 1)")
    C.add_training_args(ap, epochs=20, batch=64)
    ap.add_argument("--no-augment", action="store_true", help="train on the images as they are")
    C.run_experiment(ap.parse_args(), experiment, TAG)


if __name__ == "__main__":
    main()

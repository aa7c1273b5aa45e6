#!/usr/bin/python3
"""rendered.py - DrLIM on one rendered object under changing light (seed
2.3.4, NORB's airplane), against LLE on the same neighbour graph.

Data: the 972 images lrv-objrender writes (an airplane of boxes rendered by
lrv's OSMesa renderer at 18 azimuths x 9 elevations x 6 lights, 32x32 grey),
split at random by --seed into 660 training and 312 test images as the seed
does.  Neighbours: two images are similar when their azimuths are at most one
step apart (circularly) and their elevations at most one step, whatever the
lights (this 8-neighbourhood is what gives the seed's count: 10989 similar
pairs of 660 images); every other training pair is dissimilar.
G_W: a 2-layer fully connected net, 1024 inputs -> 20 tanh hidden -> 3
outputs (seed 2.3.1), loss of equation 2.4, all similar pairs and as many
fresh random dissimilar ones an epoch.  LLE: our LLE on the same graph over
all 972 images (it is transductive), 3-D.
Measured on the test images:
  azimuth, elevation error  read back from the 3-D output by 5-NN regression
               on the training images' outputs (the circular mean of their
               azimuths; the mean of their elevations), mean absolute error
               in degrees (chance: 90 and about 13.3);
  light/step   the mean output distance between two test images of one view
               under different lights over that between two test images one
               azimuth step apart under one light (< 1: light moves the
               output less than a view step does);
  light read back  5-NN classification of the light (6 classes) from the
               output: chance (16.7%) if the output ignores light.
Writes rendered.json and rendered_<method>.png to --out."""

import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import drlim_common as C  # noqa: E402

TAG = "rendered"
N_AZ, N_EL, N_LIGHT = 18, 9, 6


def load_object(folder):
    """(images float32 [972, 1024] in [0, 1], azimuth index, elevation index, light)."""
    meta = np.loadtxt(os.path.join(folder, "object.txt"), dtype=np.int64, comments="#")
    raw = np.fromfile(os.path.join(folder, "object.u8"), dtype=np.uint8)
    x = raw.reshape(len(meta), -1).astype(np.float32) / 255.0
    return x, meta[:, 1] // 20, (meta[:, 2] - 30) // 5, meta[:, 3]


def similar_pairs(az, el):
    """Unordered pairs (i < j) of images at most one azimuth step (circular)
    and one elevation step apart, any light."""
    n = len(az)
    a, b = np.triu_indices(n, 1)
    daz = np.abs(az[a] - az[b])
    daz = np.minimum(daz, N_AZ - daz)
    keep = (daz <= 1) & (np.abs(el[a] - el[b]) <= 1)
    return np.stack([a[keep], b[keep]], 1)


def make_net(n_in):
    import torch.nn as nn
    return nn.Sequential(nn.Linear(n_in, 20), nn.Tanh(), nn.Linear(20, 3))


def circ_mean_deg(deg, axis):
    r = np.deg2rad(deg)
    return np.rad2deg(np.arctan2(np.sin(r).mean(axis), np.cos(r).mean(axis))) % 360


def view_errors(z_tr, az_tr, el_tr, z_te, az_te, el_te, k=5):
    """(azimuth MAE, elevation MAE) in degrees by k-NN regression."""
    from sklearn.neighbors import NearestNeighbors
    _, idx = NearestNeighbors(n_neighbors=k).fit(z_tr).kneighbors(z_te)
    az_hat = circ_mean_deg(20.0 * az_tr[idx], 1)
    d = np.abs(az_hat - 20.0 * az_te) % 360
    el_hat = (30.0 + 5.0 * el_tr[idx]).mean(1)
    return float(np.minimum(d, 360 - d).mean()), float(np.abs(el_hat - (30.0 + 5.0 * el_te)).mean())


def light_step_ratio(z, az, el, light):
    """Mean distance of same-view, other-light pairs over that of one-azimuth-
    step, same-light pairs, among the rows given."""
    a, b = np.triu_indices(len(z), 1)
    d = np.linalg.norm(z[a] - z[b], axis=1)
    same_view = (az[a] == az[b]) & (el[a] == el[b]) & (light[a] != light[b])
    daz = np.abs(az[a] - az[b])
    step = (np.minimum(daz, N_AZ - daz) == 1) & (el[a] == el[b]) & (light[a] == light[b])
    return float(d[same_view].mean() / d[step].mean()), int(same_view.sum()), int(step.sum())


def measure(name, z_tr, z_te, tr, te, az, el, light):
    e_az, e_el = view_errors(z_tr, az[tr], el[tr], z_te, az[te], el[te])
    ratio, n_light, n_step = light_step_ratio(z_te, az[te], el[te], light[te])
    acc_light = C.knn_accuracy(z_tr, light[tr], z_te, light[te])
    C.log(TAG, f"{name}: azimuth error {e_az:.1f} deg, elevation error {e_el:.1f} deg, "
               f"light/step {ratio:.3f} ({n_light} light pairs, {n_step} step pairs), "
               f"light read back by 5-NN {100 * acc_light:.1f}% (chance 16.7%)")
    return {"azimuth_mae_deg": e_az, "elevation_mae_deg": e_el, "light_step_ratio": ratio,
            "light_pairs": n_light, "step_pairs": n_step, "light_5nn_accuracy": acc_light}


def plot3d(path, title, z, az, el, light):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig = plt.figure(figsize=(15, 4.6))
    for k, (vals, lab, cmap) in enumerate(((20 * az, "azimuth (deg)", "hsv"),
                                           (30 + 5 * el, "elevation (deg)", "viridis"),
                                           (light, "light", "tab10"))):
        ax = fig.add_subplot(1, 3, k + 1, projection="3d")
        sc = ax.scatter(z[:, 0], z[:, 1], z[:, 2], c=vals, cmap=cmap, s=8)
        fig.colorbar(sc, ax=ax, shrink=0.6, label=lab)
        ax.set_title(f"{title}: by {lab.split()[0]}")
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


def experiment(args):
    import torch
    torch.set_num_threads(args.threads)
    folder = args.images
    if not folder:
        folder = os.path.join(args.out, "object")
        binp = os.path.join(C.REPO, "build", "bin", "lrv-objrender")
        C.log(TAG, f"rendering with {binp} into {folder}")
        subprocess.run([binp, "-o", folder], check=True,
                       env=dict(os.environ, LP_NUM_THREADS=os.environ.get("LP_NUM_THREADS", "1")))
    x, az, el, light = load_object(folder)
    rng = np.random.default_rng(args.seed)
    perm = rng.permutation(len(x))
    tr, te = np.sort(perm[:args.n_train]), np.sort(perm[args.n_train:])
    mu = x[tr].mean(0)
    xn = (x - mu).astype(np.float32)
    sim = similar_pairs(az[tr], el[tr])
    n_tr = len(tr)
    n_all = n_tr * (n_tr - 1) // 2
    C.log(TAG, f"split (seed {args.seed}): {len(tr)} training, {len(te)} test images; "
               f"{len(sim)} similar and {n_all - len(sim)} dissimilar training pairs (seed: 10989 and 206481)")
    keys = np.sort(C.pair_keys(sim, n_tr))

    def sampler(ep):
        r = np.random.default_rng([args.seed, ep])
        dis = C.sample_dissimilar(r, n_tr, args.dissimilar_share * len(sim), keys)
        return np.concatenate([sim, dis]), np.concatenate([np.zeros(len(sim)), np.ones(len(dis))])

    torch.manual_seed(args.seed)
    net = make_net(x.shape[1])
    losses, secs = C.train_siamese(net, xn[tr], sampler, args.margin, args.epochs, args.lr,
                                   args.seed, TAG, batch=args.batch)
    res = {"config": {k: getattr(args, k) for k in ("seed", "n_train", "epochs", "margin", "lr", "batch",
                                                    "dissimilar_share", "threads")},
           "similar_pairs": int(len(sim)), "dissimilar_pairs": int(n_all - len(sim)),
           "train_seconds": round(secs, 1), "loss_first": losses[0], "loss_last": losses[-1], "runs": {}}
    z = C.embed(net, xn)
    res["runs"]["drlim"] = measure("DrLIM", z[tr], z[te], tr, te, az, el, light)
    res["runs"]["pixels"] = measure("pixels", x[tr], x[te], tr, te, az, el, light)
    t0 = time.time()
    nb = C.neighbour_lists(similar_pairs(az, el), len(x))
    zl = C.lle_graph(x.astype(np.float64), nb, 3, seed=args.seed)
    res["runs"]["lle"] = measure("LLE", zl[tr], zl[te], tr, te, az, el, light)
    res["runs"]["lle"]["seconds"] = round(time.time() - t0, 1)
    if args.out:
        plot3d(os.path.join(args.out, "rendered_drlim.png"), "DrLIM (test)", z[te], az[te], el[te], light[te])
        plot3d(os.path.join(args.out, "rendered_lle.png"), "LLE (test)", zl[te], az[te], el[te], light[te])
        with open(os.path.join(args.out, "rendered.json"), "w") as f:
            json.dump(res, f, indent=1)
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--images", help="folder with object.u8 and object.txt (default: render into OUT/object)")
    ap.add_argument("--out", default="build/drlim", help="output folder (default build/drlim)")
    ap.add_argument("--seed", type=int, default=1, help="split, pairs and initial weights (default 1)")
    ap.add_argument("--n-train", type=int, default=660)
    C.add_training_args(ap, epochs=60, batch=128)
    ap.add_argument("--dissimilar-share", type=int, default=1,
                    help="dissimilar pairs an epoch per similar pair (default 1)")
    C.run_experiment(ap.parse_args(), experiment, TAG)


if __name__ == "__main__":
    main()

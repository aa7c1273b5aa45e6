#!/usr/bin/python3
"""quickcheck.py - the quick checks of the DrLIM experiments for make test
(scripts/run_tests.sh runs it on the host build): a few hundred samples, a
few seconds.  TAP output ("ok N - name", "not ok N - name"), exit status 1 on
any failure.  Without PyTorch, scikit-learn or the shared data, the checks
that need them are reported as skipped ("not ok N # SKIP why").

Checks: the 5-NN pairs are symmetric neighbours; the prior-knowledge pairs
link a digit's shifted copies and its neighbours' copies, and nothing else;
the face pairs are same / different subject as labelled and the validation
pairs are not training pairs; the object's pairs are the views one step
apart whatever the light; the FR-at-FA measure and the Gaussian-model
verification on planted data; our LLE on a k-NN graph equals
scikit-learn's; and the contrastive loss falls when the digit, face and
object networks train briefly."""

import argparse
import os
import sys
import traceback

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

CHECKS = []


def check(needs=()):
    def wrap(f):
        CHECKS.append((f.__name__, f, needs))
        return f
    return wrap


def have(mod):
    try:
        __import__(mod)
        return True
    except ImportError:
        return False


def data_dir():
    import drlim_common as C
    for d in (os.environ.get("LRV_DATA"), os.path.join(C.REPO, "..", "shared", "data"), "/work/shared/data"):
        if d and os.path.isdir(os.path.join(d, "mnist")) and os.path.isdir(os.path.join(d, "orl_faces")):
            return d
    return None


def loss_falls(losses, tag):
    print(f"# {tag}: loss by epoch " + " ".join(f"{v:.4f}" for v in losses))
    assert losses[-1] < 0.9 * losses[0], f"{tag}: the loss did not fall by 10%: {losses}"


# ---- pairs ---------------------------------------------------------------

@check(needs=("sklearn",))
def knn_pairs_are_symmetric_neighbours():
    import drlim_common as C
    rng = np.random.default_rng(3)
    x = rng.normal(size=(120, 7))
    pairs = C.knn_pairs(x, 5)
    d = ((x[:, None] - x[None]) ** 2).sum(-1)
    np.fill_diagonal(d, np.inf)
    nn = np.argsort(d, 1)[:, :5]
    want = {(min(i, j), max(i, j)) for i in range(len(x)) for j in nn[i]}
    got = {tuple(p) for p in pairs}
    assert got == want, f"{len(got ^ want)} pairs differ from brute force"
    assert all(a < b for a, b in got)


@check()
def prior_pairs_link_shifted_copies():
    import digits
    n, ns = 12, len(digits.SHIFTS)
    rng = np.random.default_rng(4)
    nn = np.array([rng.choice([j for j in range(n) if j != i], 5, replace=False) for i in range(n)])
    pairs = digits.prior_pairs(nn, n)
    got = {tuple(p) for p in pairs}
    want = set()
    for i in range(n):
        for j in [i, *nn[i]]:
            for s in range(ns):
                for t in range(ns):
                    a, b = s * n + i, t * n + j
                    if a != b:
                        want.add((min(a, b), max(a, b)))
    assert got == want, f"{len(got ^ want)} pairs differ"
    # every copy of every digit is linked to every other copy of it
    for i in range(n):
        for s in range(ns):
            for t in range(s + 1, ns):
                assert (s * n + i, t * n + i) in got
    # and nothing links two digits that are not neighbours
    for a, b in got:
        i, j = a % n, b % n
        assert i == j or j in nn[i] or i in nn[j]


@check()
def shifts_move_the_digit():
    import digits
    img = np.zeros((1, 28, 28), dtype=np.float32)
    img[0, 10, 12] = 1
    for s in digits.SHIFTS:
        out = digits.shift_images(img, s)
        assert out[0, 10, 12 + s] == 1 and out.sum() == 1, f"shift {s}"


@check()
def face_pairs_match_subjects():
    import faces
    subj = np.repeat(np.arange(1, 31), 10)
    tr_gen, imp, val, val_y = faces.set1_pairs(subj, np.random.default_rng(5))
    assert (subj[tr_gen[:, 0]] == subj[tr_gen[:, 1]]).all(), "a training genuine pair of two people"
    assert (subj[imp[:, 0]] != subj[imp[:, 1]]).all(), "an impostor pair of one person"
    assert ((subj[val[:, 0]] != subj[val[:, 1]]) == (val_y == 1)).all(), "a mislabelled validation pair"
    assert (val_y == 0).sum() == 750 and (val_y == 1).sum() == 750
    assert len(tr_gen) == 30 * 45 - 750
    k = lambda p: set(map(tuple, np.sort(p, 1)))  # noqa: E731
    assert not (k(val) & (k(tr_gen) | k(imp))), "a validation pair is also a training pair"


@check()
def object_pairs_are_view_neighbours():
    import rendered
    az = np.tile(np.arange(18), 9 * 6)
    el = np.tile(np.repeat(np.arange(9), 18), 6)
    pairs = rendered.similar_pairs(az, el)
    # per view: its 3x3 block of views (elevation clipped), 6 lights each, less itself
    n_view = sum(3 * (3 if 0 < e < 8 else 2) for e in range(9)) * 18
    assert len(pairs) == (n_view * 36 - 972) // 2, len(pairs)
    daz = np.abs(az[pairs[:, 0]] - az[pairs[:, 1]])
    assert (np.minimum(daz, 18 - daz) <= 1).all() and (np.abs(el[pairs[:, 0]] - el[pairs[:, 1]]) <= 1).all()
    got = {tuple(p) for p in pairs}
    assert (0, 17) in got, "azimuths 0 and 340 deg are neighbours"
    assert (0, 18 * 9 * 5) in got, "one view under two lights is a pair"
    assert (0, 2) not in got, "two azimuth steps are not neighbours"


# ---- measures ------------------------------------------------------------

@check()
def fr_at_fa_on_planted_scores():
    import drlim_common as C
    imp = np.arange(100, dtype=float)           # 10% FA: accept scores > 89
    gen = np.array([95.0, 92.0, 89.5, 50.0])
    fr = C.fr_at_fa(gen, imp, (0.10, 0.05))
    assert fr == [0.25, 0.75], fr   # thresholds 89 and 94


@check(needs=("scipy",))
def gaussian_verification_separates_planted_subjects():
    import drlim_common as C
    import faces
    rng = np.random.default_rng(6)
    subj = np.repeat(np.arange(5), 10)
    num = np.tile(np.arange(1, 11), 5)
    z = rng.normal(size=(50, 50)) * 0.1 + rng.normal(size=(5, 50))[subj] * 3
    g, i = faces.gaussian_verification(z, subj, num)
    assert len(g) == 25 and len(i) == 100
    assert C.fr_at_fa(g, i, (0.05,)) == [0.0]
    # and a model of noise alone verifies nobody better than chance
    g, i = faces.gaussian_verification(rng.normal(size=(50, 50)), subj, num)
    assert C.fr_at_fa(g, i, (0.05,))[0] > 0.5


@check(needs=("sklearn", "scipy"))
def lle_on_a_knn_graph_equals_sklearn():
    import drlim_common as C
    rng = np.random.default_rng(7)
    t = np.sort(rng.uniform(0, 3 * np.pi, 300))
    x = np.stack([t * np.cos(t), rng.uniform(0, 5, 300), t * np.sin(t)], 1)
    ours = C.lle_graph(x, list(C.knn_lists(x, 8)), 2)
    ref = C.lle_sklearn(x, 8, 2)
    for k in range(2):
        c = max(abs(np.corrcoef(ours[:, k], ref[:, j])[0, 1]) for j in range(2))
        assert c > 0.99, f"component {k}: |corr| {c:.3f}"


# ---- training ------------------------------------------------------------

@check(needs=("torch", "sklearn", "data"))
def digits_loss_falls():
    import torch
    import drlim_common as C
    import digits
    torch.set_num_threads(1)
    x, y = C.load_mnist(data_dir())
    tr, _ = digits.split(x, y, 1, per_class=150)
    img = (x[tr].astype(np.float32) / 255.0)[:, None]
    pairs = digits.prior_pairs(C.knn_lists(img.reshape(len(img), -1), 5), len(img))
    xs = digits.shifted_set(img)
    torch.manual_seed(1)
    net = digits.make_net()
    sampler = digits.epoch_sampler(pairs, len(xs), 600, 1)
    losses, _ = C.train_siamese(net, xs, sampler, 1.0, 4, 1e-3, 1, "quick digits", batch=64)
    loss_falls(losses, "digits")


@check(needs=("torch", "data"))
def faces_loss_falls():
    import torch
    import drlim_common as C
    import faces
    torch.set_num_threads(1)
    x, subj, _ = faces.load_faces(data_dir(), subjects=range(1, 11))
    assert x.shape[1:] == (1, 56, 46), x.shape
    tr_gen, imp, _, _ = faces.set1_pairs(subj, np.random.default_rng(1), n_val=150)

    def sampler(ep):
        r = np.random.default_rng(ep)
        im = imp[r.choice(len(imp), len(tr_gen), replace=False)]
        return np.concatenate([tr_gen, im]), np.concatenate([np.zeros(len(tr_gen)), np.ones(len(im))])
    torch.manual_seed(1)
    net = faces.make_net()
    assert net(torch.zeros(2, 1, 56, 46)).shape == (2, 50)
    n_c3 = int(faces.c3_mask().sum()) * 36 + 45
    assert abs(n_c3 - 7128) < 20, f"C3 has {n_c3} parameters, the seed 7128"
    losses, _ = C.train_siamese(net, x, sampler, 1.0, 4, 1e-3, 1, "quick faces", batch=32)
    loss_falls(losses, "faces")


@check(needs=("torch",))
def object_loss_falls():
    import torch
    import drlim_common as C
    import rendered
    torch.set_num_threads(1)
    # A stand-in for the rendered views: smooth functions of azimuth and
    # elevation, scaled by a random light, 1024 pixels each.
    rng = np.random.default_rng(8)
    az = np.tile(np.arange(18), 9 * 2)
    el = np.tile(np.repeat(np.arange(9), 18), 2)
    light = np.repeat(np.arange(2), 162)
    freq = rng.normal(size=(4, 1024))
    phase = np.stack([np.cos(az * np.pi / 9), np.sin(az * np.pi / 9), el / 8.0, np.ones(len(az))], 1)
    x = (np.tanh(phase @ freq) * (0.5 + 0.5 * light[:, None])).astype(np.float32)
    sim = rendered.similar_pairs(az, el)
    keys = np.sort(C.pair_keys(sim, len(x)))

    def sampler(ep):
        dis = C.sample_dissimilar(np.random.default_rng(ep), len(x), len(sim), keys)
        return np.concatenate([sim, dis]), np.concatenate([np.zeros(len(sim)), np.ones(len(dis))])
    torch.manual_seed(1)
    net = rendered.make_net(1024)
    losses, _ = C.train_siamese(net, x, sampler, 1.0, 5, 1e-3, 1, "quick object", batch=128)
    loss_falls(losses, "object")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--list", action="store_true", help="list the checks and exit")
    args = ap.parse_args()
    if args.list:
        for name, _, needs in CHECKS:
            print(name + (f"  (needs {', '.join(needs)})" if needs else ""))
        return 0
    print(f"1..{len(CHECKS)}", flush=True)
    failed = 0
    for k, (name, f, needs) in enumerate(CHECKS, 1):
        missing = [n for n in needs if (n == "data" and data_dir() is None) or (n != "data" and not have(n))]
        if missing:
            print(f"not ok {k} # SKIP {name}: no {', '.join(missing)} (make deps-train; LRV_DATA)", flush=True)
            continue
        try:
            f()
            print(f"ok {k} - {name}", flush=True)
        except Exception:  # noqa: BLE001 - any failure is this check's
            failed += 1
            print(f"not ok {k} - {name}")
            for line in traceback.format_exc().splitlines():
                print(f"# {line}")
            sys.stdout.flush()
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

"""drlim_common.py - what the three DrLIM experiments share (seed chapter 2):
the contrastive loss of equation 2.4, pair sampling, siamese training,
Locally Linear Embedding on a given neighbour graph, the data loaders and the
measures.  Imported by digits.py, faces.py, rendered.py and quickcheck.py.

Determinism: every random choice draws from a numpy Generator or a torch
seed derived from the one --seed of each script; torch runs on the CPU with
a fixed thread count, so a run repeats exactly on one machine."""

import gzip
import os
import struct
import sys
import time

import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def data_root(arg=None):
    """The shared test data: --data, else $LRV_DATA, else ../shared/data
    beside the repository, else /work/shared/data (as the Makefile does)."""
    for d in (arg, os.environ.get("LRV_DATA"),
              os.path.join(REPO, "..", "shared", "data"), "/work/shared/data"):
        if d and os.path.isdir(d):
            return d
    sys.exit("drlim: no data folder (give --data or set LRV_DATA)")


def log(tag, msg):
    print(f"[drlim {tag}] {msg}", flush=True)


# ---- data ----------------------------------------------------------------

def load_mnist(root):
    """The MNIST test set: (images uint8 [10000, 28, 28], labels uint8)."""
    d = os.path.join(root, "mnist")
    with gzip.open(os.path.join(d, "t10k-images-idx3-ubyte.gz"), "rb") as f:
        magic, n, h, w = struct.unpack(">IIII", f.read(16))
        assert magic == 2051, "not an IDX image file"
        x = np.frombuffer(f.read(n * h * w), dtype=np.uint8).reshape(n, h, w)
    with gzip.open(os.path.join(d, "t10k-labels-idx1-ubyte.gz"), "rb") as f:
        magic, m = struct.unpack(">II", f.read(8))
        assert magic == 2049 and m == n, "not an IDX label file"
        y = np.frombuffer(f.read(m), dtype=np.uint8)
    return x, y


def read_pgm(path):
    """An 8-bit binary PGM (P5) as a uint8 array [h, w]."""
    with open(path, "rb") as f:
        data = f.read()
    tokens, pos = [], 0
    while len(tokens) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos) + 1
            continue
        start = pos
        while not data[pos:pos + 1].isspace():
            pos += 1
        tokens.append(data[start:pos])
    assert tokens[0] == b"P5" and int(tokens[3]) < 256, f"{path}: not an 8-bit P5 PGM"
    w, h = int(tokens[1]), int(tokens[2])
    return np.frombuffer(data[pos + 1:pos + 1 + w * h], dtype=np.uint8).reshape(h, w)


# ---- pairs ---------------------------------------------------------------

def knn_pairs(x, k):
    """Undirected pairs (i < j) linking each row of x to its k Euclidean
    nearest neighbours (the union of both directions), int64 [n_pairs, 2]."""
    from sklearn.neighbors import NearestNeighbors
    nn = NearestNeighbors(n_neighbors=k + 1).fit(x)
    _, idx = nn.kneighbors(x)
    pairs = []
    for i in range(len(x)):
        nb = [j for j in idx[i] if j != i][:k]
        pairs.extend((min(i, j), max(i, j)) for j in nb)
    return np.unique(np.array(pairs, dtype=np.int64), axis=0)


def knn_lists(x, k):
    """Each row's k nearest other rows, int64 [n, k]."""
    from sklearn.neighbors import NearestNeighbors
    _, idx = NearestNeighbors(n_neighbors=k + 1).fit(x).kneighbors(x)
    out = np.empty((len(x), k), dtype=np.int64)
    for i in range(len(x)):
        out[i] = [j for j in idx[i] if j != i][:k]
    return out


def pair_keys(pairs, n):
    """Unordered pairs as int64 keys min * n + max (for membership tests)."""
    a = np.minimum(pairs[:, 0], pairs[:, 1])
    b = np.maximum(pairs[:, 0], pairs[:, 1])
    return a * n + b


def sample_dissimilar(rng, n, count, similar_keys):
    """count random unordered pairs of distinct samples that are not similar."""
    out = np.empty((0, 2), dtype=np.int64)
    sim = np.asarray(similar_keys)
    while len(out) < count:
        m = 2 * (count - len(out)) + 16
        a = rng.integers(0, n, m)
        b = rng.integers(0, n, m)
        keep = a != b
        a, b = a[keep], b[keep]
        bad = np.isin(np.minimum(a, b) * n + np.maximum(a, b), sim)
        out = np.concatenate([out, np.stack([a[~bad], b[~bad]], 1)])
    return out[:count]


def neighbour_lists(pairs, n):
    """The similar pairs as one neighbour list per sample (both directions)."""
    nb = [[] for _ in range(n)]
    for a, b in pairs:
        nb[a].append(b)
        nb[b].append(a)
    return [np.array(sorted(set(v)), dtype=np.int64) for v in nb]


# ---- the contrastive loss and siamese training ---------------------------

def contrastive_loss(d, y, margin):
    """Seed equation 2.4, averaged over the pairs: y = 0 similar, 1 dissimilar;
    d the Euclidean distance of the two outputs."""
    import torch
    return ((1 - y) * 0.5 * d ** 2 + y * 0.5 * torch.clamp(margin - d, min=0) ** 2).mean()


def pair_distance(za, zb):
    import torch
    # A tiny epsilon keeps the gradient of the norm finite at d = 0.
    return torch.sqrt(((za - zb) ** 2).sum(1) + 1e-12)


def train_siamese(net, x, epoch_pairs, margin, epochs, lr, seed, tag, batch=128,
                  on_epoch=None, augment=None):
    """Trains net (shared weights: both members of a pair go through the same
    module) on the pairs epoch_pairs(epoch) returns: (pairs int64 [P, 2],
    labels float [P], 0 similar / 1 dissimilar).  Adam, lr; on_epoch(epoch,
    loss), if given, runs after each epoch (validation; its time is not
    counted); augment(images, generator), if given, distorts each batch's
    images (each member of a pair on its own).  Returns the mean loss of each epoch and the training time in
    seconds."""
    import torch
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    xt = torch.as_tensor(x)
    gen = torch.Generator().manual_seed(seed)
    opt = torch.optim.Adam(net.parameters(), lr=lr)
    losses, t0, train_s = [], time.time(), 0.0
    for ep in range(epochs):
        pairs, labels = epoch_pairs(ep)
        order = rng.permutation(len(pairs))
        pairs, labels = pairs[order], torch.as_tensor(labels[order], dtype=torch.float32)
        net.train()
        tot = 0.0
        for s in range(0, len(pairs), batch):
            p = pairs[s:s + batch]
            xa, xb = xt[p[:, 0]], xt[p[:, 1]]
            if augment is not None:
                xa, xb = augment(xa, gen), augment(xb, gen)
            za, zb = net(xa), net(xb)
            loss = contrastive_loss(pair_distance(za, zb), labels[s:s + batch], margin)
            opt.zero_grad()
            loss.backward()
            opt.step()
            tot += loss.item() * len(p)
        losses.append(tot / len(pairs))
        train_s += time.time() - t0
        log(tag, f"epoch {ep + 1}/{epochs}: loss {losses[-1]:.4f} ({train_s:.0f} s)")
        if on_epoch is not None:
            on_epoch(ep, losses[-1])
        t0 = time.time()
    return losses, train_s


def embed(net, x, batch=512):
    import torch
    net.eval()
    xt = torch.as_tensor(x)
    with torch.no_grad():
        return np.concatenate([net(xt[s:s + batch]).numpy() for s in range(0, len(x), batch)])


# ---- LLE on a given graph ------------------------------------------------

def lle_graph(x, neighbours, dim, reg=1e-3, seed=0):
    """Locally Linear Embedding (Roweis and Saul 2000) of the rows of x with
    the given neighbour list of each row (any sizes), computed as
    scikit-learn's LocallyLinearEmbedding(method='standard') does for its own
    k-NN graph: barycentre weights regularised by reg * trace of the local
    Gram matrix, then the bottom eigenvectors of (I - W)^T (I - W) by ARPACK
    in shift-invert mode, the constant one dropped.  quickcheck.py checks it
    against scikit-learn on a k-NN graph."""
    from scipy.sparse import csr_matrix, eye
    from scipy.sparse.linalg import eigsh
    n = len(x)
    rows, cols, vals = [], [], []
    for i in range(n):
        nb = neighbours[i]
        z = x[nb] - x[i]
        g = z @ z.T
        tr = np.trace(g)
        g.flat[::len(nb) + 1] += reg * tr if tr > 0 else reg
        w = np.linalg.solve(g, np.ones(len(nb)))
        rows.extend([i] * len(nb))
        cols.extend(nb.tolist())
        vals.extend((w / w.sum()).tolist())
    w = csr_matrix((vals, (rows, cols)), shape=(n, n))
    m = eye(n, format="csr") - w
    m = (m.T @ m).tocsr()
    v0 = np.random.default_rng(seed).uniform(-1, 1, n)
    evals, evecs = eigsh(m, dim + 1, sigma=0.0, tol=1e-6, maxiter=100 * n, v0=v0)
    order = np.argsort(evals)
    return evecs[:, order[1:dim + 1]]


def lle_sklearn(x, k, dim, seed=0):
    """scikit-learn's LLE on its own k-NN graph (the same computation)."""
    from sklearn.manifold import LocallyLinearEmbedding
    lle = LocallyLinearEmbedding(n_neighbors=k, n_components=dim, eigen_solver="arpack",
                                 random_state=seed)
    return lle.fit_transform(x)


# ---- measures ------------------------------------------------------------

def knn_accuracy(z_train, y_train, z_test, y_test, k=5):
    from sklearn.neighbors import KNeighborsClassifier
    clf = KNeighborsClassifier(n_neighbors=k).fit(z_train, y_train)
    return float((clf.predict(z_test) == y_test).mean())


def fr_at_fa(genuine_score, impostor_score, fa_rates):
    """False reject rate at each false accept rate, scores higher = more
    genuine: the threshold is the smallest one that accepts at most that
    share of the impostors (ties rejected)."""
    imp = np.sort(np.asarray(impostor_score))[::-1]
    gen = np.asarray(genuine_score)
    out = []
    for fa in fa_rates:
        n_acc = int(np.floor(fa * len(imp) + 1e-9))
        thr = imp[n_acc] if n_acc < len(imp) else -np.inf   # accept only scores > thr
        out.append(float((gen <= thr).mean()))
    return out


def roc(genuine_score, impostor_score):
    """(false accept, false reject) over every threshold."""
    s = np.concatenate([genuine_score, impostor_score])
    thr = np.unique(s)
    fa = np.array([(impostor_score >= t).mean() for t in thr])
    fr = np.array([(genuine_score < t).mean() for t in thr])
    return fa, fr


# ---- the scripts' shared front and back ends -----------------------------------

def add_training_args(ap, epochs, batch):
    """The options every experiment takes: data, output, seed are its own."""
    ap.add_argument("--epochs", type=int, default=epochs, help=f"training epochs (default {epochs})")
    ap.add_argument("--margin", type=float, default=1.0, help="m of equation 2.4 (default 1)")
    ap.add_argument("--lr", type=float, default=1e-3, help="Adam step (default 1e-3)")
    ap.add_argument("--batch", type=int, default=batch, help=f"pairs a batch (default {batch})")
    ap.add_argument("--threads", type=int, default=1, help="torch threads (default 1)")


def run_experiment(args, experiment, tag):
    """Makes the output folder, runs experiment(args) and logs its time."""
    if args.out:
        os.makedirs(args.out, exist_ok=True)
    t0 = time.time()
    experiment(args)
    log(tag, f"done in {time.time() - t0:.0f} s")


def plot_curves(path, curves, xlabel="epoch", ylabel="mean contrastive loss"):
    """One line a (label, xs, ys) of curves, into a small PNG."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5, 3.5))
    for label, xs, ys in curves:
        ax.plot(xs, ys, label=label)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)

"""The paper's teapot trajectory from Python: grasp (a), 1000 instants of 5 ms.

    pip install ./crates/graspforce-py
    python examples/python/teapot.py [GRASP_FILE] [--plot FILE.png]

Prints sigma's range over the trajectory and the instants at which the solution vertex
changes; with matplotlib installed, draws each contact's normal force, sigma, and the
vertex changes (to teapot_forces.png, or the file given with --plot).
"""

import argparse
from pathlib import Path

import numpy as np

import graspforce as gf

HERE = Path(__file__).resolve().parent


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("grasp", nargs="?", default=HERE.parent / "teapot_a.toml", type=Path)
    parser.add_argument("--plot", default="teapot_forces.png", help="figure file (needs matplotlib)")
    args = parser.parse_args()

    grasp = gf.Grasp.load(args.grasp)
    table = grasp.build()  # offline, once per grasp
    info = table.info()
    print(
        f"{args.grasp}: {len(grasp)} contacts, {info['primitive_wrenches']} primitive wrenches, "
        f"{table.vertices} vertices (at most {table.max_adjacency} neighbours), "
        f"epsilon {table.epsilon:.4f}, offline {info['offline_ms']:.2f} ms"
    )

    t, W_ext = gf.teapot_trajectory()
    out = table.solver().solve_batch(W_ext)  # online: every instant, warm-started
    sigma, vertex = out["sigma"], out["vertex"]
    lo, hi = int(np.argmin(sigma)), int(np.argmax(sigma))
    print(f"sigma from {sigma[lo]:.6f} (t = {t[lo]:.3f} s) to {sigma[hi]:.6f} (t = {t[hi]:.3f} s)")
    if (sigma > 1).any():
        print(f"sigma > 1 (more force than the bounds allow) at {(sigma > 1).sum()} instants")

    changes = np.flatnonzero(vertex[1:] != vertex[:-1]) + 1
    print(f"the solution vertex changes {len(changes)} times, {len(np.unique(vertex))} vertices in all:")
    for k in changes:
        print(f"  t = {t[k]:.3f} s: vertex {vertex[k - 1]} -> {vertex[k]} (sigma {sigma[k]:.6f})")

    # Each answer carries the evidence that it is optimal.
    s = table.solver().solve(W_ext[0])
    c = s.certificate
    print(
        f"t = 0: sigma {s.sigma:.6f}, certificate: primal residual {c['primal_residual']:.1e}, "
        f"dual residual {c['dual_residual']:.1e}, duality gap {c['duality_gap']:.1e}"
    )

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("(matplotlib is not installed: no figure)")
        return
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    for i in range(len(grasp)):
        ax1.plot(t, out["local_forces"][:, i, 0], label=f"contact {i + 1}")
    ax1.set_ylabel("normal force f_n (N)")
    ax1.legend(loc="upper right", fontsize="small")
    ax2.plot(t, sigma, color="black")
    for k in changes:
        ax2.axvline(t[k], color="grey", linewidth=0.5, alpha=0.5)
    ax2.set_ylabel("sigma")
    ax2.set_xlabel("t (s); grey: the solution vertex changes")
    fig.suptitle(f"{args.grasp.name}: optimal contact forces over the teapot trajectory")
    fig.tight_layout()
    fig.savefig(args.plot, dpi=120)
    print(f"figure: {args.plot}")


if __name__ == "__main__":
    main()

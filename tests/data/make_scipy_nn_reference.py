"""Produces scipy_nn_reference.json from the points exported by
`cargo test --test scipy_nn_reference -- --ignored export_inputs` (see that test's docs)."""
import json
import sys

import numpy as np
import scipy
from scipy.spatial import cKDTree

src, out = sys.argv[1], sys.argv[2]
sets = {"a": [], "b": []}
with open(src) as f:
    for line in f:
        name, x, y, z = line.split()
        sets[name].append((np.float32(x), np.float32(y), np.float32(z)))
a = np.array(sets["a"], dtype=np.float32).astype(np.float64)
b = np.array(sets["b"], dtype=np.float32).astype(np.float64)
d_ab, _ = cKDTree(b).query(a, k=1)
d_ba, _ = cKDTree(a).query(b, k=1)
pick = lambda n: sorted({0, 1, 2, 7, 42, 100, 777, 1234, 2500, 3999, n - 1})
res = {
    "note": "scipy.spatial.cKDTree(k=1) on float32 inputs widened to float64; see tests/scipy_nn_reference.rs",
    "numpy": np.__version__, "scipy": scipy.__version__,
    "n_a": len(a), "n_b": len(b),
    "mean_a_to_b": float(d_ab.mean()), "mean_b_to_a": float(d_ba.mean()),
    "mean_sq_a_to_b": float((d_ab ** 2).mean()), "mean_sq_b_to_a": float((d_ba ** 2).mean()),
    "max_a_to_b": float(d_ab.max()), "max_b_to_a": float(d_ba.max()),
    "count_a_to_b_below_0.05": int((d_ab < 0.05).sum()), "count_b_to_a_below_0.05": int((d_ba < 0.05).sum()),
    "samples_a_to_b": [[i, float(d_ab[i])] for i in pick(len(a))],
    "samples_b_to_a": [[i, float(d_ba[i])] for i in pick(len(b))],
}
with open(out, "w") as f:
    json.dump(res, f, indent=1)
print(json.dumps({k: v for k, v in res.items() if not k.startswith("samples")}, indent=1))

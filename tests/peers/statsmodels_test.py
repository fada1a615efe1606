#!/usr/bin/python3
"""statsmodels (Debian's python3-statsmodels 0.13) refits what `phenorig model` fitted, on the
same table: stepwise selection (p and AIC criteria) step by step, the final coefficients with
standard errors, t and p values, R^2, adjusted R^2, AIC, VIFs and leave-one-out predictions, and
the five curve forms of `model fit`. Agreement to 1e-8 (relative; the two sides solve the same
least squares with different factorisations, which differ in the last few of double's 16
digits)."""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

try:
    import numpy as np
    import statsmodels.api as sm
    from statsmodels.stats.outliers_influence import variance_inflation_factor
except ImportError as e:
    print("FAIL: statsmodels cannot be imported by /usr/bin/python3 (tools/install-deps.sh installs "
          "python3-statsmodels):", e)
    sys.exit(1)

PHENORIG = sys.argv[1]
RTOL = 1e-8
failures = []


def close(what, ours, theirs, rtol=RTOL, atol=1e-12):
    ours, theirs = float(ours), float(theirs)
    if math.isnan(ours) and math.isnan(theirs):
        return
    if not abs(ours - theirs) <= atol + rtol * abs(theirs):
        failures.append(f"{what}: phenorig {ours!r}, statsmodels {theirs!r}")


def run(*args):
    r = subprocess.run([PHENORIG, "model", *args], capture_output=True, text=True)
    if r.returncode != 0:
        print("FAIL: phenorig model", " ".join(args), "exited", r.returncode, r.stderr)
        sys.exit(1)
    return json.loads(r.stdout)


# A season's table: 48 plants, yield made of voxel volume and height (plus noise), four traits
# that do not matter (two of them correlated with those that do), identifiers carried.
rng = np.random.default_rng(20261218)
n = 48
volume = rng.uniform(0.002, 0.02, n)
height = rng.uniform(0.3, 0.9, n)
width = 0.5 * height + rng.normal(0, 0.05, n)          # correlated, not causal
area = 30 * volume + rng.normal(0, 0.05, n)            # correlated, not causal
hue = rng.uniform(60, 120, n)
leaf_count = rng.integers(8, 30, n).astype(float)
yield_g = 4.0 + 900 * volume + 12 * height + rng.normal(0, 1.5, n)
roughness = rng.uniform(0.01, 0.2, n)
agb = 2.5 * roughness ** 0.6 * np.exp(rng.normal(0, 0.08, n))
columns = {"volume": volume, "height": height, "width": width, "area": area, "hue": hue,
           "leaf_count": leaf_count}

tmp = tempfile.mkdtemp(prefix="phenorig-statsmodels-")
table = os.path.join(tmp, "traits.csv")
with open(table, "w") as f:
    f.write("plant_id,genotype,stage," + ",".join(columns) + ",yield,canopy_roughness,agb\n")
    for i in range(n):
        values = ",".join(repr(float(columns[c][i])) for c in columns)
        f.write(f"P{i:03d},G{i % 3},R4,{values},{yield_g[i]!r},{roughness[i]!r},{agb[i]!r}\n")

names = list(columns)
X_all = {c: columns[c] for c in names}


def ols(selected):
    X = np.column_stack([np.ones(n)] + [X_all[c] for c in selected]) if selected else np.ones((n, 1))
    return sm.OLS(yield_g, X).fit(), X


def stepwise_p(enter=0.05, remove=0.10):
    """Forward entry by the smallest p below enter, then removal of the largest p above remove,
    never revisiting a model: the rules phenorig documents."""
    selected, steps, visited = [], [], {frozenset()}
    while True:
        best, best_p = None, math.inf
        for c in names:
            if c in selected or frozenset(selected + [c]) in visited:
                continue
            p = ols(selected + [c])[0].pvalues[-1]
            if p < enter and p < best_p:
                best, best_p = c, p
        if best is None:
            return selected, steps
        selected.append(best)
        visited.add(frozenset(selected))
        steps.append(("enter", best))
        while True:
            fit = ols(selected)[0]
            worst, worst_p = None, -1
            for j, c in enumerate(selected):
                rest = [s for s in selected if s != c]
                if frozenset(rest) in visited:
                    continue
                p = fit.pvalues[j + 1]
                if p > remove and p > worst_p:
                    worst, worst_p = c, p
            if worst is None:
                break
            selected.remove(worst)
            visited.add(frozenset(selected))
            steps.append(("remove", worst))


def stepwise_aic():
    """Forward by AIC with removal: each step takes the change that lowers AIC most."""
    selected, steps, visited = [], [], {frozenset()}
    while True:
        current = ols(selected)[0].aic
        best, best_aic = None, current
        for c in names:
            if c in selected or frozenset(selected + [c]) in visited:
                continue
            a = ols(selected + [c])[0].aic
            if a < best_aic:
                best, best_aic = c, a
        if best is None:
            return selected, steps
        selected.append(best)
        visited.add(frozenset(selected))
        steps.append(("enter", best))
        while True:
            current = ols(selected)[0].aic
            worst, worst_aic = None, current
            for c in selected:
                rest = [s for s in selected if s != c]
                if frozenset(rest) in visited:
                    continue
                a = ols(rest)[0].aic
                if a < worst_aic:
                    worst, worst_aic = c, a
            if worst is None:
                break
            selected.remove(worst)
            visited.add(frozenset(selected))
            steps.append(("remove", worst))


def check_model(label, ours, selected, steps):
    if ours["selected"] != selected:
        failures.append(f"{label}: selected {ours['selected']}, statsmodels' path selects {selected}")
        return
    if [(s["action"], s["variable"]) for s in ours["steps"]] != steps:
        failures.append(f"{label}: steps {[(s['action'], s['variable']) for s in ours['steps']]}, statsmodels' {steps}")
    fit, X = ols(selected)
    for k, name in enumerate(["intercept"] + selected):
        c = ours["coefficients"][name]
        close(f"{label} {name} estimate", c["estimate"], fit.params[k])
        close(f"{label} {name} std_error", c["std_error"], fit.bse[k])
        close(f"{label} {name} t", c["t"], fit.tvalues[k])
        close(f"{label} {name} p", c["p"], fit.pvalues[k], atol=1e-300)
    close(f"{label} r2", ours["r2"], fit.rsquared)
    close(f"{label} adj_r2", ours["adj_r2"], fit.rsquared_adj)
    close(f"{label} aic", ours["aic"], fit.aic)
    close(f"{label} rmse", ours["rmse"], math.sqrt(fit.ssr / n))
    close(f"{label} f_p", ours["f_p"], fit.f_pvalue, atol=1e-300)
    for k, name in enumerate(selected):
        if len(selected) > 1:
            close(f"{label} vif {name}", ours["vif"][name], variance_inflation_factor(X, k + 1))
    # Leave one out: statsmodels refits without each row.
    for i in range(n):
        keep = np.arange(n) != i
        loo = sm.OLS(yield_g[keep], X[keep]).fit()
        close(f"{label} loocv prediction {i}", ours["predictions"][i]["loocv"], loo.predict(X[i:i + 1])[0])


ours = run("stepwise", "--data", table, "--response", "yield", "--stage", "R4")
check_model("stepwise p", ours, *stepwise_p())
if not {"volume", "height"} <= set(ours["selected"]):
    failures.append(f"stepwise p: the true predictors are volume and height, selected {ours['selected']}")
ours = run("stepwise", "--data", table, "--response", "yield", "--criterion", "aic")
check_model("stepwise aic", ours, *stepwise_aic())

# The curve forms: each a straight line on (ln) x and (ln) y.
fits = run("fit", "--data", table, "--x", "canopy_roughness", "--y", "agb", "--form", "all")
x, y = roughness, agb
forms = {
    "linear": (np.column_stack([np.ones(n), x]), y),
    "power": (np.column_stack([np.ones(n), np.log(x)]), np.log(y)),
    "exponential": (np.column_stack([np.ones(n), x]), np.log(y)),
    "poly2": (np.column_stack([np.ones(n), x, x * x]), y),
    "log": (np.column_stack([np.ones(n), np.log(x)]), y),
}
for form, (X, t) in forms.items():
    got = fits["forms"][form]
    fit = sm.OLS(t, X).fit()
    for k, name in enumerate(got["coefficients"]):
        close(f"fit {form} {name} estimate", got["coefficients"][name]["estimate"], fit.params[k])
        close(f"fit {form} {name} std_error", got["coefficients"][name]["std_error"], fit.bse[k])
        close(f"fit {form} {name} p", got["coefficients"][name]["p"], fit.pvalues[k], atol=1e-300)
    close(f"fit {form} p", got["p"], fit.f_pvalue, atol=1e-300)

    def curve(params, xs):
        a, b = params[0], params[1]
        if form == "linear":
            return a + b * xs
        if form == "power":
            return math.exp(a) * xs ** b
        if form == "exponential":
            return math.exp(a) * np.exp(b * xs)
        if form == "poly2":
            return a + b * xs + params[2] * xs * xs
        return a + b * np.log(xs)

    predicted = curve(fit.params, x)
    close(f"fit {form} r2", got["r2"], 1 - np.sum((predicted - y) ** 2) / np.sum((y - y.mean()) ** 2))
    loo = np.array([curve(sm.OLS(t[np.arange(n) != i], X[np.arange(n) != i]).fit().params, x[i:i + 1])[0] for i in range(n)])
    rmse = math.sqrt(np.mean((loo - y) ** 2))
    close(f"fit {form} loocv rmse", got["loocv"]["rmse"], rmse)
    close(f"fit {form} loocv rrmse", got["loocv"]["rrmse"], 100 * rmse / y.mean())
    close(f"fit {form} loocv ase", got["loocv"]["ase"], 100 * np.mean((loo - y) / y))
    close(f"fit {form} loocv mpse", got["loocv"]["mpse"], 100 * np.mean(np.abs(loo - y) / y))

shutil.rmtree(tmp)
if failures:
    print("FAIL:", len(failures), "disagreements")
    for f in failures[:40]:
        print("  ", f)
    sys.exit(1)
print("ok: stepwise (p and AIC) and five curve forms agree with statsmodels to", RTOL)

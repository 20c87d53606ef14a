"""The same problem by general-purpose optimisers (benches/results/2026-12-15-python-compare.md).

    python benches/python/compare.py PROBLEM.toml

needs the `stickslip` module (python/README.md), `pymoo` and `scipy`. It times, inside
Python and without the imports, on the same model (each design through `Problem.evaluate`):

- a pymoo NSGA-II run (population 100, 200 generations) of the front speed against mu_max;
- a scipy SLSQP run from 32 Latin-hypercube starts of the fastest design;
- `Problem.pareto` (25 points) and `Problem.optimize` (32 starts), formula model, without
  the verdicts' simulations;

and prints each time with its best speed, so the answers can be compared as well.
"""

import math
import sys
import time

import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.core.problem import ElementwiseProblem
from pymoo.optimize import minimize as pymoo_minimize
from scipy.optimize import minimize
from scipy.stats import qmc

import stickslip as ss


class Model:
    """The problem's free variables in logarithms, and its speed, mu_max and slacks."""

    def __init__(self, problem):
        self.problem = problem
        bounds = problem.evaluate(validate=False).to_dict()["bounds"]
        self.free = [b for b in bounds if b["low"] < b["high"]]
        self.lower = np.log([b["low"] for b in self.free])
        self.upper = np.log([b["high"] for b in self.free])

    def __call__(self, z):
        design = {b["variable"]: math.exp(v) for b, v in zip(self.free, z)}
        r = self.problem.evaluate(design=design, validate=False).to_dict()
        slacks = [c["slack"] for c in r["constraints"]]
        return r["performance"]["speed"], r["performance"]["mu_max"], slacks


def nsga2(model):
    n_constraints = len(model(model.lower)[2])

    class Front(ElementwiseProblem):
        def __init__(self):
            super().__init__(n_var=len(model.lower), n_obj=2, n_ieq_constr=n_constraints,
                             xl=model.lower, xu=model.upper)

        def _evaluate(self, z, out, *args, **kwargs):
            speed, mu_max, slacks = model(z)
            out["F"] = [-speed, -mu_max]
            out["G"] = [-s for s in slacks]

    result = pymoo_minimize(Front(), NSGA2(pop_size=100), ("n_gen", 200), seed=0)
    return -result.F[:, 0].min() if result.F is not None else float("nan")


def slsqp(model, starts=32):
    box = list(zip(model.lower, model.upper))
    sample = qmc.scale(qmc.LatinHypercube(d=len(box), seed=0).random(starts),
                       model.lower, model.upper)
    best = -math.inf
    for z0 in sample:
        r = minimize(lambda z: -model(z)[0] * 1e3, z0, method="SLSQP", bounds=box,
                     constraints=[{"type": "ineq", "fun": lambda z: np.array(model(z)[2])}])
        speed, _, slacks = model(r.x)
        if min(slacks) >= -1e-6:
            best = max(best, speed)
    return best


def timed(label, run):
    start = time.perf_counter()
    speed = run()
    print(f"{label:44s} {time.perf_counter() - start:8.3f} s   best {speed * 1e3:.3f} mm/s")


def main(path):
    problem = ss.Problem.load(path)
    model = Model(problem)
    print(f"{path}: {len(model.free)} free variables")
    timed("stickslip pareto, 25 points", lambda: max(
        problem.pareto(model="formula", validate=False).speed))
    timed("pymoo NSGA-II, 100 x 200", lambda: nsga2(model))
    timed("stickslip optimize, 32 starts", lambda: problem.optimize(
        model="formula", validate=False).to_dict()["performance"]["speed"])
    timed("scipy SLSQP, 32 starts", lambda: slsqp(model))


if __name__ == "__main__":
    main(sys.argv[1])

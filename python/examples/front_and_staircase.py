"""A formula front of speed against roughness tolerance, and the simulated staircase of
one of its designs that walks: the body's position over the last periods.

    python python/examples/front_and_staircase.py [PROBLEM.toml] [OUT.png]

Needs matplotlib (pip install "./python[plot]").
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import stickslip as ss  # noqa: E402

path = sys.argv[1] if len(sys.argv) > 1 else "problems/pzt4_aluminium_biped.toml"
out = sys.argv[2] if len(sys.argv) > 2 else "front_and_staircase.png"
prob = ss.Problem.load(path)

front = prob.pareto(points=15)  # formula model, each point with the simulation's verdict
walks = front.verdict == "walks"
simulated = front.simulated_speed

# of the points whose leg walks as the formula says, the one that sticks longest (the
# clearest staircase), simulated with its trajectory
best = min((p for p, w in zip(front.points, walks) if w),
           key=lambda p: p["validation"]["slip_fraction"])
sim = prob.simulate(design=best["design"], modes=3)
period = 1.0 / best["design"]["frequency"]
last = sim.time >= sim.time[-1] - 5 * period

fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
a.plot(front.mu_max, front.speed * 1e3, "o-", label="formula (eqs. 39-42)")
a.plot(front.mu_max, simulated * 1e3, "s--", label="the same designs, simulated")
a.plot(best["mu_max"], best["simulated_speed"] * 1e3, "*", ms=14, label="simulated on the right")
a.set(xlabel="roughness tolerance mu_max", ylabel="average speed (mm/s)",
      title=f"{prob.name}: Pareto front")
a.legend()
t = (sim.time[last] - sim.time[last][0]) * 1e3
b.plot(t, (sim.tip[last] - sim.tip[last][0]) * 1e6, label="tip (flat while it sticks)")
b.plot(t, (sim.body[last] - sim.body[last][0]) * 1e6, label="body")
b.legend()
b.set(xlabel="time (ms)", ylabel="position (um)",
      title=f"staircase, last 5 periods: {sim.simulated['speed'] * 1e3:.1f} mm/s")
fig.tight_layout()
fig.savefig(out, dpi=110)
print(f"wrote {out}: {len(front.points)} front points, "
      f"{sum(walks)} walk; simulated {sim.simulated['speed'] * 1e3:.2f} mm/s")

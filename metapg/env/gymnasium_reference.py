"""Golden trajectories from Gymnasium's own code, for cartpole_v1_test.cc, acrobot_v1_test.cc
and mountaincar_v0_test.cc.

Run with Gymnasium's source tree on the path (the tests quote commit 3f0476a8cc) and numpy:
  git -C <Gymnasium checkout> archive 3f0476a8cc gymnasium | tar -x -C /tmp/gym
  PYTHONPATH=/tmp/gym python3 metapg/env/gymnasium_reference.py

For each task it sets a start state, steps a feedback policy until termination or the time
limit, and prints the actions taken (one digit per step), the step count, whether the last
step terminated, the last state to 17 digits, and every 50th transition (state, action, next
state). The tests replay the printed actions open-loop, so the numbers they check do not
depend on the policy.

numpy's cos and sin (which CartPole and Acrobot call) differ from the C library's in the last
bits, and CartPole open-loop amplifies such differences, so its tests check Gymnasium's
transitions one step at a time from Gymnasium's own states rather than its last state.
"""

import numpy as np
from gymnasium.envs.classic_control.acrobot import AcrobotEnv
from gymnasium.envs.classic_control.cartpole import CartPoleEnv
from gymnasium.envs.classic_control.mountain_car import MountainCarEnv


def run(name, env, state, policy, limit, setup=None):
    env.reset(seed=0)
    if setup:
        setup(env)
    env.state = np.array(state, dtype=np.float64)
    actions = ""
    terminated = False
    transitions = []
    for t in range(limit):
        before = np.array(env.state, dtype=np.float64)
        a = policy(before)
        actions += str(a)
        _, _, terminated, _, _ = env.step(a)
        if t % 50 == 0:
            transitions.append((before, a, np.array(env.state, dtype=np.float64)))
        if terminated:
            break
    final = ", ".join("%.17g" % float(v) for v in env.state)
    print("%s: %d steps, terminated %s\n  actions %s\n  state {%s}" %
          (name, len(actions), terminated, actions, final))
    row = lambda v: "{" + ", ".join("%.17g" % float(x) for x in v) + "}"
    for before, a, after in transitions:
        print("  {%s, %d, %s}," % (row(before), a, row(after)))


cartpole_start = [0.03, -0.02, 0.04, 0.01]
run("cartpole_v1 balanced", CartPoleEnv(), cartpole_start,
    lambda s: int(s[2] + 0.5 * s[3] + 0.01 * s[0] + 0.1 * s[1] > 0), 500)
run("cartpole_v1 pole_half_length 1.0 cart_mass 2.0", CartPoleEnv(), cartpole_start,
    lambda s: int(s[2] + 0.5 * s[3] + 0.01 * s[0] + 0.1 * s[1] > 0), 500,
    setup=lambda e: (setattr(e, "length", 1.0), setattr(e, "masscart", 2.0),
                     setattr(e, "total_mass", e.masspole + 2.0),
                     setattr(e, "polemass_length", e.masspole * 1.0)))
run("cartpole_v1 constant push", CartPoleEnv(), cartpole_start, lambda s: 1, 500)
run("acrobot_v1 pumped", AcrobotEnv(), [0.05, -0.03, 0.02, 0.01],
    lambda s: 2 if s[3] > 0 else 0, 500)
run("acrobot_v1 passive", AcrobotEnv(), [0.0, 3.0, 0.0, 0.0], lambda s: 1, 500)
run("mountaincar_v0 pumped", MountainCarEnv(), [-0.5, 0.0],
    lambda s: 2 if s[1] >= 0 else 0, 200)
run("mountaincar_v0 pumped from -0.6", MountainCarEnv(), [-0.6, 0.0],
    lambda s: 2 if s[1] >= 0 else 0, 200)
run("mountaincar_v0 left push", MountainCarEnv(), [-0.5, 0.0], lambda s: 0, 200)


# How hard the sweeps' extremes are (docs/ENVIRONMENTS.md, "Sweeps"): the steps one fixed
# heuristic needs (or survives, for CartPole) at each swept value, with Gymnasium's code and
# its attributes set as metapg's parameters set them.
def steps_until_done(env, state, policy, limit):
    env.state = np.array(state, dtype=np.float64)
    for t in range(limit):
        _, _, terminated, _, _ = env.step(policy(np.asarray(env.state, dtype=np.float64)))
        if terminated:
            return t + 1
    return limit


wide = [1 / 4, 1 / 2, 2 / 3, 1, 3 / 2, 2, 4]
narrow = [1 / 2, 2 / 3, 4 / 5, 1, 5 / 4, 3 / 2, 2]
print("\nsweeps: steps of a fixed heuristic at each factor of the default")
for name in ["length", "masscart"]:
    row = []
    for f in wide:
        e = CartPoleEnv()
        e.reset(seed=0)
        setattr(e, name, getattr(e, name) * f)
        e.total_mass = e.masspole + e.masscart
        e.polemass_length = e.masspole * e.length
        row.append(steps_until_done(e, cartpole_start, lambda s: int(
            s[2] + 0.5 * s[3] + 0.01 * s[0] + 0.1 * s[1] > 0), 500))
    print("  cartpole_v1 %-8s balanced for (of 500):" % name, row)
for name in ["LINK_LENGTH_1", "LINK_LENGTH_2", "LINK_MASS_1", "LINK_MASS_2"]:
    row = []
    for f in wide:
        e = AcrobotEnv()
        e.reset(seed=0)
        setattr(e, name, getattr(e, name) * f)
        # metapg keeps each centre of mass at the middle of its link
        e.LINK_COM_POS_1 = e.LINK_LENGTH_1 / 2
        e.LINK_COM_POS_2 = e.LINK_LENGTH_2 / 2
        row.append(steps_until_done(e, [0.05, -0.03, 0.02, 0.01],
                                    lambda s: 2 if s[3] > 0 else 0, 500))
    print("  acrobot_v1 %-13s pumped up in (500 = not):" % name, row)
for name, factors in [("force", narrow + [1 / 4]), ("gravity", narrow + [3, 4])]:
    row = []
    for f in factors:
        e = MountainCarEnv()
        e.reset(seed=0)
        setattr(e, name, getattr(e, name) * f)
        row.append(steps_until_done(e, [-0.5, 0.0], lambda s: 2 if s[1] >= 0 else 0, 5000))
    print("  mountaincar_v0 %-7s x %s: flag after" % (name, [round(f, 3) for f in factors]), row)

"""Gym's Pendulum-v1 as a plain Python class with Gymnasium's interface, for
`--env python:pendulum:PendulumEnv` (docs/ENVIRONMENTS.md, "Your own task").

It needs neither gymnasium nor numpy: metapg reads `observation_space` and `action_space`
through their attributes (a Box's shape, low and high; a Discrete's n), and calls
reset(seed=...) and step(action) as Gymnasium does. With gymnasium installed, its spaces
and environments work the same way.

The initial state is drawn with xoshiro256** seeded through SplitMix64, the generator of
metapg's built-in tasks, so that the same seed gives the built-in pendulum_v1's episodes and
a test can show the bridge is exact. A task of your own would use
`self.np_random = numpy.random.default_rng(seed)` or any other generator.
"""

import math

MASK = (1 << 64) - 1


def _split_mix(x):
    x = (x + 0x9E3779B97F4A7C15) & MASK
    x = ((x ^ (x >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    x = ((x ^ (x >> 27)) * 0x94D049BB133111EB) & MASK
    return x ^ (x >> 31)


def _rotl(x, k):
    return ((x << k) | (x >> (64 - k))) & MASK


class Xoshiro256:
    """xoshiro256** seeded through SplitMix64 (metapg/core/rng.h)."""

    def __init__(self, seed):
        self.s = []
        for _ in range(4):
            seed = _split_mix(seed)
            self.s.append(seed)
        if not any(self.s):
            self.s[0] = 1

    def next(self):
        s = self.s
        result = (_rotl((s[1] * 5) & MASK, 7) * 9) & MASK
        t = (s[1] << 17) & MASK
        s[2] ^= s[0]
        s[3] ^= s[1]
        s[1] ^= s[2]
        s[0] ^= s[3]
        s[2] ^= t
        s[3] = _rotl(s[3], 45)
        return result

    def uniform(self, low, high):
        return low + (high - low) * ((self.next() >> 11) * 2.0**-53)


class Box:
    """The attributes metapg reads from a continuous space."""

    def __init__(self, low, high):
        self.low = list(low)
        self.high = list(high)
        self.shape = (len(self.low),)


class Spec:
    """Gymnasium's EnvSpec carries the time limit; metapg reads max_episode_steps."""

    def __init__(self, max_episode_steps):
        self.max_episode_steps = max_episode_steps


class PendulumEnv:
    max_speed = 8.0
    max_torque = 2.0
    dt = 0.05
    # the worst cost is pi^2 + 0.1 * 8^2 + 0.001 * 2^2
    reward_range = (-(math.pi**2 + 6.4 + 0.004), 0.0)
    spec = Spec(max_episode_steps=200)

    def __init__(self, g=10.0, mass=1.0, length=1.0):
        self.g = g
        self.m = mass
        self.l = length
        self.action_space = Box([-self.max_torque], [self.max_torque])
        self.observation_space = Box([-1.0, -1.0, -self.max_speed], [1.0, 1.0, self.max_speed])
        self.random = Xoshiro256(0)
        self.state = (0.0, 0.0)

    def reset(self, seed=None, options=None):
        if seed is not None:
            self.random = Xoshiro256(seed)
        theta = self.random.uniform(-math.pi, math.pi)
        theta_dot = self.random.uniform(-1.0, 1.0)
        self.state = (theta, theta_dot)
        return self._observation(), {}

    def step(self, action):
        th, thdot = self.state
        u = min(max(float(action[0]), -self.max_torque), self.max_torque)
        cost = angle_normalize(th) ** 2 + 0.1 * thdot**2 + 0.001 * (u**2)
        g, m, l, dt = self.g, self.m, self.l, self.dt
        newthdot = thdot + (3 * g / (2 * l) * math.sin(th) + 3.0 / (m * l * l) * u) * dt
        newthdot = min(max(newthdot, -self.max_speed), self.max_speed)
        newth = th + newthdot * dt
        self.state = (newth, newthdot)
        return self._observation(), -cost, False, False, {}

    def _observation(self):
        theta, thetadot = self.state
        return [math.cos(theta), math.sin(theta), thetadot]


def angle_normalize(x):
    return ((x + math.pi) % (2 * math.pi)) - math.pi

"""Gymnasium's CartPole-v1 as a plain Python class, for
`--env python:cartpole:CartPoleEnv sys_path=examples/python_cartpole`: a discrete action
space (Discrete(2)) and episodes that terminate, through the same bridge as
examples/python_pendulum. It needs neither gymnasium nor numpy.

As in the Pendulum example, the initial state is drawn with xoshiro256** seeded through
SplitMix64 (metapg's generator), so that the same seed gives the built-in cartpole_v1's
episodes and a test can show the bridge is exact.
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
    def __init__(self, seed):
        self.s = []
        for _ in range(4):
            seed = _split_mix(seed)
            self.s.append(seed)
        if not any(self.s):
            self.s[0] = 1

    def uniform(self, low, high):
        s = self.s
        result = (_rotl((s[1] * 5) & MASK, 7) * 9) & MASK
        t = (s[1] << 17) & MASK
        s[2] ^= s[0]
        s[3] ^= s[1]
        s[1] ^= s[2]
        s[0] ^= s[3]
        s[2] ^= t
        s[3] = _rotl(s[3], 45)
        return low + (high - low) * ((result >> 11) * 2.0**-53)


class Discrete:
    """What metapg reads from a discrete space: n, and an empty shape."""

    def __init__(self, n):
        self.n = n
        self.shape = ()


class Box:
    def __init__(self, low, high):
        self.low, self.high, self.shape = list(low), list(high), (len(low),)


class Spec:
    max_episode_steps = 500


class CartPoleEnv:
    gravity = 9.8
    masspole = 0.1
    force_mag = 10.0
    tau = 0.02
    theta_threshold_radians = 12 * 2 * math.pi / 360
    x_threshold = 2.4
    reward_range = (1.0, 1.0)  # not a usable range for bounds: give return_bounds
    spec = Spec()

    def __init__(self, length=0.5, masscart=1.0):
        self.length = length  # half the pole's length
        self.masscart = masscart
        self.action_space = Discrete(2)
        inf = float("inf")
        self.observation_space = Box([-4.8, -inf, -0.42, -inf], [4.8, inf, 0.42, inf])
        self.random = Xoshiro256(0)
        self.state = (0.0, 0.0, 0.0, 0.0)

    def reset(self, seed=None, options=None):
        if seed is not None:
            self.random = Xoshiro256(seed)
        self.state = tuple(self.random.uniform(-0.05, 0.05) for _ in range(4))
        return list(self.state), {}

    def step(self, action):
        x, x_dot, theta, theta_dot = self.state
        total_mass = self.masspole + self.masscart
        polemass_length = self.masspole * self.length
        force = self.force_mag if action == 1 else -self.force_mag
        costheta = math.cos(theta)
        sintheta = math.sin(theta)
        temp = (force + polemass_length * (theta_dot * theta_dot) * sintheta) / total_mass
        thetaacc = (self.gravity * sintheta - costheta * temp) / (
            self.length * (4.0 / 3.0 - self.masspole * (costheta * costheta) / total_mass)
        )
        xacc = temp - polemass_length * thetaacc * costheta / total_mass
        x = x + self.tau * x_dot
        x_dot = x_dot + self.tau * xacc
        theta = theta + self.tau * theta_dot
        theta_dot = theta_dot + self.tau * thetaacc
        self.state = (x, x_dot, theta, theta_dot)
        terminated = (
            x < -self.x_threshold
            or x > self.x_threshold
            or theta < -self.theta_threshold_radians
            or theta > self.theta_threshold_radians
        )
        return list(self.state), 1.0, terminated, False, {}

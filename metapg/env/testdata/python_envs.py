"""Python environments for python_env_test: each factory breaks the bridge's contract in one
way, or uses a part of it the Pendulum example does not (numpy arrays, Discrete spaces)."""

import math
import os


class Space:
    def __init__(self, **attributes):
        self.__dict__.update(attributes)


class Spec:
    max_episode_steps = 10


class Counter:
    """obs [steps * scale], reward: the second action component (its box is [0, 10]); fails,
    returns a NaN, terminates or truncates at the given steps."""

    spec = Spec()
    reward_range = (0.0, 10.0)

    def __init__(self, fail_at=0, nan_at=0, terminate_at=0, truncate_at=0, scale=1.0):
        self.observation_space = Space(shape=(1,))
        self.action_space = Space(shape=(2,), low=[-1.0, 0.0], high=[1.0, 10.0])
        self.fail_at, self.nan_at = fail_at, nan_at
        self.terminate_at, self.truncate_at = terminate_at, truncate_at
        self.scale = scale
        self.steps = 0
        self.seeds = []
        self.actions = []

    def reset(self, seed=None, options=None):
        self.seeds.append(seed)
        self.steps = 0
        return [0.0], {}

    def step(self, action):
        self.steps += 1
        self.actions.append(list(action))
        if self.steps == self.fail_at:
            raise ZeroDivisionError("the counter broke at step %d" % self.steps)
        obs = [math.nan if self.steps == self.nan_at else self.steps * self.scale]
        return (obs, action[1], self.steps == self.terminate_at, self.steps == self.truncate_at, {})


def counter(**kwargs):
    return Counter(**kwargs)


def last_actions(env):
    return env.actions


class Choice:
    """A Discrete(3) space starting at 1; obs is the last action, as a numpy array if numpy is
    there."""

    spec = Spec()
    reward_range = (0.0, 3.0)

    def __init__(self):
        self.observation_space = Space(shape=(2,))
        self.action_space = Space(n=3, start=1, shape=())

    def reset(self, seed=None, options=None):
        return self._obs(0), {}

    def step(self, action):
        assert isinstance(action, int)
        return self._obs(action), float(action), False, False, {}

    def _obs(self, value):
        try:
            import numpy

            return numpy.array([value, -value], dtype=numpy.float32)
        except ImportError:
            return [value, -value]


def factory_fails(**kwargs):
    raise RuntimeError("no such robot")


class NoSpaces:
    pass


class UnboundedBox(Counter):
    def __init__(self):
        super().__init__()
        self.action_space = Space(shape=(1,), low=[-math.inf], high=[math.inf])


class NoBounds(Counter):
    reward_range = (-math.inf, math.inf)


class NoLimit(Counter):
    spec = None


def breaks_at_mass(mass=1.0):
    if mass > 5:
        raise ValueError("mass %g is too heavy" % mass)
    return Counter()


def seen_environment_variable():
    return os.environ.get("METAPG_PYTHON_ENV_TEST_MARK", "")


class Sleeper(Counter):
    """Hangs in its first step: the job's time limit must catch it."""

    def step(self, action):
        import time

        time.sleep(600)
        return super().step(action)

"""A Python environment that a config names by import path, env.python = "ledge:Ledge", with no import of
lnt: lnt imports it (in the lnt binary's own Python, or in the Python module's). A ledge of `length`
cells, the start at cell `start`; cell 0 is a cliff, and who falls there stays there (irreversible). The
forward task pays 0 at the far right end and -1 elsewhere; the reset task pays 0 back at the start and -1
elsewhere. The class's attributes tell lnt its horizon and description; its keyword arguments are keys of
[env] (env.length = 10), checked and sweepable as every key (--grid env.length=6,10)."""
import numpy as np


class Discrete:
    """What lnt reads of a discrete space: n."""

    def __init__(self, n):
        self.n = n


class Box:
    """What lnt reads of a box space: low and high."""

    def __init__(self, low, high):
        self.low, self.high = np.asarray(low, np.float32), np.asarray(high, np.float32)


class Ledge:
    horizon = 20
    description = "a Python ledge with a cliff at its left end (examples/python/ledge.py)"
    starts_in_reset_set = False  # both actions leave the start

    def __init__(self, length=8, start=2):
        self.length, self.start = int(length), int(start)
        self.observation_space = Box(np.zeros(self.length), np.ones(self.length))
        self.action_space = Discrete(2)  # 0 left, 1 right
        self.cell = self.start

    def _observation(self):
        o = np.zeros(self.length, dtype=np.float32)
        o[self.cell] = 1.0
        return o

    def reset(self, seed=None, options=None):
        self.cell = self.start
        return self._observation(), {}

    def step(self, action):
        if self.cell != 0:  # off the cliff there is no way back
            self.cell = min(max(self.cell + (1 if action == 1 else -1), 0), self.length - 1)
        success = self.cell == self.length - 1
        at_start = self.cell == self.start
        info = {"reset_reward": 0.0 if at_start else -1.0, "reset_done": at_start,
                "irreversible": self.cell == 0, "cost": 1.0 if self.cell == 0 else 0.0, "success": success}
        return self._observation(), 0.0 if success else -1.0, False, False, info

    def get_state(self):
        return [float(self.cell)]

    def set_state(self, state):
        self.cell = int(state[0])

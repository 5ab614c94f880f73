"""A pure-Python environment with an irreversible state, for lnt: the corridor.

Cells 0..7, the start at cell 2; cell 0 is a cliff, and who falls there stays there
(irreversible). The forward task pays 0 at the far right end (cell 7) and -1 elsewhere;
the reset task pays 0 back at the start and -1 elsewhere. It follows the Gymnasium API
and puts lnt's keys in step()'s info; get_state/set_state make its runs resumable.
"""
import numpy as np

import lnt

LENGTH, START = 8, 2


class Corridor:
    def __init__(self):
        self.observation_space = lnt.Box(np.zeros(LENGTH), np.ones(LENGTH))
        self.action_space = lnt.Discrete(2)  # 0 left, 1 right
        self.cell = START

    def _observation(self):
        o = np.zeros(LENGTH, dtype=np.float32)
        o[self.cell] = 1.0
        return o

    def reset(self, seed=None, options=None):
        self.cell = START
        return self._observation(), {}

    def step(self, action):
        if self.cell != 0:  # off the cliff there is no way back
            self.cell = min(max(self.cell + (1 if action == 1 else -1), 0), LENGTH - 1)
        success = self.cell == LENGTH - 1
        at_start = self.cell == START
        info = {"reset_reward": 0.0 if at_start else -1.0, "reset_done": at_start,
                "irreversible": self.cell == 0, "cost": 1.0 if self.cell == 0 else 0.0, "success": success}
        return self._observation(), 0.0 if success else -1.0, False, False, info

    def get_state(self):
        return [float(self.cell)]

    def set_state(self, state):
        self.cell = int(state[0])


def register(name="py-corridor"):
    """lnt learns of it: from here on env.name = NAME trains on it."""
    if name not in lnt.envs():
        # both actions leave the start: no first idle step stays in the reset set
        lnt.register_env(name, Corridor, horizon=20, description="a Python corridor with a cliff",
                         starts_in_reset_set=False)
    return name

"""A pure-Python environment with an irreversible state, for lnt: the corridor.

Cells 0..7, the start at cell 2; cell 0 is a cliff, and who falls there stays there
(irreversible). The forward task pays 0 at the far right end (cell 7) and -1 elsewhere;
the reset task pays 0 back at the start and -1 elsewhere. It follows the Gymnasium API
and puts lnt's keys in step()'s info; get_state/set_state make its runs resumable.
"""
import numpy as np

import lnt
from ledge import Ledge

LENGTH, START = 8, 2


class Corridor(Ledge):
    """The ledge (ledge.py) at 8 cells with the start at cell 2, with lnt's spaces."""

    def __init__(self):
        super().__init__(LENGTH, START)
        self.observation_space = lnt.Box(np.zeros(LENGTH), np.ones(LENGTH))
        self.action_space = lnt.Discrete(2)  # 0 left, 1 right


def register(name="py-corridor"):
    """lnt learns of it: from here on env.name = NAME trains on it."""
    if name not in lnt.envs():
        # both actions leave the start: no first idle step stays in the reset set
        lnt.register_env(name, Corridor, horizon=20, description="a Python corridor with a cliff",
                         starts_in_reset_set=False)
    return name

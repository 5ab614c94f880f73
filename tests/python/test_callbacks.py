"""Python callbacks of lnt.train and lnt.resume: StopOnReturn stops a run at a return threshold,
the state a callback keeps comes back on resume, every step and episode is called, and a
callback's exception is raised as it was with the run's summary written."""
import json

import pytest

import lnt
from conftest import SOURCE_DIR

GRID = SOURCE_DIR / "configs" / "gridworld4x4-lnt.toml"
RUN = ["run.eval_every_steps=500", "lnt.parallel_updates=false"]


def evaluations(folder):
    """(env_steps, eval_return) of every evaluated row of progress.csv."""
    lines = (folder / "progress.csv").read_text().splitlines()
    header = lines[0].split(",")
    steps, ret = header.index("env_steps"), header.index("eval_return")
    return [(int(r[steps]), float(r[ret])) for r in (line.split(",") for line in lines[1:]) if r[ret]]


class Probe(lnt.StopOnReturn):
    """StopOnReturn that notes the returns it starts with, and counts its steps and episodes."""

    def on_run_start(self, run):
        self.started_with, self.resumed, self.steps, self.episodes = list(self.returns), run.resumed, 0, 0

    def on_step(self, run, step):
        self.steps += 1
        assert step["env_step"] == run.env_steps + 1 and step["phase"] in ("forward", "reset")

    def on_episode(self, run, record):
        self.episodes += 1
        assert record["episode"] == run.episodes


def test_stop_on_return_stops_the_run_at_its_threshold_and_keeps_its_state(tmp_path):
    probe = Probe(threshold=-10.0, last_k=3)  # the gridworld's idle return is -30, its goal's -5
    result = lnt.train(GRID, ["run.total_steps=20000"] + RUN, run_dir=tmp_path / "run", progress=False, plots=False,
                       callbacks=[probe])
    assert result.status == "stopped", result.summary["message"]
    assert "stopped by callback 'Probe' (on_evaluation)" in result.summary["message"]
    assert result.env_steps < 20000
    rows = evaluations(tmp_path / "run")
    assert rows[-1][0] == result.env_steps  # it stopped after the evaluation that passed
    last = [r for _, r in rows[-3:]]
    assert sum(last) / 3 >= -10.0 and probe.returns == last
    assert all(sum(r for _, r in rows[i - 3:i]) / 3 < -10.0 for i in range(3, len(rows)))  # not earlier
    assert probe.steps == result.env_steps and probe.episodes == result.episodes and not probe.resumed

    # resumed with a larger budget: the callback's state comes back from the checkpoint
    again = Probe(threshold=-10.0, last_k=3)
    resumed = lnt.resume(tmp_path / "run", ["run.total_steps=30000"], progress=False, plots=False, callbacks=[again])
    assert again.resumed and again.started_with == last
    assert resumed.status == "stopped" and resumed.env_steps > result.env_steps


class Failing:
    def on_episode(self, run, record):
        if record["episode"] == 3:
            raise ValueError("the figure could not be drawn")


def test_a_callbacks_exception_is_raised_as_it_was_after_the_summary(tmp_path):
    with pytest.raises(ValueError, match="the figure could not be drawn"):
        lnt.train(GRID, ["run.total_steps=3000"] + RUN, run_dir=tmp_path / "run", progress=False, plots=False,
                  callbacks=[Failing()])
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["status"] == "failed" and summary["counters"]["episodes"] == 3
    assert summary["message"].startswith("callback 'Failing' threw in on_episode after env step ")
